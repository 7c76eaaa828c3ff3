<?xml version="1.0" encoding="UTF-8"?>
<!--
  LAN (opt-in): shared memory between processes of one host, UDPv4 on ONE chosen interface to
  the others, and the standard multicast discovery (SPDP on 239.255.0.1) on that interface.
  The interface is a deployment value, not part of this file: --dds-interface ADDRESS or
  RELOC_DDS_INTERFACE (the participant refuses to start without it, so this profile never
  multicasts on every interface). docs/deployment.md.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>reloc_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <!-- Its interfaceWhiteList is set to the chosen interface at start. -->
        <transport_id>reloc_udp_lan</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="reloc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>reloc_shm</transport_id>
          <transport_id>reloc_udp_lan</transport_id>
        </userTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>reloc.requires</name>
              <value>interface</value>
            </property>
          </properties>
        </propertiesPolicy>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
