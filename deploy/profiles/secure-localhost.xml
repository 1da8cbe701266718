<?xml version="1.0" encoding="UTF-8"?>
<!-- hector secure localhost profile: localhost.xml (UDPv4 on 127.0.0.1 only, no SHM, lease 3 s,
     announcements 1 s) with DDS Security: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC.
     Every process needs --identity <dir of `hector security init`>/<role>. -->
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
        <propertiesPolicy>
          <properties>
            <!-- DDS Security builtin plugins; the per-process files (identity, permissions, CA,
                 governance) are added by hector from --identity DIR (docs/security.md). -->
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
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
