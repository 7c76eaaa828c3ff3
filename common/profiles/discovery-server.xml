<?xml version="1.0" encoding="UTF-8"?>
<!--
  Discovery server (opt-in): no multicast at all. Every participant is a CLIENT of the
  `fastdds discovery` servers (fastdds-tools) named by --dds-discovery-server HOST:PORT or
  RELOC_DDS_DISCOVERY_SERVER (position in the list = the server's -i id); it refuses to start
  without them. Data goes peer to peer over UDPv4 (no shared memory, so it works across
  containers and hosts); --dds-interface / RELOC_DDS_INTERFACE restricts UDP to one interface.
  Start a server: fastdds discovery -i 0 -l ADDRESS -p 11811. docs/deployment.md.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>reloc_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="reloc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>reloc_udp</transport_id>
        </userTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>reloc.requires</name>
              <value>discovery-server</value>
            </property>
          </properties>
        </propertiesPolicy>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <!-- How often a client pings a server it has not yet reached. -->
            <clientAnnouncementPeriod>
              <nanosec>250000000</nanosec>
            </clientAnnouncementPeriod>
            <!-- 10 s, not 3: a link that drops for a few seconds is ridden out by the reliable
                 streams' retransmissions instead of tearing down every match and rediscovering
                 (tests/integration/test_soak.py cuts a host's link for 5 s). -->
            <leaseDuration>
              <sec>10</sec>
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
