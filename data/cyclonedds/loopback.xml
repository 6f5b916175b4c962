<?xml version="1.0" encoding="UTF-8"?>
<!-- libdomo's default Cyclone DDS configuration as a file (docs/ports.md): one machine, loopback
     only, no multicast. The same text is built in (domo::ports::loopbackConfig()); this file is for
     DOMO_DDS_CONFIG or CYCLONEDDS_URI=file://.../loopback.xml with other DDS programs (ddsperf, ROS 2
     with rmw_cyclonedds_cpp) that should see libdomo's processes. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- unicast discovery: each process takes a participant index 0-19 and sends its
           announcements to those 20 ports of 127.0.0.1 -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
