// N AgentCores exchanging their samples in memory (each in its own order) fly exactly the
// reference simulator's trajectory: the replicated design of the lockstep mode, without DDS.
#include "skein/agent/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "replicated_flight.hpp"

#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"

namespace skein::agent {
namespace {

void expect_identical_to_simulator(const char* name, bool newest = false) {
  // 50 s cover detection, the decision, the split and both exits (≈ 22–46 s) at a third of the
  // cost of the whole flight.
  const scenario::Scenario s = load(name, {"time.duration_s=50"});
  const sim::RunRecord rec = sim::Simulator(s).run();
  const std::vector<PeerState> pub = fly_replicated(s, 42, nullptr, newest);
  const std::size_t n = s.agents.size();
  // Sample k of agent i carries the state of row k; sample k + 1 the command of row k.
  ASSERT_EQ(pub.size(), rec.states.size() + n) << name;
  for (std::size_t row = 0; row < rec.states.size(); ++row) {
    const sim::AgentTickRecord& r = rec.states[row];
    const PeerState& here = pub[row];
    const PeerState& after = pub[row + n];
    ASSERT_EQ(here.id, r.id);
    ASSERT_EQ(here.tick, r.tick);
    ASSERT_EQ(here.state.p_W, r.state.p_W) << name << " row " << row;
    ASSERT_EQ(here.state.V, r.state.V) << name << " row " << row;
    ASSERT_EQ(here.state.psi, r.state.psi) << name << " row " << row;
    ASSERT_EQ(here.state.gamma, r.state.gamma) << name << " row " << row;
    ASSERT_EQ(after.command.psi_c, r.command.psi_c) << name << " row " << row;
    ASSERT_EQ(after.command.V_c, r.command.V_c) << name << " row " << row;
    ASSERT_EQ(after.mode, r.mode) << name << " row " << row;
    ASSERT_EQ(after.group, r.group) << name << " row " << row;
    ASSERT_EQ(after.leader, r.leader) << name << " row " << row;
    ASSERT_EQ(here.arrived, r.arrived) << name << " row " << row;
  }
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(pub[pub.size() - n + i].final);
  }
}

TEST(AgentCore, ReplicatedFlightEqualsSimulatorBitForBit) {
  for (const char* name : {"paper_preserved", "paper_split", "v9"}) {
    expect_identical_to_simulator(name);
  }
}

// The supervisor's assembler, fed the samples in a scrambled order, rebuilds the simulator's
// record: the same states, separations and events.
TEST(AgentCore, AFrozenAgentRejoinsAsAGroupOfItsOwnWithTheSameTableEverywhere) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=12"});
  std::vector<AgentCore> cores;
  for (const guidance::AgentSpec& a : s.agents) {
    cores.emplace_back(s, a.id);
  }
  AgentCore& frozen = cores[3];
  const guidance::RadarModel radar = scenario::radar_model(s);
  std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  std::vector<PeerState> current;
  for (const AgentCore& c : cores) {
    current.push_back(c.initial_state());
  }
  std::uint64_t rejoin_tick = 0;
  PeerState answer;
  PeerState last_of_frozen;  // its last sample before it froze
  std::size_t rejoined_events = 0;
  bool finished = false;
  for (int guard = 0; guard < 5000 && !finished; ++guard) {
    for (AgentCore& c : cores) {
      for (const PeerState& p : current) {
        c.offer_state(p);
        c.offer_tracks(p.tick,
                       guidance::radar_tracks(radar, p.id, p.state, s.obstacles, p.tick, p.t));
      }
    }
    const std::uint64_t k = cores[0].tick();
    if (k == 301) {
      live.erase(4);  // the others' PeerWatch declared it lost
    }
    std::vector<PeerState> next;
    if (k == 400) {
      // Back: its request reaches every core (only the coordinator answers).
      for (AgentCore& c : cores) {
        if (&c != &frozen) {
          c.request_rejoin(4);
        }
      }
    }
    for (AgentCore& c : cores) {
      if (&c == &frozen && (k >= 301 && (rejoin_tick == 0 || k < rejoin_tick))) {
        continue;  // frozen, or waiting for the answer
      }
      ASSERT_TRUE(c.ready(live, true)) << "agent " << c.self() << " at tick " << k;
      const StepResult r = c.step(live, true);
      for (const guidance::GuidanceEvent& e : r.events) {
        rejoined_events += e.type == guidance::EventType::kRejoined && c.self() == 1 ? 1U : 0U;
      }
      for (guidance::AgentId id : c.take_rejoined()) {
        if (id == 4 && c.self() == 1) {
          live.insert(4);  // the app revives it in its PeerWatch
        }
      }
      if (r.next.rejoin_agent == 4) {
        EXPECT_EQ(rejoin_tick, 0U) << "announced twice";
        EXPECT_EQ(c.self(), 1U);  // the coordinator: the smallest live id
        rejoin_tick = r.next.rejoin_tick;
        answer = r.next;
        EXPECT_EQ(rejoin_tick, k + 1 + AgentCore::kRejoinLeadTicks);
      }
      next.push_back(r.next);
      if (&c == &frozen) {
        last_of_frozen = r.next;
      }
      finished = finished || r.finished;
    }
    if (rejoin_tick != 0 && frozen.tick() < rejoin_tick) {
      // The answer came in the coordinator's sample: the frozen agent jumps to the rejoin tick.
      const PeerState first = frozen.rejoin_self(answer);
      EXPECT_EQ(first.tick, rejoin_tick);
      // The announced state: its last sample's state flown on with that sample's command.
      guidance::VehicleState blind = last_of_frozen.state;
      for (std::uint64_t j = last_of_frozen.tick; j < rejoin_tick; ++j) {
        blind = frozen.guidance().model(3).step(blind, last_of_frozen.command);
      }
      EXPECT_EQ(first.state.p_W, blind.p_W);
      EXPECT_EQ(first.state.psi, blind.psi);
      EXPECT_TRUE(frozen.partial_table());
      next.push_back(first);
    }
    // Every core that stepped holds the same groups (agent 4's: only its own).
    for (const AgentCore& c : cores) {
      if (&c == &frozen || c.tick() != cores[0].tick()) {
        continue;
      }
      ASSERT_EQ(c.groups().groups.size(), cores[0].groups().groups.size()) << "tick " << k;
      for (std::size_t g = 0; g < c.groups().groups.size(); ++g) {
        EXPECT_EQ(c.groups().groups[g].members, cores[0].groups().groups[g].members);
        EXPECT_EQ(c.groups().groups[g].mode, cores[0].groups().groups[g].mode);
      }
    }
    if (frozen.tick() == cores[0].tick() && rejoin_tick != 0 && k >= rejoin_tick) {
      ASSERT_EQ(frozen.groups().groups.size(), 1U);
      const auto& theirs = cores[0].groups().groups;
      const auto own = std::find_if(theirs.begin(), theirs.end(),
                                    [](const guidance::Group& g) { return g.leader == 4; });
      ASSERT_NE(own, theirs.end());
      EXPECT_EQ(own->members, std::vector<guidance::AgentId>{4});
      EXPECT_EQ(own->id, frozen.groups().groups[0].id);
      EXPECT_EQ(own->mode, frozen.groups().groups[0].mode);
    }
    current = next;
  }
  EXPECT_TRUE(finished);
  EXPECT_GT(rejoin_tick, 400U);
  EXPECT_EQ(rejoined_events, 1U);
  EXPECT_EQ(frozen.tick(), cores[0].tick());
}

