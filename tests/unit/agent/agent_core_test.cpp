// N AgentCores exchanging their samples in memory (each in its own order) fly exactly the
// reference simulator's trajectory: the replicated design of the lockstep mode, without DDS.
#include "skein/agent/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"
#include "skein/supervisor/record_assembler.hpp"

namespace skein::agent {
namespace {

scenario::Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/" + name + ".yaml", sets);
}

// Flies the scenario with one AgentCore per agent and a radar computed from the published
// states; returns every agent's published samples, tick-major.
// With newest = true the cores take the real-time step (newest data, never blocking) on the
// same complete deliveries.
std::vector<PeerState> fly_replicated(
    const scenario::Scenario& s, std::uint64_t shuffle_seed,
    std::vector<std::vector<guidance::GuidanceEvent>>* events = nullptr, bool newest = false) {
  std::vector<AgentCore> cores;
  for (const guidance::AgentSpec& a : s.agents) {
    cores.emplace_back(s, a.id);
  }
  const guidance::RadarModel radar = scenario::radar_model(s);
  std::set<guidance::AgentId> live;
  for (const guidance::AgentSpec& a : s.agents) {
    live.insert(a.id);
  }
  std::vector<PeerState> current;
  for (const AgentCore& c : cores) {
    current.push_back(c.initial_state());
  }
  std::vector<PeerState> published = current;
  std::mt19937_64 rng(shuffle_seed);
  for (int guard = 0; guard < 100000; ++guard) {
    // Delivery in a different order to every core.
    for (AgentCore& c : cores) {
      std::vector<PeerState> order = current;
      std::shuffle(order.begin(), order.end(), rng);
      for (const PeerState& p : order) {
        c.offer_state(p);
      }
      for (const PeerState& p : order) {
        c.offer_tracks(p.tick,
                       guidance::radar_tracks(radar, p.id, p.state, s.obstacles, p.tick, p.t));
      }
    }
    std::vector<PeerState> next;
    bool finished = false;
    for (AgentCore& c : cores) {
      EXPECT_TRUE(c.ready(live, true));
      const StepResult r = newest ? c.step_newest(live) : c.step(live);
      next.push_back(r.next);
      finished = r.finished;
      if (events != nullptr && c.self() == cores.front().self()) {
        events->push_back(r.events);
      }
    }
    for (const PeerState& p : next) {
      published.push_back(p);
    }
    if (finished) {
      break;
    }
    current = next;
  }
  return published;
}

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
TEST(RecordAssembler, RebuildsTheSimulatorRecordFromSamples) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=50"});
  const sim::RunRecord rec = sim::Simulator(s).run();
  std::vector<std::vector<guidance::GuidanceEvent>> events;
  std::vector<PeerState> pub = fly_replicated(s, 7, &events);
  std::mt19937_64 rng(3);
  // Scramble within windows of a few ticks, as a network would.
  for (std::size_t i = 0; i + 20 < pub.size(); i += 20) {
    std::shuffle(pub.begin() + static_cast<std::ptrdiff_t>(i),
                 pub.begin() + static_cast<std::ptrdiff_t>(i + 20), rng);
  }
  supervisor::RecordAssembler as(s);
  for (std::size_t k = 0; k < events.size(); ++k) {
    for (std::size_t j = 0; j < events[k].size(); ++j) {
      as.add_event(k, static_cast<std::uint32_t>(j), sim::to_record(events[k][j], k));
    }
  }
  for (const PeerState& p : pub) {
    as.add_state(p);
    as.flush();
  }
  const sim::RunRecord got = as.finish();
  EXPECT_TRUE(as.gaps().empty());
  ASSERT_EQ(got.states.size(), rec.states.size());
  for (std::size_t i = 0; i < rec.states.size(); ++i) {
    ASSERT_EQ(got.states[i].state.p_W, rec.states[i].state.p_W) << i;
    ASSERT_EQ(got.states[i].command.psi_c, rec.states[i].command.psi_c) << i;
    ASSERT_EQ(got.states[i].group, rec.states[i].group) << i;
  }
  ASSERT_EQ(got.events.size(), rec.events.size());
  for (std::size_t i = 0; i < rec.events.size(); ++i) {
    EXPECT_EQ(got.events[i].type, rec.events[i].type) << i;
    EXPECT_EQ(got.events[i].tick, rec.events[i].tick) << i;
    EXPECT_EQ(got.events[i].group, rec.events[i].group) << i;
  }
  ASSERT_EQ(got.separations.size(), rec.separations.size());
  EXPECT_EQ(got.separations.back().obstacle_distance, rec.separations.back().obstacle_distance);
}

