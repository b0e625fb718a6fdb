// The receive path of a role (app::Inbox) against a real DDS writer, in process or in a child
// process, on the loopback profile: what a lease expiry becomes when this process itself did not
// read its inputs for a while (frozen by SIGSTOP, starved) while its peers ran on. Every wait is on
// a DDS event or sample (Inbox::wait) or a child's exit, with a hard timeout; nothing sleeps to
// synchronise.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "../transport/dds_test_util.hpp"

#include "skein/app/role.hpp"
#include "skein/transport/wire.hpp"

namespace skein::app {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

class InboxDdsTest : public ::testing::Test {
 protected:
  InboxDdsTest() : ls_(load_scenario()) {}

  static LoadedScenario load_scenario() {
    CommonOptions o;
    o.scenario_path = SKEIN_SCENARIO_DIR "/paper_split.yaml";
    return load(o);
  }

  // A participant of agent `id` on the port plan's participant id (the gate checks it), with
  // the scenario's lease.
  transport::ParticipantOptions agent_options(std::uint32_t id) const {
    transport::ParticipantOptions o = transport::test::loopback(
        "agent", id, ::testing::UnitTest::GetInstance()->current_test_info()->name());
    o.participant_id = swarm_participant_id("agent", id);
    o.liveliness_lease_s = ls_.s.faults.lease_s;
    return o;
  }

  msg::AgentState state_of(std::uint32_t id, std::uint64_t tick) const {
    membership::PeerState p;
    p.id = id;
    p.tick = tick;
    p.t = static_cast<double>(tick) * ls_.s.dt;
    p.incarnation = 7;
    p.group = 1;
    p.leader = 1;
    p.publish_ns = realtime_ns();
    return transport::to_msg(p, ls_.hash);
  }

  // Pumps (at this receiver's tick) until pred(pumped) or timeout; the last pump's result.
  template <class Pred>
  static bool pump_until(Inbox& in, std::optional<std::uint64_t> tick,
                         std::chrono::nanoseconds timeout, Pred pred) {
    const SteadyClock::time_point deadline = SteadyClock::now() + timeout;
    for (;;) {
      const std::uint64_t gen = in.generation();
      if (pred(in.pump(false, tick))) {
        return true;
      }
      if (SteadyClock::now() >= deadline) {
        return false;
      }
      in.wait(gen, 20ms);
    }
  }

  // Waits, without pumping, for a sample or event of the inbox after generation gen (this
  // process "frozen").
  static bool wait_without_reading(Inbox& in, std::uint64_t gen,
                                   std::chrono::milliseconds timeout) {
    const SteadyClock::time_point t0 = SteadyClock::now();
    while (in.generation() == gen && SteadyClock::now() - t0 < timeout) {
      in.wait(gen, timeout);
    }
    return in.generation() != gen;
  }

  // This process (agent 1: its inbox) and a peer (agent 2: its state writer).
  struct Pair {
    explicit Pair(const InboxDdsTest& t)
        : own(t.agent_options(1)),
          peer(t.agent_options(2)),
          in(own, t.ls_, "agent 1", {}),
          w(peer.make_writer<msg::AgentState>({.max_instances = 1})) {}
    transport::Participant own;
    transport::Participant peer;
    Inbox in;
    transport::Writer<msg::AgentState> w;
  };

  // Matched both ways, then agent 2 heard at these ticks (the receiver at the last of them).
  void hear(Pair& p, std::initializer_list<std::uint64_t> ticks) {
    shm_.record_own();
    ASSERT_TRUE(p.in.wait_until(10.0, [&] { return p.in.states_matched() >= 1; }));
    ASSERT_TRUE(p.w.wait_matched(1, 10s));
    for (const std::uint64_t k : ticks) {
      ASSERT_TRUE(p.w.write(state_of(2, k)));
    }
    ASSERT_TRUE(pump_until(p.in, *(ticks.end() - 1), 10s,
                           [](const Inbox::Pumped& r) { return !r.heard.empty(); }));
  }

  void TearDown() override { shm_.remove(shm_.leftovers()); }