// Only the coordinator (the live agent with the smallest id) lets a lost agent back: the same
// announcement from agent 3 is ignored by every core, and counted.
TEST(AgentCore, ARejoinAnnouncementFromANonCoordinatorIsIgnored) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=2"});
  std::vector<AgentCore> cores;
  for (const guidance::AgentSpec& a : s.agents) {
    cores.emplace_back(s, a.id);
  }
  const guidance::RadarModel radar = scenario::radar_model(s);
  std::set<guidance::AgentId> live{1, 2, 3, 5};  // agent 4 lost
  std::vector<PeerState> current;
  for (const AgentCore& c : cores) {
    current.push_back(c.initial_state());
  }
  std::size_t ignored = 0;
  for (int k = 0; k < 30; ++k) {
    std::vector<PeerState> next;
    for (AgentCore& c : cores) {
      if (c.self() == 4) {
        continue;
      }
      for (const PeerState& p : current) {
        c.offer_state(p);
        c.offer_tracks(p.tick,
                       guidance::radar_tracks(radar, p.id, p.state, s.obstacles, p.tick, p.t));
      }
      ASSERT_TRUE(c.ready(live, true));
      PeerState p = c.step(live, true).next;
      if (k == 10 && c.self() == 3) {  // agent 3 announces agent 4's rejoin
        p.rejoin_agent = 4;
        p.rejoin_tick = p.tick + AgentCore::kRejoinLeadTicks;
        p.rejoin_group = 77;
      }
      EXPECT_EQ(c.coordinator(), 1U);
      ignored += c.take_foreign_announcements().size();
      EXPECT_TRUE(c.take_rejoined().empty()) << "agent " << c.self() << " tick " << k;
      next.push_back(p);
    }
    current = next;
  }
  EXPECT_EQ(ignored, 4U) << "every live core ignored it once";
  for (const AgentCore& c : cores) {
    for (const guidance::Group& g : c.groups().groups) {
      EXPECT_NE(g.id, 77U);
    }
  }
}