// A supervisor that was down: the samples of ticks 1000..1599 never reach it. skip_to names
// that interval (RunRecord::missing, one supervisor_gap event) and every other tick is the
// simulator's; a fault event heard twice (transient-local, after a restart) is kept once.
TEST(RecordAssembler, NamesTheTicksNobodyLoggedAndKeepsTheRest) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=20"});
  const sim::RunRecord rec = sim::Simulator(s).run();
  const std::vector<PeerState> pub = fly_replicated(s, 7, nullptr);
  supervisor::RecordAssembler as(s);
  constexpr std::uint32_t kFaultIndex = 1U << 20U;  // as app::kFaultEventIndexBase
  for (const PeerState& p : pub) {
    if (p.tick < 1000) {
      as.add_state(p);
    }
  }
  as.flush();
  EXPECT_EQ(as.next_tick(), 999U);  // tick 999 needs the samples of tick 1000 too
  sim::EventRecord lost;
  lost.type = "agent_lost";
  lost.detail = "by agent 2";
  as.add_event(10, kFaultIndex, lost, true);
  as.add_event(10, kFaultIndex, lost, true);  // heard again after a restart
  as.skip_to(1600, "the supervisor was down");
  as.skip_to(1500, "ignored: behind");
  for (const PeerState& p : pub) {
    if (p.tick >= 1600) {
      as.add_state(p);
    }
  }
  const sim::RunRecord got = as.finish();
  EXPECT_TRUE(as.gaps().empty());
  ASSERT_EQ(got.missing.size(), 1U);
  EXPECT_EQ(got.missing[0].first_tick, 999U);
  EXPECT_EQ(got.missing[0].last_tick, 1599U);
  std::size_t gap_events = 0;
  std::size_t lost_events = 0;
  for (const sim::EventRecord& e : got.events) {
    gap_events += e.type == "supervisor_gap" ? 1U : 0U;
    lost_events += e.type == "agent_lost" ? 1U : 0U;
  }
  EXPECT_EQ(gap_events, 1U);
  EXPECT_EQ(lost_events, 1U);
  const std::size_t n = s.agents.size();
  ASSERT_EQ(got.states.size(), rec.states.size() - 601 * n);
  for (std::size_t i = 0; i < got.states.size(); ++i) {
    const std::size_t j = got.states[i].tick < 999 ? i : i + 601 * n;
    ASSERT_EQ(got.states[i].tick, rec.states[j].tick) << i;
    ASSERT_EQ(got.states[i].state.p_W, rec.states[j].state.p_W) << i;
  }
  EXPECT_EQ(sim::summarize(got)["overall"]["complete"], false);
}

// One agent's sample marked final does not end the record: the other agents fly on, and that
// agent's next sample shows it was not final. The record is the simulator's, whole. (Before,
// the first final sample ended the record there, still marked complete.)
TEST(RecordAssembler, OneAgentsFinalSampleAloneEndsNothing) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=10"});
  const sim::RunRecord rec = sim::Simulator(s).run();
  const std::vector<PeerState> pub = fly_replicated(s, 7, nullptr);
  supervisor::RecordAssembler as(s);
  for (const PeerState& p : pub) {
    if (p.tick == 500 && p.id == 3) {
      PeerState early = p;
      early.final = true;  // came first: it is the sample logged for tick 500
      as.add_state(early);
    }
    as.add_state(p);
    as.flush();
  }
  const sim::RunRecord got = as.finish();
  EXPECT_TRUE(got.missing.empty());
  ASSERT_EQ(got.states.size(), rec.states.size());
  EXPECT_EQ(got.ticks, rec.ticks);
  EXPECT_EQ(sim::summarize(got)["overall"]["complete"], true);
}

