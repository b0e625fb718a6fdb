// In-process DDS tests: two participants in one binary on the loopback profile with shared
// memory (skein_loopback_shm: what --shm runs use; the process tests cover the UDP default), a
// domain id derived from the PID, topics suffixed per test. Every wait has a hard timeout; nothing
// sleeps to synchronise. Each test deletes its participants and then checks that none of this
// process's shared-memory files is left in /dev/shm.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include "dds_test_util.hpp"

#include "skein/msg/AgentStatePubSubTypes.h"
#include "skein/transport/guid_identity.hpp"
#include "skein/transport/participant.hpp"
#include "skein/transport/peer_directory.hpp"
#include "skein/transport/qos_profiles.hpp"
#include "skein/transport/wire.hpp"

namespace skein::transport {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr auto kMatchTimeout = 10s;
constexpr auto kDataTimeout = 10s;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

class DdsTest : public ::testing::Test {
 protected:
  std::string tag() const {
    return ::testing::UnitTest::GetInstance()->current_test_info()->name();
  }
  ParticipantOptions options(const std::string& role, std::uint32_t id) const {
    return test::loopback(role, id, tag());
  }
  // Call while the test's participants exist: remembers which /dev/shm files are this
  // process's, so that TearDown checks exactly those.
  void record_shm() { shm_.record_own(); }

  void TearDown() override {
    // The test's participants are gone (they are locals of the test body).
    EXPECT_FALSE(shm_.empty()) << "record_shm() was not called while participants existed";
    const std::set<std::string> left = shm_.leftovers();
    shm_.remove(left);  // only our own files, never another process's
    std::string names;
    for (const std::string& n : left) {
      names += " " + n;
    }
    EXPECT_TRUE(left.empty()) << "left in /dev/shm after deleting the participants:" << names;
  }

  // Every status event a reader reported, and how far the test has looked.
  struct EventLog {
    std::vector<ReaderEvent> all;
    std::size_t next = 0;
  };

  // Waits for the next event of a kind after the ones already looked at; nullopt on timeout.
  template <class Msg>
  static std::optional<ReaderEvent> wait_event(Reader<Msg>& r, ReaderEventKind kind,
                                               std::chrono::nanoseconds timeout, EventLog& log) {
    const Clock::time_point deadline = Clock::now() + timeout;
    for (;;) {
      r.drain_events(log.all);
      for (; log.next < log.all.size(); ++log.next) {
        if (log.all[log.next].kind == kind) {
          return log.all[log.next++];
        }
      }
      const Clock::time_point now = Clock::now();
      if (now >= deadline) {
        return std::nullopt;
      }
      r.wait_for([](const MailboxView<Msg>& v) { return !v.events.empty(); }, deadline - now);
    }
  }