// Two agents let back one tick apart: each announcement but the returning agent's own comes in
// a sample below its rejoin tick, which it never steps through. It keeps them: the one let back
// before it (announced in a sample it held when it took its answer) is live from its own rejoin
// tick, and the one let back after it (announced in a sample that comes after) from its rejoin
// tick. A repeat of an announcement already taken changes nothing, nor does one about itself.
TEST(AgentCore, AReturningAgentKeepsTheRejoinsAnnouncedBelowItsRejoinTick) {
  const scenario::Scenario s = load("paper_split");
  AgentCore back(s, 4);
  const AgentCore coord(s, 1);
  const auto announcing = [&](std::uint64_t tick, guidance::AgentId who, std::uint64_t at,
                              guidance::GroupId group) {
    PeerState p = coord.initial_state();
    p.tick = tick;
    p.rejoin_agent = who;
    p.rejoin_tick = at;
    p.rejoin_group = group;
    return p;
  };
  back.offer_state(announcing(40, 5, 42, 7));  // agent 5, let back just before
  const PeerState first = back.rejoin_self(announcing(41, 4, 43, 8));
  EXPECT_EQ(first.tick, 43U);
  back.offer_state(announcing(42, 3, 44, 9));  // agent 3, just after: a sample below tick 43
  back.offer_state(announcing(42, 3, 44, 9));
  back.offer_state(announcing(42, 4, 44, 9));
  back.offer_state(first);
  const std::set<guidance::AgentId> live{1, 2, 4};  // 3 and 5 asked to rejoin: lost here
  EXPECT_EQ(back.missing(live, false), (std::vector<guidance::AgentId>{1, 2, 5}))
      << "agent 5 is live from this agent's rejoin tick";
  for (guidance::AgentId id : {1U, 2U, 5U}) {
    PeerState p = AgentCore(s, id).initial_state();
    p.tick = 43;
    back.offer_state(p);
  }
  ASSERT_TRUE(back.ready(live, false));
  back.offer_state(back.step(live, false).next);
  std::vector<guidance::AgentId> rejoined = back.take_rejoined();
  std::sort(rejoined.begin(), rejoined.end());
  EXPECT_EQ(rejoined, (std::vector<guidance::AgentId>{4, 5}));
  EXPECT_EQ(back.missing({1, 2, 4, 5}, false), (std::vector<guidance::AgentId>{1, 2, 3, 5}))
      << "agent 3 is live from its rejoin tick, 44";
  EXPECT_EQ(back.groups().groups.size(), 2U) << "its own group and agent 5's";
}

