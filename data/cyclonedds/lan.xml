<?xml version="1.0" encoding="UTF-8"?>
<!-- libdomo's Cyclone DDS configuration for a robot's LAN (docs/ports.md, "Across machines"): the
     processes of one system run on several PCs (thesis §5.1) on one switched network. Use it with
       DOMO_TRANSPORT=dds DOMO_DDS_CONFIG=/usr/share/domo/cyclonedds/lan.xml <program>
     on every machine, with the same DOMO_DDS_DOMAIN for one robot (another robot on the same LAN
     takes another domain id).

     Edit two things for your network:
       * NetworkInterface: the interface that connects the robot's PCs (name="eth0" or
         address="192.168.10.0" style; autodetermine picks the first usable one);
       * Peers: only if the network has no multicast (some managed switches, Wi-Fi): set
         AllowMulticast to false and list every machine's address. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" priority="default" multicast="default"/>
      </Interfaces>
      <!-- multicast for discovery only; data goes unicast to each subscriber, so a 100 Hz robot
           state does not flood every machine -->
      <AllowMulticast>spdp</AllowMulticast>
      <!-- the largest UDP datagram before fragmentation: 230 kB images go in fragments of this size -->
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <!-- without multicast, list the machines (and set AllowMulticast to false):
      <Peers>
        <Peer address="192.168.10.11"/>
        <Peer address="192.168.10.12"/>
        <Peer address="192.168.10.13"/>
      </Peers>
      -->
      <!-- a crashed machine's writers are dropped from liveliness after this; control ports
           notice sooner through their deadlines -->
      <LeaseDuration>3 s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- room for the 230 kB image topics in the socket buffers -->
      <SocketReceiveBufferSize min="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
