<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS profiles of bench.system.campaign_benches_netns (campaign_benches_netns.sh) ONLY: the
  campaign runner and three benches, each in its own network namespace, on a private bridge
  10.77.0.0/24 inside the test's own (unshare -n) namespace:
    hilbench_netns_runner  10.77.0.1   the bridge's address, in the runner's namespace
    hilbench_netns_b1      10.77.0.11  eth0 of bench b1's namespace (a veth on the bridge)
    hilbench_netns_b2      10.77.0.12
    hilbench_netns_b3      10.77.0.13
  Each profile: one UDPv4 transport whitelisted to its own address, no builtin transports (no
  shared memory: a bench killed with SIGKILL leaves nothing in /dev/shm, and discovery across
  namespaces needs UDP anyway), explicit metatraffic / default unicast locators on that address
  (so no multicast locator is announced or opened), and discovery by unicast to the four
  addresses (participant ids 0..3 on each). Nothing is sent to any other address, and loopback
  is not used at all: every DDS packet of the test crosses a veth.
  The data writer / reader profiles are those of config/dds/profiles.xml (copied).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hilbench_udpv4_netns_runner</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.77.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>4</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hilbench_udpv4_netns_b1</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.77.0.11</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>4</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hilbench_udpv4_netns_b2</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.77.0.12</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>4</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hilbench_udpv4_netns_b3</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.77.0.13</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>4</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hilbench_netns_runner">
      <rtps>
        <name>hilbench-runner</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hilbench_udpv4_netns_runner</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>10.77.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>10.77.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>10.77.0.1</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.11</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.12</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.13</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="hilbench_netns_b1">
      <rtps>
        <name>hilbench-b1</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hilbench_udpv4_netns_b1</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>10.77.0.11</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>10.77.0.11</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>10.77.0.1</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.11</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.12</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.13</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="hilbench_netns_b2">
      <rtps>
        <name>hilbench-b2</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hilbench_udpv4_netns_b2</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>10.77.0.12</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>10.77.0.12</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>10.77.0.1</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.11</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.12</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.13</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="hilbench_netns_b3">
      <rtps>
        <name>hilbench-b3</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hilbench_udpv4_netns_b3</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>10.77.0.13</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>10.77.0.13</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>10.77.0.1</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.11</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.12</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.77.0.13</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- telemetry -->
    <data_writer profile_name="telemetry">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="telemetry">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- command -->
    <data_writer profile_name="command">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="command">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- ack -->
    <data_writer profile_name="ack">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="ack">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- status -->
    <data_writer profile_name="status">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="status">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- events -->
    <data_writer profile_name="events">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="events">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