TEST(AgentCore, BarrierWaitsForEveryLiveAgentAndTheRadar) {
  const scenario::Scenario s = load("paper_split");
  AgentCore c(s, 3);
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  EXPECT_FALSE(c.ready(live, true));
  AgentCore other(s, 1);
  c.offer_state(other.initial_state());
  c.offer_state(c.initial_state());
  EXPECT_EQ(c.missing(live, false), (std::vector<guidance::AgentId>{2, 4, 5}));
  EXPECT_FALSE(c.ready({1, 3}, true));  // tracks missing
  EXPECT_TRUE(c.ready({1, 3}, false));  // radar not live: states suffice
}

// The real-time step on complete data is the lockstep step: newest = this tick's.
TEST(AgentCore, RealTimeStepOnCompleteDataEqualsSimulator) {
  expect_identical_to_simulator("paper_split", true);
}

// The real-time step never waits: with the peers' states one tick late it uses the previous
// ones, says so (state_tick, publish times), and its own state stays exact.
TEST(AgentCore, RealTimeStepUsesNewestDataAndReportsItsAge) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  std::vector<AgentCore> cores;
  for (guidance::AgentId id = 1; id <= 5; ++id) {
    cores.emplace_back(s, id);
  }
  AgentCore& me = cores[2];  // agent 3
  // Nothing received at all: it still steps, from the initial states.
  StepResult r = me.step_newest(live);
  EXPECT_EQ(r.next.tick, 1U);
  EXPECT_EQ(r.state_publish_ns, std::vector<std::int64_t>(5, 0));
  EXPECT_EQ(r.track_publish_ns, 0);
  // Tick 1: the peers' tick-0 samples arrive only now (one tick late), stamped.
  for (AgentCore& c : cores) {
    PeerState p = c.initial_state();
    p.publish_ns = 1000 + p.id;
    me.offer_state(p);
  }
  me.offer_tracks(0, guidance::TrackSet{3, {}}, 777);
  r = me.step_newest(live);
  EXPECT_EQ(r.next.tick, 2U);
  EXPECT_EQ(r.state_tick, (std::vector<std::uint64_t>{0, 0, 1, 0, 0}));  // own: exact, tick 1
  EXPECT_EQ(r.state_publish_ns, (std::vector<std::int64_t>{1001, 1002, 0, 1004, 1005}));
  EXPECT_EQ(r.track_publish_ns, 777);
  // A sample of a future tick waits for its tick.
  PeerState future = cores[0].initial_state();
  future.tick = 9;
  future.publish_ns = 5555;
  me.offer_state(future);
  r = me.step_newest(live);
  EXPECT_EQ(r.state_publish_ns[0], 1001);
}

// Real time with a link model: the receive gate applies delay and loss, the core takes what it
// releases (as without a model), carries a late peer state to the current tick along its
// velocity, and drops what range-dependent loss says is out of range.
TEST(AgentCore, RealTimeWithALinkModelDeadReckonsLateStatesAndAppliesRangeLoss) {
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  auto fly = [&live](const std::vector<std::string>& sets) {
    const scenario::Scenario s = load("paper_split", sets);
    std::vector<AgentCore> peers;
    for (guidance::AgentId id = 1; id <= 5; ++id) {
      peers.emplace_back(s, id, Pace::kRealtime);
    }
    AgentCore me(s, 3, Pace::kRealtime);
    std::vector<PeerState> first;
    for (AgentCore& c : peers) {
      first.push_back(c.initial_state());
      first.back().publish_ns = 100 + c.self();
    }
    StepResult r;
    for (int k = 0; k < 60; ++k) {
      if (k == 0) {
        for (const PeerState& p : first) {
          me.offer_state(p);
        }
      } else if (k == 1) {
        // Tick 1's samples (the gate lets tick 0 pass untouched): the range check applies.
        for (PeerState p : first) {
          p.tick = 1;
          p.publish_ns = 200 + p.id;
          me.offer_state(p);
        }
      }
      r = me.step_newest(live);
    }
    return r;  // tick 59, on peer states of tick 0 or 1
  };
  const StepResult plain = fly({});
  const StepResult linked = fly({"network.seed=1"});
  const StepResult ranged = fly({"network.range_d0_m=1", "network.range_dmax_m=2"});
  // Tick 1's samples were used (a core in real time with a model takes the gate's samples).
  EXPECT_EQ(linked.state_publish_ns, (std::vector<std::int64_t>{201, 202, 0, 204, 205}));
  EXPECT_EQ(linked.state_tick, plain.state_tick);
  // Dead reckoning: the same stale states, another command (the leader is where it flew since).
  EXPECT_NE(linked.output.command.V_c, plain.output.command.V_c);
  // Every peer is more than 2 m away: tick 1's samples are lost by range, tick 0's are used.
  EXPECT_EQ(ranged.state_publish_ns, (std::vector<std::int64_t>{101, 102, 0, 104, 105}));
}

