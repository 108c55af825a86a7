<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS 0.10 configuration: sends only on 127.0.0.1, no multicast.
     Source: the project's reference notes on Cyclone DDS 0.10 (checked to send only on loopback).
     Every bimanual binary applies this by default (compiled in) unless CYCLONEDDS_URI or
     --dds-config names another configuration. Domain Id="any" lets each test pick its own id. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