  test::ShmFiles shm_;
};

msg::AgentState agent_state(std::uint32_t id, std::uint64_t tick) {
  membership::PeerState v;
  v.tick = tick;
  v.t = 0.1 + 0.2 * static_cast<double>(id);  // not representable exactly: bit-exactness check
  v.incarnation = 1000U + id;
  v.id = id;
  v.state.p_W = Eigen::Vector3d(1.0 / 3.0 * id, -2.0 / 7.0, std::nextafter(10.0, 11.0));
  v.state.V = 20.0 + 1e-13 * id;
  v.state.psi = -3.141592653589793;
  v.command.V_c = 21.0;
  v.group = 1;
  v.leader = 1;
  return to_msg(v, 0x0123456789abcdefULL);
}

TEST_F(DdsTest, GivenTwelveAgentsWhenEachPublishesThenAllArriveBitExactWithWriterGuid) {
  constexpr std::uint32_t kAgents = 12;  // more than Fast DDS's default 10 instances
  const Clock::time_point t0 = Clock::now();
  Participant pub(options("test", 1));
  Participant sub(options("test", 2));
  EXPECT_EQ(pub.name(), "skein/test/1");
  EXPECT_EQ(pub.topic_name(TopicId::kAgentState).rfind("skein/agent_state_", 0), 0U);
  auto writer = pub.make_writer<msg::AgentState>({.max_instances = kAgents});
  auto reader = sub.make_reader<msg::AgentState>({.max_instances = kAgents});
  record_shm();
  ASSERT_TRUE(writer.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_matched(1, kMatchTimeout));
  const double discovery_ms = ms_since(t0);
  RecordProperty("discovery_ms", std::to_string(discovery_ms));
  std::printf("[ measured ] two participants created and matched in %.1f ms\n", discovery_ms);

  for (std::uint32_t id = 1; id <= kAgents; ++id) {
    ASSERT_TRUE(writer.write(agent_state(id, 7)));
  }
  ASSERT_TRUE(reader.wait_for(
      [&](const MailboxView<msg::AgentState>& v) { return v.samples.size() >= kAgents; },
      kDataTimeout))
      << "only " << reader.pending() << " of " << kAgents << " samples arrived";
  std::vector<Sample<msg::AgentState>> got;
  reader.drain(got);
  ASSERT_EQ(got.size(), kAgents);
  std::set<std::uint32_t> ids;
  for (const Sample<msg::AgentState>& s : got) {
    ids.insert(s.msg.agent_id());
    EXPECT_TRUE(s.msg == agent_state(s.msg.agent_id(), 7));  // every field, doubles bit for bit
    EXPECT_EQ(s.writer_guid, writer.guid());
    EXPECT_GT(s.source_timestamp_ns, 0);
  }
  EXPECT_EQ(ids.size(), kAgents);
  std::vector<ReaderEvent> events;
  reader.drain_events(events);
  for (const ReaderEvent& e : events) {
    EXPECT_NE(e.kind, ReaderEventKind::kSampleRejected) << e.detail;
    EXPECT_NE(e.kind, ReaderEventKind::kListenerError) << e.detail;
  }
}

// The pitfall behind WriterOptions/ReaderOptions::max_instances (DESIGN.md §5): a reader that
// keeps 10 instances loses the 11th and 12th agent for good, even though its listener takes every
// sample at once. The only trace is a sample-rejected status, which the reader reports.
TEST_F(DdsTest, GivenAReaderSizedForTenWhenTwelveAgentsPublishThenTwoAreRejectedAndReported) {
  Participant pub(options("test", 1));
  Participant sub(options("test", 2));
  auto writer = pub.make_writer<msg::AgentState>({.max_instances = 12});
  auto reader = sub.make_reader<msg::AgentState>({.max_instances = 10});
  record_shm();
  ASSERT_TRUE(reader.wait_matched(1, kMatchTimeout));
  for (std::uint32_t id = 1; id <= 12; ++id) {
    ASSERT_TRUE(writer.write(agent_state(id, 1)));
  }
  EventLog seen;
  const std::optional<ReaderEvent> rejected =
      wait_event(reader, ReaderEventKind::kSampleRejected, kDataTimeout, seen);
  ASSERT_TRUE(rejected.has_value());
  EXPECT_NE(rejected->detail.find("max_instances"), std::string::npos) << rejected->detail;
  ASSERT_TRUE(reader.wait_for(
      [](const MailboxView<msg::AgentState>& v) { return v.samples.size() >= 10; }, kDataTimeout));
  std::vector<msg::AgentState> got;
  reader.drain(got);
  EXPECT_EQ(got.size(), 10U);
}

// The shipped XML as Fast DDS 2.9.1's own parser reads it (strict: an unknown element or value
// fails the whole file), value by value. The Debian package ships no XSD; see the report.
// A participant's directory of the others (ParticipantOptions::peers, what app::all_gone
// reads): another participant, once discovered, is there by its GUID; once it left, it is
// gone. The directory outlives the participant: closing it makes what only it saw gone too.
TEST_F(DdsTest, GivenAParticipantThatLeavesThenItIsGoneInTheOthersDirectory) {
  const auto dir = std::make_shared<PeerDirectory>();
  ParticipantOptions oa = options("agent", 1);
  oa.peers = dir;
  std::optional<Participant> a(std::in_place, oa);
  std::optional<Participant> b(std::in_place, options("agent", 3));
  std::optional<Participant> c(std::in_place, options("agent", 4));
  record_shm();
  const std::string gb = b->guid(), gc = c->guid();
  // GUID -> there (true) or gone (false); absent: never discovered.
  const auto known = [&] {
    std::map<std::string, bool> out;
    for (const PeerDirectory::Entry& e : dir->entries()) {
      out[e.guid] = !e.gone.has_value();
    }
    return out;
  };
  const auto wait = [&](const std::map<std::string, bool>& want) {
    const Clock::time_point deadline = Clock::now() + kMatchTimeout;
    while (known() != want) {
      if (Clock::now() >= deadline) {
        return false;
      }
      std::this_thread::sleep_for(10ms);
    }
    return true;
  };
  ASSERT_TRUE(wait({{gb, true}, {gc, true}})) << "agent 3 or 4 was not discovered";
  EXPECT_EQ(&a->peers(), dir.get());
  b.reset();  // left
  ASSERT_TRUE(wait({{gb, false}, {gc, true}})) << "agent 3 left, and is not gone in the directory";
  a.reset();  // this process's only participant closed: agent 4, still there, is gone for it
  EXPECT_EQ(known(), (std::map<std::string, bool>{{gb, false}, {gc, false}}));
}

TEST_F(DdsTest, GivenTheShippedProfilesWhenLoadedThenEveryQosIsAsDocumented) {
  namespace dds = eprosima::fastdds::dds;
  using eprosima::fastrtps::Duration_t;
  Participant p(options("test", 1));
  record_shm();
  EXPECT_FALSE(p.profiles().file.empty());

  const dds::DomainParticipantQos pq = p.participant_qos();
  EXPECT_EQ(pq.name().to_string(), "skein/test/1");
  const auto& disc = pq.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(disc.leaseDuration, Duration_t(4, 0));
  EXPECT_EQ(disc.leaseDuration_announcementperiod, Duration_t(0, 500000000));
  EXPECT_EQ(disc.initial_announcements.count, 5U);
  EXPECT_EQ(disc.initial_announcements.period, Duration_t(0, 100000000));
  EXPECT_FALSE(pq.transport().use_builtin_transports);
  // skein_loopback_shm (the fixture's): shared memory and UDP on 127.0.0.1 only; skein_loopback,
  // the default: UDP on 127.0.0.1 only (no shared memory, see the XML). Test traffic stays on
  // loopback.
  auto transports = [](const dds::DomainParticipantQos& q, bool* shm, bool* udp_loopback_only) {
    *shm = false;
    *udp_loopback_only = false;
    for (const auto& t : q.transport().user_transports) {
      if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
        *shm = true;
      }
      if (auto udp =
              std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
        *udp_loopback_only = udp->interfaceWhiteList == std::vector<std::string>{"127.0.0.1"};
        EXPECT_EQ(udp->receiveBufferSize, 4194304U);  // the XML says why
      }
    }
    return q.transport().user_transports.size();
  };
  bool shm = false;
  bool udp_loopback_only = false;
  EXPECT_EQ(transports(pq, &shm, &udp_loopback_only), 2U);
  EXPECT_TRUE(shm);
  EXPECT_TRUE(udp_loopback_only);
  {
    ParticipantOptions udp = options("test", 2);
    udp.profile = std::string(kLoopbackProfile);
    Participant pu(udp);
    EXPECT_EQ(transports(pu.participant_qos(), &shm, &udp_loopback_only), 1U);
    EXPECT_FALSE(shm);
    EXPECT_TRUE(udp_loopback_only);
  }

