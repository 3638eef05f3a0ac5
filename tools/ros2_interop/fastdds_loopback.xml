<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS on the loopback interface only: a UDPv4 transport that may use
     127.0.0.1 alone (the built-in transports, shared memory and the other
     interfaces, off) and discovery by unicast to the initial peer 127.0.0.1.
     Set FASTRTPS_DEFAULT_PROFILES_FILE to this file (FASTDDS_DEFAULT_PROFILES_FILE
     from Fast DDS 3); a robot's own network: its address in place of 127.0.0.1,
     one initial peer per machine. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
