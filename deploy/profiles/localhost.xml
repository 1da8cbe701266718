<?xml version="1.0" encoding="UTF-8"?>
<!-- hector default profile: this machine only. UDPv4 on 127.0.0.1 and no builtin transports, so
     nothing leaves loopback. Lease 3 s, announcements 1 s.
     No shared-memory transport, deliberately (docs/architecture.md, "Profiles"): with SHM, a
     SIGKILLed peer left zombie ports that made 1 in 6 fresh `node list` runs miss live services,
     every start logged "Buffer is being invalidated", and SHM is not faster for the small
     messages hector sends (fastdds-notes). lan.xml keeps SHM for same-host bulk transfers. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      
      <transport_descriptor>
        <transport_id>hector_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hector_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          
          <transport_id>hector_udp_loopback</transport_id>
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
