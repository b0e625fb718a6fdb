// The receive path of a role (app::Inbox) against a real DDS writer, in process, on the loopback
// profile: what a lease expiry becomes when this process itself did not read its inputs for a
// while (frozen by SIGSTOP, starved) while its peers ran on. Every wait is on a DDS event or
// sample (Inbox::wait), with a hard timeout; nothing sleeps to synchronise.
#include <chrono>
#include <initializer_list>
#include <optional>
#include <string>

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
  static bool pump_until(Inbox& in, std::uint64_t tick, std::chrono::nanoseconds timeout,
                         Pred pred) {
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

}  // namespace
}  // namespace skein::app