// Real-time consistency: the leader is the authority on its group. A member adopts the
// leader's decision, leaves (as a group of its own) when the leader no longer counts it, and a
// peer declared lost is admitted again when heard again; none of it moves next_id.
const guidance::Group* group_with(const AgentCore& c, guidance::AgentId id) {
  for (const guidance::Group& g : c.groups().groups) {
    if (std::find(g.members.begin(), g.members.end(), id) != g.members.end()) {
      return &g;
    }
  }
  return nullptr;
}

// Agent 3's group as its leader would decide it: avoiding obstacle 1 on the left, UAV 4
// commanding.
guidance::Group avoiding_left(const AgentCore& c) {
  guidance::Group g = *group_with(c, 3);
  g.mode = guidance::GroupMode::kAvoid;
  g.side = guidance::Side::kLeft;
  g.commanding = 4;
  g.obstacle = 1;
  return g;
}

TEST(AgentCore, RealTimeMemberAdoptsItsLeadersDecisionUnlessItsOwnIsNewer) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  AgentCore me(s, 3, Pace::kRealtime);
  me.step_newest(live);
  const guidance::Group theirs = avoiding_left(me);
  me.offer_decision(0, 1, theirs);
  me.step_newest(live);
  ASSERT_NE(group_with(me, 3), nullptr);
  EXPECT_EQ(group_with(me, 3)->side, guidance::Side::kLeft);
  EXPECT_EQ(group_with(me, 3)->commanding, 4U);
  EXPECT_EQ(me.consistency().adopted, 1U);
  const guidance::GroupId next_id = me.groups().next_id;
  // Its own group then changes (agent 5 lost in its view, at tick 2): a decision of tick 1 is
  // older than that change and is not adopted; one of tick 2 is.
  std::set<guidance::AgentId> without5{1, 2, 3, 4};
  me.step_newest(without5);
  ASSERT_EQ(group_with(me, 3)->members, (std::vector<guidance::AgentId>{1, 2, 3, 4}));
  me.offer_decision(1, 1, theirs);
  me.step_newest(without5);
  EXPECT_EQ(group_with(me, 3)->members, (std::vector<guidance::AgentId>{1, 2, 3, 4}));
  EXPECT_EQ(me.consistency().adopted, 1U);
  me.offer_decision(2, 1, theirs);
  me.step_newest(live);
  EXPECT_EQ(group_with(me, 3)->members, (std::vector<guidance::AgentId>{1, 2, 3, 4, 5}));
  EXPECT_EQ(me.consistency().adopted, 2U);
  EXPECT_EQ(me.groups().next_id, next_id);
}

