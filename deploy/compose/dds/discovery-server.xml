<?xml version="1.0" encoding="UTF-8" ?>
<!-- wsr compose team, Discovery Server variant: UDPv4 only, every participant a CLIENT of the
     Fast DDS Discovery Server (service `discovery`: `fast-discovery-server -i 0`, whose GUID prefix is
     44.53.00.5f.45.50.52.4f.53.49.4d.41) at its fixed address on the compose network. No multicast:
     discovery traffic grows with the team linearly instead of quadratically. -->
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
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>169.254.78.2</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