  const Duration_t half_s(0, 500000000);
  const Duration_t one_s(1, 0);
  const Duration_t hb(0, 100000000);
  {
    const dds::DataWriterQos w = p.writer_qos<msg::AgentState>({.max_instances = 1});
    const dds::DataReaderQos r = p.reader_qos<msg::AgentState>({.max_instances = 30});
    EXPECT_EQ(w.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(w.history().kind, dds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(w.history().depth, 32);
    EXPECT_EQ(w.liveliness().kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(w.liveliness().lease_duration, half_s);
    // No deadline: nothing acts on one, and STATIC endpoint discovery cannot describe it.
    EXPECT_EQ(w.deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod, hb);
    EXPECT_TRUE(w.reliable_writer_qos().disable_heartbeat_piggyback);
    EXPECT_EQ(w.data_sharing().kind(), dds::OFF);
    EXPECT_EQ(r.liveliness().kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(r.liveliness().lease_duration, half_s);
    EXPECT_EQ(r.deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(r.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    // Sized from the swarm: 30 agents × depth 32.
    EXPECT_EQ(r.resource_limits().max_instances, 30);
    EXPECT_EQ(r.resource_limits().max_samples_per_instance, 32);
    EXPECT_EQ(r.resource_limits().max_samples, 30 * 32);
    // Options override the profile's deadline.
    const dds::DataReaderQos r2 =
        p.reader_qos<msg::AgentState>({.max_instances = 2, .deadline_s = 1.0});
    EXPECT_EQ(r2.deadline().period, one_s);
    // And the heartbeat period (real time's, app::per_tick_heartbeat_s).
    const dds::DataWriterQos w2 =
        p.writer_qos<msg::AgentState>({.max_instances = 1, .heartbeat_period_s = 0.25});
    EXPECT_EQ(w2.reliable_writer_qos().times.heartbeatPeriod, Duration_t(0, 250000000));
    EXPECT_THROW(
        (void)p.writer_qos<msg::AgentState>({.max_instances = 1, .heartbeat_period_s = 0.0}),
        std::invalid_argument);
  }
  {
    // Frames: not keyed, so the profile's limits stand (no max_instances).
    const dds::DataWriterQos w = p.writer_qos<msg::RadarTrack>();
    const dds::DataReaderQos r = p.reader_qos<msg::RadarTrack>();
    EXPECT_EQ(w.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.history().depth, 32);
    EXPECT_EQ(r.history().depth, 32);
    EXPECT_EQ(w.deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(r.deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(w.liveliness().kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_TRUE(w.reliable_writer_qos().disable_heartbeat_piggyback);
    // Samples at their real size, not the frame's bound (RSS).
    EXPECT_EQ(w.endpoint().history_memory_policy,
              eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE);
    EXPECT_EQ(r.endpoint().history_memory_policy,
              eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE);
    EXPECT_EQ(w.resource_limits().max_samples, 32);
  }
  {
    const dds::DataWriterQos w = p.writer_qos<msg::GroupDecision>({.max_instances = 5});
    const dds::DataReaderQos r = p.reader_qos<msg::GroupDecision>({.max_instances = 5});
    EXPECT_EQ(w.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(r.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(w.history().kind, dds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(w.history().depth, 1);
    EXPECT_EQ(r.history().depth, 1);
    EXPECT_TRUE(w.reliable_writer_qos().disable_heartbeat_piggyback);
  }
  {
    const dds::DataWriterQos w = p.writer_qos<msg::Event>();
    const dds::DataReaderQos r = p.reader_qos<msg::Event>();
    EXPECT_EQ(w.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(w.history().kind, dds::KEEP_ALL_HISTORY_QOS);
    EXPECT_EQ(r.history().kind, dds::KEEP_ALL_HISTORY_QOS);
    EXPECT_EQ(w.resource_limits().max_samples, 4096);
    EXPECT_EQ(r.resource_limits().max_samples, 4096);
    EXPECT_FALSE(w.reliable_writer_qos().disable_heartbeat_piggyback);  // rare; keep-all
  }
}

TEST_F(DdsTest, GivenAParticipantLeaseThenEveryEndpointWithLivelinessHasIt) {
  ParticipantOptions o = options("test", 1);
  o.liveliness_lease_s = 0.75;
  Participant p(o);
  record_shm();
  const Duration_t lease(0, 750000000);
  EXPECT_EQ(p.writer_qos<msg::AgentState>({.max_instances = 1}).liveliness().lease_duration, lease);
  EXPECT_EQ(p.reader_qos<msg::AgentState>({.max_instances = 1}).liveliness().lease_duration, lease);
  EXPECT_EQ(p.writer_qos<msg::RadarTrack>().liveliness().lease_duration, lease);
  EXPECT_EQ(p.reader_qos<msg::RadarTrack>().liveliness().lease_duration, lease);
  // Topics without MANUAL_BY_TOPIC liveliness keep their profile's.
  EXPECT_NE(p.writer_qos<msg::Event>().liveliness().lease_duration, lease);
}

TEST_F(DdsTest, GivenKeyedEndpointsWithoutMaxInstancesWhenMadeThenTheyThrow) {
  Participant p(options("test", 1));
  record_shm();
  EXPECT_THROW(p.make_writer<msg::AgentState>(), std::invalid_argument);
  EXPECT_THROW(p.make_reader<msg::AgentState>(), std::invalid_argument);
  EXPECT_NO_THROW(p.make_reader<msg::RadarTrack>());  // frames: not keyed
  EXPECT_THROW(p.make_reader<msg::GroupDecision>({.max_instances = kMaxInstancesLimit + 1}),
               std::invalid_argument);
  EXPECT_NO_THROW(p.make_reader<msg::Event>());  // unkeyed: bounded by the profile
  EXPECT_THROW(p.make_writer<msg::Event>({.profile = "no_such_profile"}), std::runtime_error);
}

TEST_F(DdsTest, GivenBadParticipantOptionsWhenConstructedThenThrowsNamingTheValue) {
  ParticipantOptions o = options("test", 1);
  o.domain_id = 102;
  try {
    Participant p(o);
    ADD_FAILURE() << "domain 102 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("102"), std::string::npos) << e.what();
  }
  o.domain_id = -1;
  EXPECT_THROW(Participant{o}, std::invalid_argument);
  o = options("test", 1);
  o.profile = "no_such_participant_profile";
  EXPECT_THROW(Participant{o}, std::runtime_error);
  o = options("test", 1);
  o.profiles_file = "/nonexistent/skein_profiles.xml";
  if (std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") == nullptr) {
    EXPECT_THROW(Participant{o}, std::runtime_error);
  }
  // A good one, so that TearDown has files to check.
  Participant ok(options("test", 1));
  record_shm();
}

TEST_F(DdsTest, GivenALiveWriterWhenItStopsWritingThenLivelinessLostWithinTheLease) {
  Participant pub(options("agent", 4));
  Participant sub(options("supervisor", 0));
  auto writer = pub.make_writer<msg::AgentState>({.max_instances = 1});
  auto reader = sub.make_reader<msg::AgentState>({.max_instances = 4});
  record_shm();
  ASSERT_TRUE(reader.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(writer.write(agent_state(4, 1)));
  EventLog seen;
  const std::optional<ReaderEvent> alive =
      wait_event(reader, ReaderEventKind::kWriterAlive, kDataTimeout, seen);
  ASSERT_TRUE(alive.has_value());
  EXPECT_EQ(alive->writer_guid, writer.guid());

  // A writer that writes nothing but asserts its liveliness well within the lease (an agent
  // waiting at a lockstep barrier) stays alive: no loss over three leases.
  for (int i = 0; i < 15; ++i) {
    ASSERT_TRUE(writer.assert_liveliness());
    EXPECT_FALSE(wait_event(reader, ReaderEventKind::kWriterLost, 100ms, seen).has_value())
        << "lost although it asserted liveliness every 100 ms";
  }

  // MANUAL_BY_TOPIC, lease 0.5 s (profile): a writer that falls silent is lost ~0.5 s later.
  const Clock::time_point last = Clock::now();  // the lease runs from the last assertion
  ASSERT_TRUE(writer.assert_liveliness());
  const std::optional<ReaderEvent> lost =
      wait_event(reader, ReaderEventKind::kWriterLost, 5s, seen);
  ASSERT_TRUE(lost.has_value()) << "no liveliness loss within 5 s";
  const double lost_ms = ms_since(last);
  RecordProperty("liveliness_lost_ms", std::to_string(lost_ms));
  std::printf("[ measured ] writer silent -> liveliness lost after %.1f ms (lease 500 ms)\n",
              lost_ms);
  EXPECT_GE(lost_ms, 450.0);   // never before the lease
  EXPECT_LE(lost_ms, 3000.0);  // generous: ctest -j on two busy cores
  EXPECT_EQ(lost->writer_guid, writer.guid());
  ASSERT_TRUE(lost->key.has_value());
  EXPECT_EQ(*lost->key, 4U);  // the agent id, through the writer → key map
  EXPECT_FALSE(lost->alive);

  // Not checked here: that writing again brings the writer back. With both participants in
  // one process, Fast DDS 2.9.1 reports the loss twice and then no recovery in about half the
  // runs (across processes it reports one loss and the recovery at the next sample, see
  // GivenAWriterProcessWhenKilledThenLivelinessLostWithinTheLease).
}

// The child process of the next test: this same binary, started with
// --gtest_filter=DdsChild.DISABLED_WriterUntilKilled --gtest_also_run_disabled_tests and
// SKEIN_DDS_CHILD_DOMAIN / SKEIN_DDS_CHILD_SUFFIX. It writes for 0.5 s, falls silent for 1.2 s,
// then writes until it is killed (and gives up by itself after 30 s).
TEST(DdsChild, DISABLED_WriterUntilKilled) {
  const char* domain = std::getenv("SKEIN_DDS_CHILD_DOMAIN");
  const char* suffix = std::getenv("SKEIN_DDS_CHILD_SUFFIX");
  if (domain == nullptr || suffix == nullptr) {
    GTEST_SKIP() << "only run by GivenAWriterProcessWhenKilledThenLivelinessLostWithinTheLease";
  }
  ParticipantOptions o;
  o.domain_id = std::atoi(domain);
  o.profile = std::string(kLoopbackShmProfile);
  o.role = "agent";
  o.id = 5;
  o.topic_suffix = suffix;
  Participant p(o);
  auto writer = p.make_writer<msg::AgentState>({.max_instances = 1});
  ASSERT_TRUE(writer.wait_matched(1, kMatchTimeout));
  std::uint64_t tick = 0;
  auto write_for = [&](std::chrono::milliseconds span) {
    const Clock::time_point end = Clock::now() + span;
    while (Clock::now() < end) {
      writer.write(agent_state(5, tick++));
      std::this_thread::sleep_for(10ms);  // the writer's own rate, not synchronisation
    }
  };
  write_for(500ms);
  std::this_thread::sleep_for(1200ms);  // silent: the reader must see the loss
  write_for(30s);
}

// Across processes, as the swarm runs: a writer that falls silent is lost within the lease and
// comes back with its next sample; a SIGKILLed writer is lost within the lease, and its
// /dev/shm files stay behind (DESIGN.md §4): the test removes exactly those.
TEST_F(DdsTest, GivenAWriterProcessWhenKilledThenLivelinessLostWithinTheLease) {
  const std::string suffix = "_" + std::to_string(::getpid()) + "_" + tag();
  test::ShmFiles child_files;
  {
    Participant sub(options("supervisor", 0));
    auto reader = sub.make_reader<msg::AgentState>({.max_instances = 8});
    record_shm();
    ParticipantOptions o = options("supervisor", 0);  // same domain and topic suffix
    test::ChildProcess child_process(
        test::ChildProcess::self_test("DdsChild.DISABLED_WriterUntilKilled"),
        {"SKEIN_DDS_CHILD_DOMAIN=" + std::to_string(o.domain_id),
         "SKEIN_DDS_CHILD_SUFFIX=" + o.topic_suffix});
    ASSERT_TRUE(child_process.started());
    const pid_t child = child_process.pid();

    EventLog seen;
    const std::optional<ReaderEvent> alive =
        wait_event(reader, ReaderEventKind::kWriterAlive, 20s, seen);
    ASSERT_TRUE(alive.has_value()) << "the writer process never became alive";
    child_files.record(std::to_string(child));
    ASSERT_TRUE(wait_event(reader, ReaderEventKind::kWriterLost, 5s, seen).has_value())
        << "its silence was not detected";
    const std::optional<ReaderEvent> back =
        wait_event(reader, ReaderEventKind::kWriterAlive, 5s, seen);
    ASSERT_TRUE(back.has_value()) << "not alive again after it resumed writing";
    EXPECT_EQ(back->writer_guid, alive->writer_guid);
    EXPECT_EQ(back->key, std::optional<std::uint32_t>(5U));

    child_files.record(std::to_string(child));
    const Clock::time_point killed = Clock::now();
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    const std::optional<ReaderEvent> lost =
        wait_event(reader, ReaderEventKind::kWriterLost, 5s, seen);
    ASSERT_TRUE(lost.has_value()) << "the SIGKILL was not detected within 5 s";
    const double lost_ms = ms_since(killed);
    RecordProperty("sigkill_to_lost_ms", std::to_string(lost_ms));
    std::printf("[ measured ] writer process SIGKILLed -> liveliness lost after %.1f ms\n",
                lost_ms);
    EXPECT_LE(lost_ms, 3000.0);
    EXPECT_EQ(lost->writer_guid, alive->writer_guid);
  }
  // Our participant is gone: the killed child's files are mapped by nobody now. They are
  // the child's (recorded from its /proc entries), so removing them removes nobody else's.
  const std::set<std::string> left = child_files.leftovers();
  std::printf("[ measured ] the SIGKILLed writer left %zu files in /dev/shm (removed)\n",
              left.size());
  child_files.remove(left);
  EXPECT_TRUE(child_files.leftovers().empty());
}

TEST_F(DdsTest, GivenALiveWriterWhenItsParticipantIsDeletedThenTheReaderIsTold) {
  auto pub = std::make_unique<Participant>(options("agent", 2));
  Participant sub(options("supervisor", 0));
  auto writer = pub->make_writer<msg::AgentState>({.max_instances = 1});
  auto reader = sub.make_reader<msg::AgentState>({.max_instances = 4});
  record_shm();
  ASSERT_TRUE(reader.wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(writer.write(agent_state(2, 1)));
  EventLog seen;
  ASSERT_TRUE(wait_event(reader, ReaderEventKind::kWriterAlive, kDataTimeout, seen));
  const std::string guid = writer.guid();

  const Clock::time_point deleted = Clock::now();
  pub.reset();  // deletes the writer's DDS entity and the participant; `writer` is now inert
  EXPECT_FALSE(writer.write(agent_state(2, 2)));
  const std::optional<ReaderEvent> lost =
      wait_event(reader, ReaderEventKind::kWriterLost, 5s, seen);
  ASSERT_TRUE(lost.has_value());
  const double lost_ms = ms_since(deleted);
  RecordProperty("deleted_to_lost_ms", std::to_string(lost_ms));
  std::printf("[ measured ] writer participant deleted -> liveliness lost after %.1f ms\n",
              lost_ms);
  EXPECT_EQ(lost->writer_guid, guid);
  EXPECT_EQ(lost->key, std::optional<std::uint32_t>(2U));
  EXPECT_TRUE(wait_event(reader, ReaderEventKind::kWriterUnmatched, 5s, seen).has_value());
}

// Whose readers a writer matched: their GUIDs name their participants' RTPS ids (the port
// plan's, which app::ReaderSeats checks), and one that goes is gone from the list.
TEST_F(DdsTest, GivenReadersOfTwoParticipantsThenTheWriterKnowsWhoseTheyAre) {
  ParticipantOptions po = options("agent", 2);
  po.participant_id = 42;
  ParticipantOptions so = options("supervisor", 0);
  so.participant_id = 43;
  Participant pub(po);
  Participant sub(so);
  auto writer = pub.make_writer<msg::AgentState>({.max_instances = 1});
  auto own = pub.make_reader<msg::AgentState>({.max_instances = 4});
  auto other = std::make_unique<Reader<msg::AgentState>>(
      sub.make_reader<msg::AgentState>({.max_instances = 4}));
  record_shm();
  ASSERT_TRUE(writer.wait_matched(2, kMatchTimeout));
  std::multiset<std::uint32_t> ids;
  for (const std::string& g : writer.matched_readers()) {
    ASSERT_TRUE(participant_id_of(g).has_value()) << g;
    ids.insert(*participant_id_of(g));
  }
  EXPECT_EQ(ids, (std::multiset<std::uint32_t>{42U, 43U}));

  other.reset();
  const Clock::time_point deadline = Clock::now() + kMatchTimeout;
  while (writer.matched_readers().size() > 1 && Clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);  // bounded: the unmatch comes from DDS's own thread
  }
  const std::vector<std::string> left = writer.matched_readers();
  ASSERT_EQ(left.size(), 1U);
  EXPECT_EQ(participant_id_of(left.front()), std::optional<std::uint32_t>(42U));
  EXPECT_EQ(writer.matched(), 1);
}

TEST_F(DdsTest, GivenADeadlineWhenAnInstanceFallsSilentThenDeadlineMissedNamesItsKey) {
  Participant pub(options("radar", 0));
  Participant sub(options("agent", 3));
  auto writer = pub.make_writer<msg::AgentState>({.max_instances = 8, .deadline_s = 0.3});
  auto reader = sub.make_reader<msg::AgentState>({.max_instances = 8, .deadline_s = 0.3});
  record_shm();
  ASSERT_TRUE(reader.wait_matched(1, kMatchTimeout));
  msg::AgentState m;
  m.agent_id(3);
  ASSERT_TRUE(writer.write(m));
  ASSERT_TRUE(reader.take(kDataTimeout).has_value());
  EventLog seen;
  const std::optional<ReaderEvent> missed =
      wait_event(reader, ReaderEventKind::kDeadlineMissed, 5s, seen);
  ASSERT_TRUE(missed.has_value());
  EXPECT_EQ(missed->key, std::optional<std::uint32_t>(3U));
}

TEST_F(DdsTest, GivenDecisionsPublishedBeforeAReaderExistsWhenItJoinsThenItGetsTheLastOfEach) {
  Participant leader(options("agent", 1));
  auto writer = leader.make_writer<msg::GroupDecision>({.max_instances = 8});
  auto decision = [](std::uint32_t group, std::uint32_t epoch) {
    GroupDecisionValues v;
    v.tick = epoch;
    v.group.id = group;
    v.group.epoch = epoch;
    v.group.leader = group;
    v.group.members = {group, group + 2};
    v.publisher = group;
    msg::GroupDecision m;
    EXPECT_TRUE(to_msg(v, m));
    return m;
  };
  ASSERT_TRUE(writer.write(decision(1, 1)));
  ASSERT_TRUE(writer.write(decision(1, 2)));  // keep-last 1: replaces epoch 1
  ASSERT_TRUE(writer.write(decision(2, 1)));

  // Events: transient local too.
  auto events = leader.make_writer<msg::Event>();
  for (int i = 0; i < 20; ++i) {
    sim::EventRecord ev;
    ev.tick = static_cast<std::uint64_t>(i);
    ev.type = "avoid_start";
    msg::Event e;
    ASSERT_TRUE(to_msg(ev, 0, "agent 1", 0, e));
    ASSERT_TRUE(events.write(e));
  }

  // The late joiner.
  Participant late(options("supervisor", 0));
  auto reader = late.make_reader<msg::GroupDecision>({.max_instances = 8});
  auto event_reader = late.make_reader<msg::Event>();
  record_shm();
  ASSERT_TRUE(reader.wait_for(
      [](const MailboxView<msg::GroupDecision>& v) { return v.samples.size() >= 2; },
      kDataTimeout));
  std::vector<msg::GroupDecision> got;
  reader.drain(got);
  std::map<std::uint32_t, std::uint32_t> epoch_of;
  for (const msg::GroupDecision& d : got) {
    epoch_of[d.group_id()] = d.epoch();
  }
  EXPECT_EQ(got.size(), 2U);
  EXPECT_EQ(epoch_of[1], 2U);
  EXPECT_EQ(epoch_of[2], 1U);
  // A group that ceases to exist is disposed; the reader is told which one.
  ASSERT_TRUE(writer.dispose(decision(2, 1)));
  EventLog seen;
  const std::optional<ReaderEvent> disposed =
      wait_event(reader, ReaderEventKind::kInstanceDisposed, kDataTimeout, seen);
  ASSERT_TRUE(disposed.has_value());
  EXPECT_EQ(disposed->key, std::optional<std::uint32_t>(2U));

  ASSERT_TRUE(event_reader.wait_for(
      [](const MailboxView<msg::Event>& v) { return v.samples.size() >= 20; }, kDataTimeout));
  std::vector<msg::Event> evs;
  event_reader.drain(evs);
  ASSERT_EQ(evs.size(), 20U);
  for (std::size_t i = 0; i < evs.size(); ++i) {
    EXPECT_EQ(evs[i].tick(), i);  // in order
  }
}

TEST_F(DdsTest, GivenWritersThatOutliveTheirParticipantWhenUsedThenInertNotCrashing) {
  auto p = std::make_unique<Participant>(options("test", 1));
  auto writer = p->make_writer<msg::AgentState>({.max_instances = 1});
  auto reader = p->make_reader<msg::AgentState>({.max_instances = 1});
  record_shm();
  p->close();
  EXPECT_FALSE(writer.write(agent_state(1, 1)));
  EXPECT_FALSE(writer.assert_liveliness());
  EXPECT_FALSE(reader.take(10ms).has_value());
  p.reset();
  // writer and reader are destroyed after the participant: nothing to delete twice.
}

TEST_F(DdsTest, GivenFastrtpsDefaultProfilesFileWhenSetThenItIsUsedInsteadOfOurs) {
  // Fast DDS reads FASTRTPS_DEFAULT_PROFILES_FILE once per process, at its first participant:
  // this test must run in a process of its own (ctest runs each test so).
  const std::filesystem::path xml = std::filesystem::temp_directory_path() /
                                    ("skein_env_profiles_" + std::to_string(::getpid()) + ".xml");
  {
    std::ifstream ours(profiles_path());
    std::string text((std::istreambuf_iterator<char>(ours)), std::istreambuf_iterator<char>());
    // A user's copy with one more participant profile.
    const std::string extra =
        "<participant profile_name=\"user_env_profile\"><rtps><useBuiltinTransports>true"
        "</useBuiltinTransports></rtps></participant>\n    <participant "
        "profile_name=\"skein_participant\">";
    text.replace(text.find("<participant profile_name=\"skein_participant\">"),
                 std::string("<participant profile_name=\"skein_participant\">").size(), extra);
    std::ofstream(xml) << text;
  }
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", xml.c_str(), 1);
  ParticipantOptions o = options("test", 1);
  o.profile = "user_env_profile";
  o.profiles_file = "/nonexistent/ignored_when_the_variable_is_set.xml";
  std::optional<Participant> p;
  try {
    p.emplace(o);
  } catch (const std::runtime_error& e) {
    ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    std::filesystem::remove(xml);
    Participant fallback(options("test", 1));
    record_shm();
    GTEST_SKIP() << "Fast DDS already read its default profiles in this process (run this test "
                    "alone, as ctest does): "
                 << e.what();
  }
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  std::filesystem::remove(xml);
  record_shm();
  EXPECT_TRUE(p->profiles().from_env);
  EXPECT_EQ(p->profiles().file, xml.string());
  EXPECT_NO_THROW(p->make_reader<msg::Event>());
}

// The UDP-only loopback profile (what `--loopback` runs use) sends user data to a multicast group:
// a writer with several readers sends each sample once (XML). This checks that it is configured,
// that a loopback participant really listens on the group at its domain's user multicast port, and
// that two readers behind that one locator both get every sample in order. The network profile
// and the shared-memory profiles stay unicast.
TEST(DdsMulticastTest, GivenLoopbackParticipantsWhenAWriterHasTwoReadersThenBothGetEverySample) {
  namespace dds = eprosima::fastdds::dds;
  auto loopback_udp = [](std::uint32_t id) {
    ParticipantOptions o = test::loopback("test", id, "multicast");
    o.profile = std::string(kLoopbackProfile);
    return o;
  };
  Participant pub(loopback_udp(1));
  Participant sub_a(loopback_udp(2));
  Participant sub_b(loopback_udp(3));

  auto multicast_of = [](const std::string& profile) {
    dds::DomainParticipantQos q;
    EXPECT_EQ(
        dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(profile, q),
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        << profile;
    std::vector<std::string> out;
    for (const eprosima::fastrtps::rtps::Locator_t& l :
         q.wire_protocol().default_multicast_locator_list) {
      out.push_back(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l) + ":" +
                    std::to_string(l.port));
    }
    return out;
  };
  EXPECT_EQ(multicast_of(std::string(kLoopbackProfile)),
            std::vector<std::string>{"239.255.0.1:0"});  // port 0: the domain's, filled by Fast DDS
  EXPECT_TRUE(multicast_of(std::string(kParticipantProfile)).empty());
  EXPECT_TRUE(multicast_of(std::string(kLoopbackShmProfile)).empty());
  EXPECT_TRUE(multicast_of(std::string(kParticipantShmProfile)).empty());

  auto writer = pub.make_writer<msg::AgentState>({.max_instances = 1});
  auto reader_a = sub_a.make_reader<msg::AgentState>({.max_instances = 1});
  auto reader_b = sub_b.make_reader<msg::AgentState>({.max_instances = 1});
  ASSERT_TRUE(writer.wait_matched(2, kMatchTimeout));

  // This process's UDP sockets bound to 239.255.0.1 at 7401 + 250 × domain (RTPS user multicast).
  const int port = 7401 + 250 * test::test_domain();
  std::set<std::string> own_inodes;
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) {
      own_inodes.insert(target.substr(8, target.size() - 9));
    }
  }
  char local[32];
  std::snprintf(local, sizeof local, "0100FFEF:%04X", port);  // little-endian address, hex port
  int listening = 0;
  std::ifstream udp("/proc/self/net/udp");
  std::string line;
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string sl, addr, rem, st, queues, tr, retr, uid, timeout, inode;
    in >> sl >> addr >> rem >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    listening += addr == local && own_inodes.count(inode) > 0 ? 1 : 0;
  }
  EXPECT_EQ(listening, 3) << "sockets of this process on 239.255.0.1:" << port;

  constexpr std::uint64_t kTicks = 20;
  for (std::uint64_t k = 1; k <= kTicks; ++k) {
    ASSERT_TRUE(writer.write(agent_state(4, k)));
  }
  for (auto* r : {&reader_a, &reader_b}) {
    ASSERT_TRUE(r->wait_for(
        [&](const MailboxView<msg::AgentState>& v) { return v.samples.size() >= kTicks; },
        kDataTimeout))
        << "only " << r->pending() << " of " << kTicks << " samples arrived";
    std::vector<Sample<msg::AgentState>> got;
    r->drain(got);
    ASSERT_EQ(got.size(), kTicks);
    for (std::uint64_t k = 1; k <= kTicks; ++k) {
      EXPECT_TRUE(got[k - 1].msg == agent_state(4, k)) << "sample " << k;
    }
  }
}

// The same profile's acknowledgement path: every reader listens on the group alone (a writer
// sends each sample once), while a writer also has the participant's unicast locator, so that
// a reader's ACKNACK goes to that writer only instead of to every participant on the group.
TEST(DdsMulticastTest, GivenTheLoopbackProfileThenReadersUseTheGroupAndWritersAlsoUnicast) {
  ParticipantOptions o = test::loopback("test", 1, "acknack");
  o.profile = std::string(kLoopbackProfile);
  Participant p(o);
  auto text = [](const eprosima::fastdds::rtps::LocatorList& list) {
    std::vector<std::string> out;
    for (const eprosima::fastrtps::rtps::Locator_t& l : list) {
      out.push_back(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l) + ":" +
                    std::to_string(l.port));
    }
    return out;
  };
  EXPECT_EQ(text(p.participant_qos().wire_protocol().default_unicast_locator_list),
            std::vector<std::string>{"127.0.0.1:0"});
  const std::string group = "239.255.0.1:" + std::to_string(7401 + 250 * test::test_domain());
  for (const auto& r : {p.reader_qos<msg::AgentState>({.max_instances = 4}).endpoint(),
                        p.reader_qos<msg::RadarTrack>().endpoint(),
                        p.reader_qos<msg::GroupDecision>({.max_instances = 4}).endpoint(),
                        p.reader_qos<msg::Event>().endpoint()}) {
    EXPECT_EQ(text(r.multicast_locator_list), std::vector<std::string>{group});
    EXPECT_TRUE(r.unicast_locator_list.empty());
  }
  const auto w = p.writer_qos<msg::AgentState>({.max_instances = 1}).endpoint();
  EXPECT_TRUE(w.unicast_locator_list.empty());  // the participant's: unicast and the group
  EXPECT_TRUE(w.multicast_locator_list.empty());
  // The network profile has no group: its readers keep the participant's unicast locators.
  ParticipantOptions net = test::loopback("test", 2, "acknack");
  net.profile = std::string(kParticipantProfile);
  Participant pn(net);
  EXPECT_TRUE(pn.reader_qos<msg::AgentState>({.max_instances = 4})
                  .endpoint()
                  .multicast_locator_list.empty());
}

TEST(PortPlan, GivenADomainAndAParticipantIdThenThePortsAreTheRtpsOnes) {
  const PortPlan p = port_plan(3, 7);
  EXPECT_EQ(p.discovery_multicast, 7400 + 750);
  EXPECT_EQ(p.user_multicast, 7401 + 750);
  EXPECT_EQ(p.discovery_unicast, 7410 + 750 + 14);
  EXPECT_EQ(p.user_unicast, 7411 + 750 + 14);
  EXPECT_NO_THROW(port_plan(60, 258));  // 256 agents, radar, supervisor on a test domain
  try {
    (void)port_plan(101, 60);
    ADD_FAILURE() << "no error for a port among the ephemeral ones";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("UDP port 32781"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)port_plan(0, -1), std::invalid_argument);
  EXPECT_THROW((void)port_plan(0, kMaxParticipantId + 1), std::invalid_argument);
}

// An explicit participant id fixes the ports: the participant listens on its plan's unicast
// ports, and a second participant with that id in the same process is refused by name.
TEST(PortPlan, GivenAnExplicitParticipantIdThenItListensOnItsPlannedPorts) {
  ParticipantOptions o = test::loopback("test", 1, "portplan");
  o.profile = std::string(kLoopbackProfile);
  o.participant_id = 37;
  Participant p(o);
  EXPECT_EQ(p.participant_qos().wire_protocol().participant_id, 37);
  const PortPlan plan = port_plan(test::test_domain(), 37);
  std::set<int> ports;
  std::ifstream udp("/proc/self/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string sl, addr;
    in >> sl >> addr;
    ports.insert(std::stoi(addr.substr(addr.find(':') + 1), nullptr, 16));
  }
  EXPECT_EQ(ports.count(plan.discovery_unicast), 1U) << plan.discovery_unicast;
  EXPECT_EQ(ports.count(plan.user_unicast), 1U) << plan.user_unicast;
  ParticipantOptions again = o;
  again.id = 2;
  try {
    Participant twice(again);
    ADD_FAILURE() << "a second participant with id 37 in one process was created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("participant id 37 on domain " +
                                         std::to_string(test::test_domain()) +
                                         " is already skein/test/1's"),
              std::string::npos)
        << e.what();
  }
}

// A participant of the domain that is not Skein's sends an agent_state sample Fast CDR throws on
// (its arrived byte is 2), between two good ones. Skein's reader drops it and takes the next: the
// generated deserialize() would throw, and Fast DDS 2.9 then keeps the change at the head of the
// instance, so every later take throws on it again (transport/checked_type.hpp).
class CorruptingAgentStateType : public msg::AgentStatePubSubType {
 public:
  static constexpr std::uint64_t kBadTick = 666;
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    auto* m = static_cast<msg::AgentState*>(data);
    if (!msg::AgentStatePubSubType::serialize(data, payload) || m->tick() != kBadTick) {
      return true;
    }
    // The arrived flag's byte: where the sample with arrived set differs.
    msg::AgentState flipped = *m;
    flipped.arrived(!m->arrived());
    eprosima::fastrtps::rtps::SerializedPayload_t other(payload->max_size);
    msg::AgentStatePubSubType::serialize(&flipped, &other);
    for (std::uint32_t i = 0; i < payload->length; ++i) {
      if (payload->data[i] != other.data[i]) {
        payload->data[i] = 2;
        break;
      }
    }
    return true;
  }
};

TEST_F(DdsTest, GivenAnUndecodableSampleFromAForeignWriterThenItIsDroppedAndTheNextArrives) {
  namespace dds = eprosima::fastdds::dds;
  Participant sub(options("test", 2));
  auto reader = sub.make_reader<msg::AgentState>({.max_instances = 4});
  dds::DomainParticipant* raw =
      dds::DomainParticipantFactory::get_instance()->create_participant_with_profile(
          static_cast<dds::DomainId_t>(test::test_domain()), std::string(kLoopbackShmProfile));
  ASSERT_NE(raw, nullptr);
  dds::TypeSupport type(new CorruptingAgentStateType());
  ASSERT_EQ(type.register_type(raw), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  dds::Topic* topic = raw->create_topic(sub.topic_name(TopicId::kAgentState), type.get_type_name(),
                                        dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  dds::Publisher* pub = raw->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);
  dds::DataWriter* w =
      pub->create_datawriter_with_profile(topic, std::string(writer_profile(TopicId::kAgentState)));
  ASSERT_NE(w, nullptr);
  record_shm();
  ASSERT_TRUE(reader.wait_matched(1, kMatchTimeout));
  for (const std::uint64_t tick :
       {std::uint64_t{1}, CorruptingAgentStateType::kBadTick, std::uint64_t{2}, std::uint64_t{3}}) {
    msg::AgentState m = agent_state(5, tick);
    ASSERT_TRUE(w->write(&m));
  }
  const bool arrived = reader.wait_for(
      [&](const MailboxView<msg::AgentState>& v) {
        return std::any_of(v.samples.begin(), v.samples.end(),
                           [](const auto& x) { return x.msg.tick() == 3; });
      },
      kDataTimeout);
  std::vector<Sample<msg::AgentState>> got;
  reader.drain(got);
  std::vector<std::uint64_t> ticks;
  for (const Sample<msg::AgentState>& x : got) {
    ticks.push_back(x.msg.tick());
  }
  raw->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(raw);
  ASSERT_TRUE(arrived) << "the sample after the undecodable one never arrived (" << ticks.size()
                       << " did)";
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{1, 2, 3}));
}

}  // namespace
}  // namespace skein::transport
