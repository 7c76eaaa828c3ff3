<?xml version="1.0" encoding="UTF-8"?>
<!--
  Peers (opt-in): UDPv4 only, the standard participant discovery (SPDP) sent by unicast to the
  peers named by dds-peers HOST,HOST or RELOC_DDS_PEERS (host names resolved at start; the
  participant refuses to start without the list). DDS sends nothing to a multicast address (the
  participant still joins the default SPDP group, as a discovery-server client does). For a
  network without a discovery server, such as a compose network under DDS Security
  (docker/compose.secure.yml): Fast DDS 2.9's discovery server cannot relay secure discovery.
  Every pair of participants must have one of them name the other: list every other service.
  The peers' participants must be among the first four of their host on the domain (the ports
  an initial peer without a port stands for). docs/deployment.md.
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
              <value>peers</value>
            </property>
          </properties>
        </propertiesPolicy>
        <builtin>
          <discovery_config>
            <!-- As the discovery-server profile: a link down for a few seconds is ridden out. -->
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