// A leader that split its group alone sends the other half too (before its own): a member of
// that half adopts it whatever the order the two come in, and does not leave; a decision of
// that leader older than the split, coming late, changes nothing. A member of neither half
// leaves.
TEST(AgentCore, RealTimeMemberOfTheOtherHalfOfASplitAdoptsItAndAnOlderDecisionIsIgnored) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  AgentCore four(s, 4, Pace::kRealtime);
  AgentCore five(s, 5, Pace::kRealtime);
  four.step_newest(live);
  five.step_newest(live);
  const guidance::Group unsplit = *group_with(four, 4);
  guidance::Group left_half = unsplit;
  left_half.id = unsplit.id + 1;
  left_half.leader = 1;
  left_half.members = {1, 3};
  guidance::Group right_half = unsplit;
  right_half.id = unsplit.id + 2;
  right_half.leader = 2;
  right_half.members = {2, 4};
  four.offer_decision(5, 1, left_half);  // its own half first: the worse order
  four.offer_decision(5, 1, right_half);
  four.step_newest(live);
  ASSERT_NE(group_with(four, 4), nullptr);
  EXPECT_EQ(group_with(four, 4)->id, right_half.id);
  EXPECT_EQ(group_with(four, 4)->leader, 2U);
  EXPECT_EQ(four.consistency().left, 0U);
  four.offer_decision(3, 1, unsplit);  // older than the split, from the same leader
  four.step_newest(live);
  EXPECT_EQ(group_with(four, 4)->id, right_half.id);
  // Agent 5 is in neither half: its leader no longer counts it, although under another id.
  five.offer_decision(5, 1, left_half);
  five.step_newest(live);
  ASSERT_NE(group_with(five, 5), nullptr);
  EXPECT_EQ(group_with(five, 5)->id, AgentCore::kReadmittedGroupBase + 5);
  EXPECT_EQ(five.consistency().left, 1U);
}

// Real time: range-dependent loss applies to decisions too, from the publisher's newest state
// and this agent's position then, as lockstep takes it from the carrying state. Every agent of
// the V is more than 2 m from every other: a range that ends at 2 m loses every decision; one
// that begins far beyond the V loses none.
TEST(AgentCore, RealTimeDecisionFromBeyondTheRangeIsLost) {
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  auto adopted = [&live](const std::vector<std::string>& sets) {
    const scenario::Scenario s = load("paper_split", sets);
    AgentCore me(s, 3, Pace::kRealtime);
    me.step_newest(live);
    me.offer_decision(0, 1, avoiding_left(me));
    me.step_newest(live);
    return me.consistency().adopted;
  };
  EXPECT_EQ(adopted({"network.seed=1"}), 1U);
  EXPECT_EQ(adopted({"network.group_decision.range_d0_m=5000",
                     "network.group_decision.range_dmax_m=6000"}),
            1U);
  EXPECT_EQ(
      adopted({"network.group_decision.range_d0_m=1", "network.group_decision.range_dmax_m=2"}),
      0U);
  // The range of another stream does not touch decisions.
  EXPECT_EQ(adopted({"network.agent_state.range_d0_m=1", "network.agent_state.range_dmax_m=2"}),
            1U);
}

// The agent a split decision names leader of the other half waits kOwnHalfGraceS for its own
// computation of the split (which emits the half's events; the record takes them from the
// half's leader), and meanwhile does not leave because its old leader no longer counts it.
TEST(AgentCore, RealTimeNewLeaderOfTheOtherHalfWaitsItsGraceBeforeAdoptingIt) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  AgentCore two(s, 2, Pace::kRealtime);
  two.step_newest(live);
  const guidance::Group unsplit = *group_with(two, 2);
  guidance::Group left_half = unsplit;
  left_half.id = unsplit.id + 1;
  left_half.leader = 1;
  left_half.members = {1, 3, 5};
  guidance::Group right_half = unsplit;
  right_half.id = unsplit.id + 2;
  right_half.leader = 2;
  right_half.members = {2, 4};
  const std::uint64_t k = two.tick();
  two.offer_decision(k, 1, right_half);
  two.offer_decision(k, 1, left_half);
  const auto grace = static_cast<std::uint64_t>(std::llround(AgentCore::kOwnHalfGraceS / s.dt));
  while (two.tick() < k + grace) {
    two.step_newest(live);
    ASSERT_EQ(group_with(two, 2)->id, unsplit.id) << "tick " << two.tick();
  }
  EXPECT_EQ(two.consistency().left, 0U);
  const StepResult r = two.step_newest(live);
  EXPECT_EQ(group_with(two, 2)->id, right_half.id);
  EXPECT_EQ(group_with(two, 2)->leader, 2U);
  EXPECT_EQ(two.consistency().adopted, 1U);
  EXPECT_EQ(two.consistency().left, 0U);
  // Adopted, the half's events are this agent's to emit (the record takes a group's events from
  // its leader): its split from the unsplit group, at the decision's time; it is not avoiding.
  std::vector<guidance::GuidanceEvent> mine;
  std::copy_if(
      r.events.begin(), r.events.end(), std::back_inserter(mine),
      [&right_half](const guidance::GuidanceEvent& e) { return e.group == right_half.id; });
  ASSERT_EQ(mine.size(), 1U);
  EXPECT_EQ(mine[0].type, guidance::EventType::kSplit);
  EXPECT_EQ(mine[0].parent, unsplit.id);
  EXPECT_EQ(mine[0].leader, 2U);
  EXPECT_EQ(mine[0].members, right_half.members);
  EXPECT_DOUBLE_EQ(mine[0].t, static_cast<double>(k) * s.dt);
}

