<?xml version="1.0" encoding="UTF-8"?>
<!-- fleetform's default Cyclone DDS configuration for ROS 2 traffic (docs/ros2.md): the loopback
     interface only, unicast discovery of peers at 127.0.0.1, no multicast; like ROS 2's
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST. Up to 50 participants per domain on this host. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