  LoadedScenario ls_;
  transport::test::ShmFiles shm_;
};

// What this file first played here, a peer that ran ahead while this process was frozen and was
// heard again only through DDS's "liveliness regained" (PeerWatch::on_writer_alive), is not
// reliably reproducible in one process: Fast DDS 2.9.1 does not always report liveliness
// regained between participants of one process (about 1 run in 5 under ctest -j2 here; between
// processes the radar's recovery has relied on it since RadarWatch). The rule itself is
// PeerWatch.AWriterAliveAgainAfterItsExpiryClearsTheSuspicionNotALoss.

// A peer that stays silent while this process was frozen: the expiry is only suspected, and
// declared a lease later.
TEST_F(InboxDdsTest, GivenAPeerThatStaysSilentWhileThisProcessWasFrozenThenItIsLostALeaseLater) {
  Pair pair(*this);
  Inbox& in = pair.in;
  ASSERT_NO_FATAL_FAILURE(hear(pair, {10}));
  // The expiry, a lease after the last read: half a lease and more without one.
  ASSERT_TRUE(wait_without_reading(in, in.generation(), 5000ms));
  EXPECT_TRUE(in.pump(false, 10).losses.empty());
  EXPECT_EQ(in.watch().suspected(), 1U);
  ASSERT_TRUE(pump_until(in, 10, 5s, [](const Inbox::Pumped& p) { return !p.losses.empty(); }));
  EXPECT_TRUE(in.watch().lost(2));
  EXPECT_EQ(in.watch().cleared(), 0U);
}

// A peer whose state writer this process matched but never heard from, and which went away (an
// agent SIGKILLed just after its first write, whose sample reached other peers only): its writer
// is no current writer, but the port plan's participant id names its agent, which is suspected
// and declared after the start grace. The same agent rebuilding its participant before its first
// write leaves such a writer too: its new writer's first sample clears the suspicion, and so
// does that writer's match alone.
TEST_F(InboxDdsTest, GivenAPeerNeverHeardWhenItsWriterGoesAwayThenLostAfterTheStartGrace) {
  transport::Participant own(agent_options(1));
  Inbox in(own, ls_, "agent 1", {});
  in.set_start_grace(0.2);  // shorter than the lease: a lease decides, as in the rule
  shm_.record_own();
  const auto go_away = [&](std::uint32_t id) {
    std::optional<transport::Participant> peer(std::in_place, agent_options(id));
    std::optional<transport::Writer<msg::AgentState>> w(
        peer->make_writer<msg::AgentState>({.max_instances = 1}));
    shm_.record_own();
    ASSERT_TRUE(w->wait_matched(1, 10s));
    ASSERT_TRUE(in.wait_until(10.0, [&] { return in.states_matched() >= 1; }));
    w.reset();
    peer.reset();  // left: its writer is unmatched here
  };
  ASSERT_NO_FATAL_FAILURE(go_away(2));
  ASSERT_TRUE(
      pump_until(in, 0, 10s, [&](const Inbox::Pumped&) { return in.watch().suspected() >= 1; }))
      << "agent 2's writer did not go away here: " << in.tally().describe();
  ASSERT_TRUE(pump_until(in, 0, 10s, [](const Inbox::Pumped& p) { return !p.losses.empty(); }));
  ASSERT_EQ(in.watch().losses().size(), 1U);
  const membership::Loss& l = in.watch().losses()[0];
  EXPECT_EQ(l.id, 2U);
  EXPECT_FALSE(l.heard);
  EXPECT_EQ(l.last_tick, 0U);

  // Agent 3 rebuilds: its first participant goes away unheard, its second one writes tick 0.
  ASSERT_NO_FATAL_FAILURE(go_away(3));
  ASSERT_TRUE(pump_until(in, 0, 10s, [&](const Inbox::Pumped&) {
    return in.watch().suspected() >= 2;
  })) << "agent 3's first writer did not go away here";
  transport::Participant rebuilt(agent_options(3));
  transport::Writer<msg::AgentState> w = rebuilt.make_writer<msg::AgentState>({.max_instances = 1});
  ASSERT_TRUE(w.wait_matched(1, 10s));
  ASSERT_TRUE(w.write(state_of(3, 0)));
  ASSERT_TRUE(pump_until(in, 0, 10s, [](const Inbox::Pumped& p) { return !p.heard.empty(); }));
  EXPECT_EQ(in.watch().cleared(), 1U);
  // Two leases more, agent 3 keeping itself alive at tick 0 as a waiting agent does: the
  // suspicion, cleared, is never declared.
  const auto window = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(2.0 * ls_.s.faults.lease_s));
  pump_until(in, 0, window, [&](const Inbox::Pumped&) {
    w.assert_liveliness();
    return false;
  });
  EXPECT_FALSE(in.watch().lost(3));
  EXPECT_EQ(in.watch().losses().size(), 1U);

