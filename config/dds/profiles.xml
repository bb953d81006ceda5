<?xml version="1.0" encoding="UTF-8"?>
<!--
  hilbench DDS profiles: the SHIPPED DEFAULT, loopback only.

  Loaded by hilbench_dds (DdsParticipant) before any DDS entity is created. Nothing a participant
  made from "hilbench_loopback" sends can leave the machine:
  - one UDPv4 transport whitelisted to 127.0.0.1, and no builtin transports: no shared-memory
    transport either; Fast DDS's data sharing (also /dev/shm, and separate from the transports)
    is switched off in code for every reader and writer (server/dds/src/reader_core.cpp: its
    2.9.1 reader can crash), so a process killed with SIGKILL leaves nothing in /dev/shm;
  - discovery by unicast to 127.0.0.1 (initialPeersList: the well-known ports of participant ids
    0..7 of the domain, maxInitialPeersRange 8), and explicit metatraffic / default unicast
    locators on 127.0.0.1, so the participant announces and opens no multicast locator
    (239.255.0.1) at all. Two participants find each other when either has id 0..7 on the host
    (hilbench_dds gives each participant the lowest id free in its process; Fast DDS moves to the
    next free ports when another process holds them).
  Monitoring from another machine needs config/dds/profiles-network.xml instead.

  Data writer / reader profiles (same names for both sides, and in profiles-network.xml):
    telemetry  BEST_EFFORT, VOLATILE, KEEP_LAST 4     high-rate streams: a late sample is worthless
    command    RELIABLE, VOLATILE, KEEP_LAST 32       requests to a bench
    ack        RELIABLE, VOLATILE, KEEP_LAST 32       the bench's answers
    status     RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 latest state: a late joiner gets it at once
    events     RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 100  a late joiner gets the last 100 events
  A profile's reader asks no more than its writer offers, so writers and readers of one profile
  always match (RxO). Validated by tests/dds (loads this file and checks every entity's QoS).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hilbench_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>8</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hilbench_loopback">
      <rtps>
        <name>hilbench</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hilbench_udpv4_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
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
