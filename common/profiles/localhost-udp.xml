<?xml version="1.0" encoding="UTF-8"?>
<!--
  The project's default Fast DDS profile: UDPv4 on 127.0.0.1 only, no shared memory, so no
  discovery or data packet leaves the machine, and a stage killed and restarted rejoins (20 of 20
  restarts of every stage, scripts/bench-restarts; with shared memory, the localhost profile,
  4 to 18 of 20). Wider profiles (LAN, discovery server) are opt-in: pass dds-profile on the
  command line, or set RELOC_DDS_PROFILE. Any profile file must define the participant profile
  "reloc_participant".
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>reloc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="reloc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>reloc_udp_loopback</transport_id>
        </userTransports>
        <builtin>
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
