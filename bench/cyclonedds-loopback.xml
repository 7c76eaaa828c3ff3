<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS on loopback only, for ddsperf, the machine's DDS latency floor (scripts/bench-floor):
  the 127.0.0.1 interface, no multicast, unicast discovery to 127.0.0.1. Used through
  CYCLONEDDS_URI=file://...; nothing of the project runs on Cyclone DDS.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