// A record that stops short (the supervisor stalled, or was stopped) says so: the ticks from
// where it stops to the scenario's last are missing with the reason, complete and
// all_reached_goal are false. An empty record (nothing ever received: every agent "lost") does
// not claim that every agent reached the goal either.
TEST(RecordAssembler, ARecordCutShortIsIncompleteAndReachesNoGoal) {
  // The goal moved close, so that the whole flight reaches it.
  const scenario::Scenario s = load("paper_split", {"goal.position_m=[300,0,0]"});
  const sim::RunRecord rec = sim::Simulator(s).run();
  ASSERT_EQ(sim::summarize(rec)["overall"]["all_reached_goal"], true);
  const std::vector<PeerState> pub = fly_replicated(s, 7, nullptr);
  const std::uint64_t last = pub.back().tick;
  supervisor::RecordAssembler as(s);
  for (const PeerState& p : pub) {
    if (p.tick + 5 < last) {  // the last samples never come
      as.add_state(p);
    }
  }
  const sim::RunRecord got = as.finish("nothing received for 5 s");
  ASSERT_EQ(got.missing.size(), 1U);
  EXPECT_EQ(got.missing[0].why, "nothing received for 5 s");
  EXPECT_EQ(got.missing[0].first_tick, got.ticks);
  EXPECT_EQ(got.missing[0].last_tick,
            static_cast<std::uint64_t>(std::floor(s.duration / s.dt + 1e-9)));
  const nlohmann::json sum = sim::summarize(got);
  EXPECT_EQ(sum["overall"]["complete"], false);
  EXPECT_EQ(sum["overall"]["all_reached_goal"], false);
  EXPECT_EQ(got.events.back().type, "record_incomplete");

  supervisor::RecordAssembler none(s);
  const nlohmann::json empty = sim::summarize(none.finish("stopped by SIGTERM at tick 0"));
  EXPECT_EQ(empty["overall"]["complete"], false);
  EXPECT_EQ(empty["overall"]["all_reached_goal"], false);
  EXPECT_TRUE(empty["groups"].empty());
}

// A lost agent is in no group at the end: the groups are read from the last tick's rows, not
// from each agent's last row (where the lost agent still named its group and leader).
TEST(RecordAssembler, ALostAgentIsInNoFinalGroup) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=8"});
  const std::vector<PeerState> pub = fly_replicated(s, 7, nullptr);
  supervisor::RecordAssembler as(s);
  as.mark_lost(1, 300);  // the leader
  for (const PeerState& p : pub) {
    if (p.id != 1 || p.tick <= 300) {
      as.add_state(p);
    }
  }
  const sim::RunRecord got = as.finish();
  EXPECT_TRUE(got.missing.empty());
  ASSERT_FALSE(got.final_groups.groups.empty());
  for (const guidance::Group& g : got.final_groups.groups) {
    EXPECT_EQ(std::count(g.members.begin(), g.members.end(), 1U), 0) << "group " << g.id;
  }
  const nlohmann::json sum = sim::summarize(got);
  EXPECT_EQ(sum["overall"]["lost_agents"], nlohmann::json::array({1}));
  EXPECT_EQ(sum["overall"]["complete"], true);
}

// Agent 4 freezes at tick 300 (the others declare it lost at tick 301 and fly on), comes back
// at tick 400 and asks to rejoin. The coordinator (agent 1) answers; every core, agent 4's
// included, then holds the same table at every tick: {4} is a group of its own from the
// announced tick, with one agent_rejoined event, and the run goes on to the end.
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