  // Agent 4 rebuilds too, and its rebuilt participant does not write for longer than the start
  // grace (its discovery is slow: a peer died during everyone's discovery). Its new writer's
  // match clears the suspicion: it is not declared. When that writer goes away as well, still
  // unheard, it is suspected again and declared.
  in.set_start_grace(20.0);  // a slow machine's rebuild must not outlast it here
  ASSERT_NO_FATAL_FAILURE(go_away(4));
  // (Agent 3, no longer kept alive, may be suspected by its lease meanwhile: look at agent 4.)
  ASSERT_TRUE(pump_until(in, 0, 10s, [&](const Inbox::Pumped&) {
    return in.watch().is_suspected(4);
  })) << "agent 4's first writer did not go away here";
  {
    transport::Participant slow(agent_options(4));
    transport::Writer<msg::AgentState> w4 = slow.make_writer<msg::AgentState>({.max_instances = 1});
    ASSERT_TRUE(w4.wait_matched(1, 10s));
    ASSERT_TRUE(pump_until(in, 0, 10s, [&](const Inbox::Pumped&) {
      return !in.watch().is_suspected(4);
    })) << "the rebuilt writer's match did not clear the suspicion";
    pump_until(in, 0, window, [&](const Inbox::Pumped&) {
      w.assert_liveliness();
      return false;
    });
    EXPECT_FALSE(in.watch().lost(4)) << "declared while its rebuilt participant was there";
    in.set_start_grace(0.2);
  }
  ASSERT_TRUE(pump_until(in, 0, 10s, [&](const Inbox::Pumped&) { return in.watch().lost(4); }))
      << "agent 4's rebuilt writer went away unheard, and it was not declared lost";
  EXPECT_FALSE(in.watch().losses().back().heard);
}

// A start the swarm flew on from (agent::AgentProcess's discovery): before anything is pumped,
// the inbox names the agents whose state writer it has not matched, and the newest tick waiting
// of each agent whose states came, counting only states from their agent's own participant. The
// agents given up are lost a lease later unless heard, and a state heard meanwhile clears that.
TEST_F(InboxDdsTest, GivenAStartTheSwarmFlewOnFromThenTheUnmatchedAndTheTicksAheadAreKnown) {
  transport::Participant own(agent_options(1));
  Inbox in(own, ls_, "agent 1", {});
  in.set_start_grace(20.0);  // given up at the start: no start grace, a lease
  transport::Participant peer2(agent_options(2));
  transport::Participant peer4(agent_options(4));
  transport::Writer<msg::AgentState> w2 = peer2.make_writer<msg::AgentState>({.max_instances = 1});
  // Agent 4's participant claims agent 5 too (two instances): that state is not counted.
  transport::Writer<msg::AgentState> w4 = peer4.make_writer<msg::AgentState>({.max_instances = 2});
  shm_.record_own();
  ASSERT_TRUE(in.wait_until(10.0, [&] { return in.states_matched() >= 2; }));
  ASSERT_TRUE(w2.wait_matched(1, 10s));
  ASSERT_TRUE(w4.wait_matched(1, 10s));
  EXPECT_EQ(in.agents_unmatched(), (std::set<guidance::AgentId>{1, 3, 5}));
  ASSERT_TRUE(w2.write(state_of(2, 40)));
  ASSERT_TRUE(w2.write(state_of(2, 41)));
  ASSERT_TRUE(w4.write(state_of(5, 90)));
  ASSERT_TRUE(w4.write(state_of(4, 39)));  // after the claim: one writer's samples come in order
  const std::map<guidance::AgentId, std::uint64_t> want{{2, 41}, {4, 39}};
  ASSERT_TRUE(in.wait_until(10.0, [&] { return in.newest_waiting_ticks() == want; }))
      << "the claim of agent 5 was counted, or a state did not come";
  EXPECT_EQ(in.newest_waiting_ticks(), want) << "looking takes nothing";

  in.give_up_on({3, 2});
  EXPECT_EQ(in.watch().suspected(), 2U);
  // Agent 2 is heard (its states, taken now): cleared. Agent 3 stays silent: lost a lease later.
  ASSERT_TRUE(pump_until(in, 40, 10s, [](const Inbox::Pumped& p) { return !p.losses.empty(); }));
  EXPECT_TRUE(in.watch().lost(3));
  EXPECT_FALSE(in.watch().lost(2));
  ASSERT_EQ(in.watch().losses().size(), 1U);
  EXPECT_FALSE(in.watch().losses()[0].heard);
}

