<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Anguilla's Fast DDS participant profiles. Embedded in the binary at build time
  (runtime/bus/CMakeLists.txt); `--dds-profile FILE` loads another file with the same
  profile names instead.

  anguilla_localhost (the default): no packet leaves the machine.
    - builtin transports disabled (they would open UDPv4 on every interface);
    - UDPv4 restricted to the loopback interface (interfaceWhiteList 127.0.0.1);
    - shared memory (SHM) for data between processes of the same host;
    - discovery by unicast to 127.0.0.1 (initial peers), metatraffic listened on 127.0.0.1
      only: no multicast locator, so no multicast is ever sent.
  anguilla_network (`--dds-network`): Fast DDS's defaults, as a ROS 2 node uses them:
    builtin UDPv4 on every interface with multicast discovery, plus SHM.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>anguilla_loopback_udpv4</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Participants of one domain on one host take participant ids 0, 1, 2, ...;
             unicast discovery reaches ids 0..maxInitialPeersRange-1. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>anguilla_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="anguilla_localhost">
      <rtps>
        <name>anguilla</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>anguilla_shm</transport_id>
          <transport_id>anguilla_loopback_udpv4</transport_id>
        </userTransports>
        <builtin>
          <!-- Unicast discovery has no multicast to fall back on: announce every second
               (Fast DDS default: 3 s) so that a newcomer whose first announcements were
               missed is found within about a second. -->
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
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

    <participant profile_name="anguilla_network">
      <rtps>
        <name>anguilla</name>
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