// The same, for a half that is avoiding: its avoidance start comes with its split, "adopted".
TEST(AgentCore, RealTimeAdoptedHalfInAvoidanceEmitsItsSplitAndAvoidanceStart) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  AgentCore two(s, 2, Pace::kRealtime);
  two.step_newest(live);
  const guidance::Group unsplit = *group_with(two, 2);
  guidance::Group right_half = unsplit;
  right_half.id = unsplit.id + 2;
  right_half.leader = 2;
  right_half.members = {2, 4};
  right_half.mode = guidance::GroupMode::kAvoid;
  right_half.side = guidance::Side::kRight;
  right_half.commanding = 4;
  right_half.obstacle = 1;
  const std::uint64_t k = two.tick();
  two.offer_decision(k, 1, right_half);
  std::vector<guidance::GuidanceEvent> events;
  for (int i = 0; i < 100 && two.consistency().adopted == 0; ++i) {
    const StepResult r = two.step_newest(live);
    events.insert(events.end(), r.events.begin(), r.events.end());
  }
  ASSERT_EQ(two.consistency().adopted, 1U);
  std::erase_if(
      events, [&right_half](const guidance::GuidanceEvent& e) { return e.group != right_half.id; });
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].type, guidance::EventType::kSplit);
  EXPECT_EQ(events[0].side, guidance::Side::kRight);
  EXPECT_EQ(events[1].type, guidance::EventType::kAvoidStart);
  EXPECT_EQ(events[1].detail, "adopted");
  EXPECT_EQ(events[1].commanding, 4U);
  EXPECT_EQ(events[1].parent, unsplit.id);
  EXPECT_TRUE(std::isnan(events[1].omega_c));
  EXPECT_DOUBLE_EQ(events[1].t, static_cast<double>(k) * s.dt);
}

// The decisions a leader sends: its group when it changes, when it became its leader, and on
// every repetition tick; nothing from a follower.
TEST(AgentCore, RealTimeLeaderSendsItsGroupOnChangeAndEverySecondAFollowerNothing) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  AgentCore one(s, 1, Pace::kRealtime);
  AgentCore two(s, 2, Pace::kRealtime);
  std::size_t sent = 0;
  std::size_t repeats = 0;
  for (int i = 0; i < 250; ++i) {
    const std::uint64_t k = one.tick();
    const StepResult r = one.step_newest(live);
    EXPECT_TRUE(two.step_newest(live).decisions.empty()) << "tick " << k;
    sent += r.decisions.size();
    repeats += one.repeats_decision(k) ? 1U : 0U;
    if (one.repeats_decision(k) || k == 0) {
      ASSERT_EQ(r.decisions.size(), 1U) << "tick " << k;
      EXPECT_EQ(r.decisions[0].leader, 1U);
    }
  }
  EXPECT_EQ(repeats, 3U);  // ticks 0, 100, 200 at dt 0.01 s
  EXPECT_EQ(sent, 3U);     // nothing changed in 2.5 s of cruise
}

