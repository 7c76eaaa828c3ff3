<?xml version="1.0" encoding="UTF-8"?>
<!--
  Shared memory and UDPv4 bound to 127.0.0.1 only, so no discovery or data packet leaves the
  machine. Opt-in (dds-profile localhost): the default is localhost-udp, because with Fast DDS
  2.9's shared-memory transport a stage killed and restarted was at times never matched again
  (scripts/bench-restarts; docs/operations.md), and shared memory is no faster than UDP loopback
  on these machines (scripts/bench-floor). Any profile file must define the participant profile
  "reloc_participant".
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
