<?xml version="1.0" encoding="UTF-8"?>
<!-- hector peers profile: networks without multicast. List every host that runs hector processes
     under initialPeersList (edit the addresses); maxInitialPeersRange 32 covers up to 32 hector
     participants per host (the default 4 does not, fastdds-notes #19). UDPv4 only: with the SHM
     transport the initial announcements to the 64 ports of the range filled the segments
     ("Buffer is being invalidated") and the heartbeats of live services were lost (measured,
     tests/integration/peers_discovery_test.sh). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hector_udp</transport_id>
        <type>UDPv4</type>
        <!-- participant ids 0..31 of every initial peer are tried (the default 4 misses the fifth
             hector process on a host, fastdds-notes #19) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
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
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
            <!-- <locator><udpv4><address>10.0.0.2</address></udpv4></locator> -->
          </initialPeersList>
        </builtin>
        <participantID>-1</participantID>
      </rtps>
    </participant>
  </profiles>
</dds>