// The writer process of the next test: this same binary, started with
// --gtest_filter=InboxDdsTest.DISABLED_AgentTwoWritesUntilKilled and SKEIN_INBOX_CHILD_DOMAIN /
// SKEIN_INBOX_CHILD_SUFFIX: agent 2's state writer on the port plan's participant id, a state
// every 10 ms until it is killed (it stops by itself after 30 s).
TEST_F(InboxDdsTest, DISABLED_AgentTwoWritesUntilKilled) {
  const char* domain = std::getenv("SKEIN_INBOX_CHILD_DOMAIN");
  const char* suffix = std::getenv("SKEIN_INBOX_CHILD_SUFFIX");
  if (domain == nullptr || suffix == nullptr) {
    GTEST_SKIP() << "only run by GivenThisProcessFrozenWhileAPeerProcessWritesOnThenItIsNotLost";
  }
  transport::ParticipantOptions o = agent_options(2);
  o.domain_id = std::atoi(domain);
  o.topic_suffix = suffix;
  o.profile = std::string(transport::kLoopbackProfile);  // UDP, as a swarm: a SIGKILL leaves no
                                                         // shared-memory files behind
  transport::Participant peer(o);
  transport::Writer<msg::AgentState> w = peer.make_writer<msg::AgentState>({.max_instances = 1});
  ASSERT_TRUE(w.wait_matched(1, 20s));
  const SteadyClock::time_point end = SteadyClock::now() + 30s;
  for (std::uint64_t k = 10; SteadyClock::now() < end; ++k) {
    w.write(state_of(2, k));
    std::this_thread::sleep_for(10ms);  // the writer's own rate, not synchronisation
  }
}

// Across processes, as in a lockstep swarm that went on without this agent: this process is
// frozen (SIGSTOP, sent by a helper) for three leases while its peer, another process, writes on.
// On resuming, its states are all ahead of this receiver's tick (held, not accepted), and Fast
// DDS's timer thread may report the peer's lease expired before a receive thread has read the
// states queued meanwhile, "liveliness regained" following. That is the race that failed
// process.fault_long_stop_rejoins on 2026-12-24: a resumed agent declared every peer lost and
// flew on alone. Whichever way the race goes, the peer must never be declared lost.
TEST_F(InboxDdsTest, GivenThisProcessFrozenWhileAPeerProcessWritesOnThenItIsNotLost) {
  const transport::ParticipantOptions o = agent_options(1);  // the child takes its domain, suffix
  transport::Participant own(o);
  Inbox in(own, ls_, "agent 1", {});
  shm_.record_own();
  transport::test::ChildProcess writer(
      transport::test::ChildProcess::self_test("InboxDdsTest.DISABLED_AgentTwoWritesUntilKilled"),
      {"SKEIN_INBOX_CHILD_DOMAIN=" + std::to_string(o.domain_id),
       "SKEIN_INBOX_CHILD_SUFFIX=" + o.topic_suffix});
  ASSERT_TRUE(writer.started());
  // This receiver follows agent 2's ticks for 20 of its states, then is frozen at the last. A
  // receiver that fell behind the writer by more than the gate's allowance (a few ticks, 10 ms
  // each) finds the next states held as ahead: it catches up to them (once, under load, it
  // heard 4 states in 20 s without this).
  std::uint64_t tick = 10;
  std::size_t followed = 0;
  const SteadyClock::time_point deadline = SteadyClock::now() + 20s;
  while (followed < 20 && SteadyClock::now() < deadline) {
    const std::uint64_t gen = in.generation();
    const Inbox::Pumped& p = in.pump(false, tick);
    for (const auto& [id, k] : p.heard) {
      tick = std::max(tick, k);
      ++followed;
    }
    for (const auto& [id, k] : p.ahead) {
      tick = std::max(tick, k);
    }
    in.wait(gen, 20ms);
  }
  ASSERT_GE(followed, 20U) << "agent 2's process was not heard";

  const std::uint64_t starved = in.watch().starved();
  transport::test::ChildProcess freezer(
      {"/bin/sh", "-c", "kill -STOP \"$0\" && sleep 1.5 && kill -CONT \"$0\"",
       std::to_string(::getpid())},
      {});
  ASSERT_TRUE(freezer.started());
  const int status = freezer.wait();  // this process stops in here, and goes on once resumed
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the freeze failed: " << status;

  std::size_t losses = 0;
  std::size_t ahead = 0;
  // Three leases of pumping at the tick of the freeze: an expiry only suspected, and not cleared,
  // would be declared within one.
  const auto window = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(3.0 * ls_.s.faults.lease_s));
  pump_until(in, tick, window, [&](const Inbox::Pumped& p) {
    losses += p.losses.size();
    ahead += p.ahead.size();
    return false;
  });
  EXPECT_GT(in.watch().starved(), starved) << "the pause was not seen as this process's own";
  EXPECT_GT(ahead, 0U) << "agent 2's states after the freeze did not arrive";
  EXPECT_EQ(losses, 0U);
  EXPECT_FALSE(in.watch().lost(2));
  std::printf("[ measured ] after the freeze: %llu expiries suspected, %llu cleared\n",
              static_cast<unsigned long long>(in.watch().suspected()),
              static_cast<unsigned long long>(in.watch().cleared()));
}

}  // namespace
}  // namespace skein::app
