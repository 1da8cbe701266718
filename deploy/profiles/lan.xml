<?xml version="1.0" encoding="UTF-8"?>
<!-- hector LAN profile: multicast discovery on every interface (opt-in), UDPv4 between and within
     hosts. Lease 3 s, announcements 1 s. No shared-memory transport (as localhost.xml): measured
     on three network-namespace hosts (issue 16), with SHM a client missed a live service's status
     ("Buffer is being invalidated"), and every SIGKILL left port files `fastdds shm clean` does not
     remove. Add discovery through a server with `--discovery-server` (or `hector launch`). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hector_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hector_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hector_udp</transport_id>
        </userTransports>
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
