<?xml version="1.0" encoding="UTF-8" ?>
<!-- wsr: Fast DDS profile for real robots on a shared network. UDPv4 on every interface plus shared
     memory between the services of one robot (8 MB segment: the default 512 KB holds only one large
     sample at a time, docs/dds.md pitfall 8), multicast discovery (SPDP) as ROS 2 does, 4 MB socket
     buffers. Restrict the interfaces with <interfaceWhiteList> when the robot has several networks,
     or use the Discovery Server (ROS_DISCOVERY_SERVER) for large teams.
     Per-topic QoS is set in code (docs/dds.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wsr_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>wsr_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wsr_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>wsr_shm</transport_id>
          <transport_id>wsr_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
      </rtps>
    </participant>
  </profiles>
</dds>
