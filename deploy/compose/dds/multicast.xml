<?xml version="1.0" encoding="UTF-8" ?>
<!-- wsr compose team: UDPv4 only (shared memory does not cross containers: every container has its
     own /dev/shm), simple discovery by multicast on the compose network, 4 MB socket buffers for the
     ~1 MB link windows, faster initial announcements (docs/dds.md, pitfalls 5 and 8). Per-topic QoS is
     set in code. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wsr_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wsr_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>wsr_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <initialAnnouncements>
              <count>5</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
