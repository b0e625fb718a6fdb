// RecordAssembler: the supervisor's record rebuilt from the samples of a replicated flight.
#include "skein/supervisor/record_assembler.hpp"

#include <gtest/gtest.h>

#include "../agent/replicated_flight.hpp"

#include "skein/membership/peer_state.hpp"
#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"

namespace skein::agent {
namespace {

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
  constexpr std::uint32_t kFaultIndex = membership::kFaultEventIndexBase;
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

// A sample lost on the way (a supervisor behind a keep-last history, real time): once that
// agent's samples went a lease further the row is a hole, not something to wait for; the rest
// follows. In lockstep (holes not allowed) the record waits.
TEST(RecordAssembler, ALostSampleIsAHoleOnceALaterOneOfThatAgentCame) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=4"});
  const sim::RunRecord rec = sim::Simulator(s).run();
  const std::vector<PeerState> pub = fly_replicated(s, 7, nullptr);
  supervisor::RecordAssembler lockstep(s);
  supervisor::RecordAssembler as(s);
  as.allow_holes();
  for (const PeerState& p : pub) {
    if (p.id != 3 || p.tick != 100) {
      lockstep.add_state(p);
      lockstep.flush();
      as.add_state(p);
      as.flush();
    }
  }
  EXPECT_EQ(lockstep.next_tick(), 99U);  // lockstep waits: it never loses a sample
  EXPECT_TRUE(as.finished());
  ASSERT_EQ(as.gaps().size(), 1U);
  EXPECT_EQ(as.gaps()[0].agent, 3U);
  EXPECT_EQ(as.gaps()[0].from_tick, 99U);  // row 99 needs sample 100's command
  EXPECT_EQ(as.gaps()[0].to_tick, 100U);
  const sim::RunRecord got = as.finish();
  EXPECT_EQ(got.states.size(), rec.states.size() - 2);
  EXPECT_TRUE(got.missing.empty());
}

// Every agent declared lost at once (a machine-wide stall in real time): no row of nobody is
// appended past the data (the loop used to append empty ticks until memory ran out); when they
// are heard again (real time heals false losses) the record goes on from there.
TEST(RecordAssembler, EveryoneLostAppendsNothingPastTheDataAndResumesWhenHeardAgain) {
  const scenario::Scenario s = load("paper_split", {"time.duration_s=8"});
  const std::vector<PeerState> pub = fly_replicated(s, 7, nullptr);
  supervisor::RecordAssembler as(s);
  for (const PeerState& p : pub) {
    if (p.tick <= 300) {
      as.add_state(p);
    }
  }
  for (guidance::AgentId id = 1; id <= 5; ++id) {
    as.mark_lost(id, 300);
  }
  as.flush();
  EXPECT_LE(as.next_tick(), 301U);
  EXPECT_FALSE(as.finished());
  for (guidance::AgentId id = 1; id <= 5; ++id) {
    as.rejoin(id, 350);
  }
  for (const PeerState& p : pub) {
    if (p.tick >= 350) {
      as.add_state(p);
    }
  }
  const sim::RunRecord got = as.finish();
  EXPECT_TRUE(got.missing.empty());
  EXPECT_EQ(got.ticks, sim::Simulator(s).run().ticks);
  std::size_t rows_after = 0;
  for (const sim::AgentTickRecord& r : got.states) {
    rows_after += r.tick >= 350 ? 1U : 0U;
  }
  EXPECT_EQ(rows_after, 5U * (got.ticks - 350));
}

// Agent 4 freezes at tick 300 (the others declare it lost at tick 301 and fly on), comes back
// at tick 400 and asks to rejoin. The coordinator (agent 1) answers; every core, agent 4's
// included, then holds the same table at every tick: {4} is a group of its own from the
// announced tick, with one agent_rejoined event, and the run goes on to the end.
}  // namespace
}  // namespace skein::agent
