<?xml version="1.0" encoding="UTF-8"?>
<!-- Benchmark-only profile: Fast DDS's default transports (shared memory + UDPv4 on every
     interface, multicast discovery) with hector's lease settings. Not shipped. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="hector_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