TEST(AgentCore, RealTimeMemberDroppedByItsLeaderLeavesAndAPeerHeardAgainIsReadmitted) {
  const scenario::Scenario s = load("paper_split");
  const std::set<guidance::AgentId> live{1, 2, 3, 4, 5};
  AgentCore two(s, 2, Pace::kRealtime);
  AgentCore one(s, 1, Pace::kRealtime);
  two.step_newest(live);
  one.step_newest(live);
  // Agent 1 (the leader) declares 2 lost: its group goes on without it.
  const std::set<guidance::AgentId> without2{1, 3, 4, 5};
  one.step_newest(without2);
  const guidance::Group reformed = *group_with(one, 1);
  ASSERT_EQ(reformed.members, (std::vector<guidance::AgentId>{1, 3, 4, 5}));
  const guidance::GroupId next_id = one.groups().next_id;
  // Agent 2 hears that decision: its leader no longer counts it, so it leaves.
  two.offer_decision(1, 1, reformed);
  const StepResult r = two.step_newest(live);
  const guidance::Group* own = group_with(two, 2);
  ASSERT_NE(own, nullptr);
  EXPECT_EQ(own->id, AgentCore::kReadmittedGroupBase + 2);
  EXPECT_EQ(own->members, (std::vector<guidance::AgentId>{2}));
  EXPECT_EQ(group_with(two, 1)->members, reformed.members);
  EXPECT_EQ(two.consistency().left, 1U);
  EXPECT_TRUE(std::any_of(r.events.begin(), r.events.end(), [](const guidance::GuidanceEvent& e) {
    return e.type == guidance::EventType::kRejoined;
  }));
  // Agent 1 hears 2 again: admitted again, as the same group of its own.
  one.readmit(2);
  one.step_newest(live);
  ASSERT_NE(group_with(one, 2), nullptr);
  EXPECT_EQ(group_with(one, 2)->id, AgentCore::kReadmittedGroupBase + 2);
  EXPECT_EQ(one.consistency().readmitted, 1U);
  EXPECT_EQ(one.groups().next_id, next_id);
  EXPECT_EQ(two.groups().next_id, next_id);
}

// The radar lost: the barrier no longer needs tracks; the last ones are kept for
// faults.radar_hold_s of simulated time, then there are none.
TEST(AgentCore, RadarLostHoldsTheLastTracksThenNone) {
  const scenario::Scenario s = load("paper_split", {"faults.radar_hold_s=0.02"});  // 2 ticks
  const std::set<guidance::AgentId> live{1};
  AgentCore c(s, 1);
  const guidance::RadarModel radar = scenario::radar_model(s);
  PeerState p = c.initial_state();
  guidance::TrackSet tr = guidance::radar_tracks(radar, 1, p.state, s.obstacles, 0, 0.0);
  ASSERT_FALSE(tr.tracks.empty());
  c.offer_state(p);
  c.offer_tracks(0, tr, 42);
  StepResult r = c.step(live, true);
  EXPECT_EQ(r.track_publish_ns, 42);
  for (std::uint64_t k = 1; k <= 4; ++k) {
    PeerState next = r.next;
    c.offer_state(next);
    EXPECT_FALSE(c.ready(live, true));  // no tracks of tick k
    EXPECT_TRUE(c.ready(live, false));  // the radar is lost: states suffice
    r = c.step(live, false);
    // Lost at tick 1: held at ticks 1, 2 and 3 (0, 0.01 and 0.02 s after the loss), gone at 4.
    // Counted from the loss, not from the track's tick, so that every agent's last tracks go at
    // the same tick whatever tick each came from (see AgentCore::track_held).
    EXPECT_EQ(r.track_publish_ns, k <= 3 ? 42 : 0) << "tick " << k;
  }
}

TEST(AgentCore, UnknownSelfIdThrows) {
  EXPECT_THROW(AgentCore(load("paper_split"), 9), std::invalid_argument);
}

}  // namespace
}  // namespace skein::agent
