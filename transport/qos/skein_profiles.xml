<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Skein's QoS profiles for Fast DDS 2.9 (the Debian 12 package).

  Loaded by skein::transport::Participant from profiles_path() (SKEIN_QOS_FILE overrides it),
  unless FASTRTPS_DEFAULT_PROFILES_FILE is set: then Fast DDS loads that file instead and it must
  define every profile named here (copy this file and edit it).

  Participant profiles
    skein_participant      UDPv4 on every interface: runs on one host or a network (default).
    skein_loopback         UDPv4 on 127.0.0.1 only (--loopback): tests; traffic stays on loopback.
                           User data goes to a multicast group on loopback too (see there).
    skein_participant_shm  the same plus shared memory (--shm), and
    skein_loopback_shm     with --loopback --shm.
  UDP is the default because Skein kills processes on purpose. A process SIGKILLed while it
  holds a shared-memory port leaves the port inoperative: every writer that sends to it blocks in
  the port's health check (measured: healthy agents silent for 2-4 s after the supervisor was
  killed, so the radar declared all five lost), and a process restarted on the same port could
  stay deaf (a restarted supervisor matched no writer in 1 of 6 runs). Over UDP a dead peer's
  datagrams are simply dropped. Shared memory is about 17 % faster in lockstep (5 agents, 2
  cores); use it (--shm) for runs without faults.
  All: a participant lease of 4 s announced every 0.5 s (Fast DDS defaults are 20 s and 3 s: a
  late joiner waited up to 3 s to be discovered, a dead process lingered 20 s), and 5 initial
  announcements 100 ms apart. With Discovery Server discovery (skein run --discovery server: the
  clients and the launcher's server take these profiles too), clientAnnouncementPeriod is
  100 ms (default 450 ms): a client pings its server, and the server processes what its clients
  announced, at that period; 5 agents on loopback matched in 0.24 s instead of 0.95 s, 32 in
  1.1-1.2 s instead of 2.2-3.6 s (docs/distributed.md#discovery---discovery). Simple discovery
  does not use it.

  With DDS Security and the loopback profiles (skein run --secure --loopback) the code replaces
  the discovery locators: unicast on 127.0.0.1 only, announced to the port plan's discovery
  ports (app::unicast_discovery_ids), so that one receive thread handles discovery; Fast DDS
  2.9.1's secure discovery is not safe against two (docs/known-problems.md#secure-discovery-stalls).

  UDP sockets ask for a 4 MiB receive buffer (the kernel caps it at net.core.rmem_max; Fast DDS
  takes the system default otherwise, 208 KiB on Debian): a lockstep tick delivers every
  agent's state to every participant at once, and the default buffer overflowed. 32 agents in
  lockstep on loopback: 22,427 datagrams dropped (/proc/net/snmp RcvbufErrors) and 15 ticks/s;
  with 4 MiB none and 34 ticks/s, discovery 3.6 s -> 1.9 s.

  Endpoint profiles: skein_<topic>_writer / skein_<topic>_reader, one pair per topic.
  The code raises resource_limits (max_instances, max_samples) from the swarm size after loading
  these: a keyed endpoint keeps only 10 instances by default and silently drops the 11th agent.
  Data sharing is OFF everywhere: with keyed types Fast DDS 2.9 silently falls back anyway, and one
  transport path (shared memory or UDP) for every topic is easier to reason about.
  A reliable writer's heartbeat period is 100 ms (default 3 s): a sample lost under load is
  repaired within about 100 ms, which is what a lockstep barrier waits for.
  The per-tick writers (agent_state, radar_track, group_decision) disable the heartbeat
  piggyback: Fast DDS 2.9 adds a heartbeat to every write once a keep-last history is full
  (always, after the first 32 ticks), and every reader answers it with an ACKNACK. That was 43
  of the 100 datagrams of a lockstep tick (5 agents), and lockstep ran 25 % faster without them.
  A lost sample is still repaired by the periodic heartbeat: a lockstep barrier waiting for it
  could not have had it sooner, since the next write of that writer needs the barrier passed.
  Every reader requests what its writer offers (RxO: offered lease ≤ requested lease).
  No endpoint has a DEADLINE. Until 2026-12-24 agent_state and radar_track had 1 s; nothing in
  Skein acted on a missed deadline (a silent writer is found by its liveliness lease), every
  sample restarted the reader's deadline timer, and STATIC endpoint discovery cannot describe a
  deadline (its XML has none, so a reader with one refuses every writer it describes:
  docs/distributed.md#static-endpoint-discovery).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>skein_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>skein_udp</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>skein_udp_loopback</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="skein_participant">
      <rtps>
        <builtin>
          <discovery_config>
            <clientAnnouncementPeriod>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>4</sec>
              <nanosec>0</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>skein_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="skein_loopback">
      <rtps>
        <!-- User data to a multicast group as well (port 0: Fast DDS fills in the domain's user
             multicast port, 7401 + 250 × domain). A writer with two or more readers on this
             locator sends one datagram instead of one per reader: a lockstep tick of 5 agents
             needs 7 sends instead of 37, and ran 17-20 % faster. Discovery over loopback uses
             multicast already. Only here: on a host with several interfaces a writer sends a
             multicast datagram out of each (every reader receives it twice), and between hosts
             multicast may not be routed at all while unicast is. One group for every topic:
             with a second group on the same port (one per hot topic) no radar frame arrived and
             the run stalled.
             And a unicast locator (port 0: 7411 + 250 × domain + 2 × participant id): the code
             gives every reader the group as its only locator, so that each writer still sends
             one datagram to all its readers while a reader's ACKNACK goes to the writer alone.
             With the group as the writers' only locator, every participant received every
             reader's ACKNACK to every writer: 76 % of all UDP receptions with 16 agents at
             20 Hz (64,000/s, now 15,600/s), a count that grows as N³ (participant.cpp). -->
        <defaultMulticastLocatorList>
          <locator>
            <udpv4>
              <address>239.255.0.1</address>
              <port>0</port>
            </udpv4>
          </locator>
        </defaultMulticastLocatorList>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
              <port>0</port>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <clientAnnouncementPeriod>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>4</sec>
              <nanosec>0</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>skein_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="skein_participant_shm">
      <rtps>
        <builtin>
          <discovery_config>
            <clientAnnouncementPeriod>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>4</sec>
              <nanosec>0</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>skein_shm</transport_id>
          <transport_id>skein_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="skein_loopback_shm">
      <rtps>
        <builtin>
          <discovery_config>
            <clientAnnouncementPeriod>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>4</sec>
              <nanosec>0</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>skein_shm</transport_id>
          <transport_id>skein_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- skein/agent_state: each agent's own state, keyed by agent_id. Liveliness MANUAL_BY_TOPIC:
         every write asserts it; a writer that stops writing (killed, hung, cut off) is reported
         lost within the lease. AUTOMATIC liveliness does not report a killed writer in 2.9.1
         while another participant of the domain lives (upstream issue #4373). Leases under
         ~250 ms gave false losses under CPU load. TRANSIENT_LOCAL (with the keep-last history):
         a reader that matches late — a peer still in discovery, a late supervisor — still gets
         the samples written before the match, so no lockstep tick can be lost at start-up. -->
    <data_writer profile_name="skein_agent_state_writer">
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
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </lease_duration>
        </liveliness>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="skein_agent_state_reader">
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
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </lease_duration>
        </liveliness>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- skein/radar_track: the radar's frames, one per tick with every agent's tracks (one
         writer, not keyed; RadarTrack.idl says why). Liveliness MANUAL_BY_TOPIC like agent_state
         (the radar asserts it while it waits): a killed or frozen radar is reported within the
         lease (the scenario's faults.lease_s overrides it). A frame's bound (64 agents × 16 obstacles) is far above what it carries, so its
         history allocates each sample at its real size (DYNAMIC_REUSABLE) instead of
         preallocating the bound: preallocated, an agent's RSS grew from 19 to 26 MB. -->
    <data_writer profile_name="skein_radar_track_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </lease_duration>
        </liveliness>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="skein_radar_track_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </lease_duration>
        </liveliness>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- skein/group_decision: the current decision of every group, keyed by group_id; a late
         joiner gets the last one of each group (transient local, keep last 1). -->
    <data_writer profile_name="skein_group_decision_writer">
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="skein_group_decision_reader">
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
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>

    <!-- skein/event: the run's event log, no key; a late joiner (the supervisor) gets the last
         4096 events (transient local, keep all, bounded). -->
    <data_writer profile_name="skein_event_writer">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="skein_event_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
