<?xml version="1.0" encoding="UTF-8"?>
<!--
  The project's default Fast DDS profile: every participant talks over shared memory and over
  UDPv4 bound to 127.0.0.1 only, so no discovery or data packet leaves the machine. Wider
  profiles (LAN, discovery server) are opt-in: pass dds-profile on the command line, or set
  RELOC_DDS_PROFILE. Any profile file must define the participant profile "reloc_participant".
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>reloc_shm</transport_id>
        <type>SHM</type>
        <!-- The defaults (512 KB segment, 65500-byte messages) fragment a large global map. -->
        <segment_size>16777216</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>reloc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Unicast discovery probes this many participant ports on each initial peer. -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="reloc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>reloc_shm</transport_id>
          <transport_id>reloc_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- Unicast discovery to 127.0.0.1, beside the shared-memory transport's own. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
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
