<?xml version="1.0" encoding="UTF-8" ?>
<!-- wsr: loopback-only Fast DDS profile for tests and single-machine replay (wsr demo).
     UDPv4 on 127.0.0.1 only, unicast discovery to 127.0.0.1 (no multicast leaves the host),
     maxInitialPeersRange 32: every service is its own participant and a 4-robot team is 20+
     participants on one host (the default range of 4 silently misses the 5th; docs/dds.md pitfall 7).
     4 MB socket buffers for the ~1 MB link windows (pitfall 8). Faster initial announcements: a lost
     first announcement otherwise costs the 3 s period (pitfall 5).
     Per-topic QoS is set in code (common/dds/src/qos.cpp, docs/dds.md); a data_writer/data_reader
     profile named "wsr.<topic kind>" in this file would override it. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wsr_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wsr_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>wsr_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <discovery_config>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
