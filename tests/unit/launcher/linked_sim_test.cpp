// skein sim with a link model: one AgentCore per agent, each on its own view.
#include "skein/launcher/linked_sim.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/agent/agent_core.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/sim/simulator.hpp"

namespace skein::launcher {
namespace {

// 40 s of flight cover detection, decision, split and the first exit; the whole flight takes
// over a minute per test under ASan at -O0.
scenario::Scenario paper_split(std::vector<std::string> sets) {
  sets.insert(sets.begin(), "time.duration_s=40");
  return scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/paper_split.yaml", sets);
}

void expect_same_states(const sim::RunRecord& a, const sim::RunRecord& b) {
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    const sim::AgentTickRecord& x = a.states[i];
    const sim::AgentTickRecord& y = b.states[i];
    ASSERT_EQ(x.tick, y.tick) << "row " << i;
    ASSERT_EQ(x.id, y.id) << "row " << i;
    ASSERT_EQ(x.state.p_W, y.state.p_W) << "row " << i << " tick " << x.tick << " agent " << x.id;
    ASSERT_EQ(x.command.psi_c, y.command.psi_c) << "row " << i;
    ASSERT_EQ(x.group, y.group) << "row " << i;
  }
}

TEST(LinkedSim, APerfectLinkFliesExactlyLikeTheReferenceSimulator) {
  const sim::RunRecord ref = sim::Simulator(paper_split({})).run();
  const sim::RunRecord linked = fly_linked(paper_split({"network.seed=1"}));
  expect_same_states(ref, linked);
  EXPECT_EQ(ref.events.size(), linked.events.size());
}

TEST(LinkedSim, ALossyLinkChangesTheFlightAndRepeatsExactly) {
  const std::vector<std::string> link = {"network.delay_s=0.2", "network.loss=0.3",
                                         "network.seed=4"};
  const sim::RunRecord a = fly_linked(paper_split(link));
  const sim::RunRecord b = fly_linked(paper_split(link));
  expect_same_states(a, b);
  const sim::RunRecord ref = sim::Simulator(paper_split({})).run();
  ASSERT_EQ(a.states.size() > 0, true);
  bool differs = a.states.size() != ref.states.size();
  for (std::size_t i = 0; !differs && i < a.states.size(); ++i) {
    differs = a.states[i].state.p_W != ref.states[i].state.p_W;
  }
  EXPECT_TRUE(differs) << "a 0.2 s, 30 % loss link left the flight unchanged";
}

// Safety does not wait for the network: every agent decides on its own view, so with every
// group decision and event lost (and the states and frames on time) each one still avoids at
// the same tick as the reference simulator: the flight is unchanged.
TEST(LinkedSim, LosingEveryDecisionAndEventChangesNoAvoidance) {
  const sim::RunRecord ref = sim::Simulator(paper_split({})).run();
  const sim::RunRecord linked = fly_linked(
      paper_split({"network.group_decision.loss=1", "network.event.loss=1", "network.seed=2"}));
  expect_same_states(ref, linked);
}

// Consistency (docs/network.md): with every agent's states 2 s late and 30 % lost, views
// differ for long; at 41.35 s the leader decides alone to split. Members adopt the decisions
// the leaders' states carry (the other half of the split included, sent by the leader that
// split), so no member's copy of its group stays unlike its leader's for longer than the
// leaders' once-a-second repetition. Without the decisions the copies differ for 1.7 s. Before
// the other half was sent, its members kept the unsplit group for good (108 s over the whole
// flight); without it but with the leave rule they fly on alone.
TEST(LinkedSim, LateStatesLeaveNoMembersCopyUnlikeItsLeadersLongerThanARepetition) {
  const auto fly = [](const char* decision_loss, LinkedStats* st) {
    return fly_linked(
        scenario::load_scenario(
            std::string(SKEIN_SCENARIO_DIR) + "/paper_preserved.yaml",
            {"time.duration_s=45", "network.agent_state.delay_s=2", "network.agent_state.loss=0.3",
             "network.seed=2", std::string("network.group_decision.loss=") + decision_loss}),
        st);
  };
  LinkedStats with;
  LinkedStats without;
  fly("0", &with);
  fly("1", &without);
  EXPECT_GT(with.adopted, 0U);
  EXPECT_EQ(without.adopted, 0U);
  // The other half of the split reached its members: none was left to fly on alone.
  EXPECT_EQ(with.left, 0U);
  EXPECT_LE(with.longest_disagreement_s, agent::AgentCore::kDecisionRepeatS + 0.005);
  EXPECT_LT(with.mismatch_ticks, without.mismatch_ticks);
  EXPECT_GT(without.longest_disagreement_s, with.longest_disagreement_s);
  // That adopting is as deterministic as the rest: process.lockstep_adopting_link (the agent
  // processes over DDS equal skein sim over this link).
}

TEST(LinkedSim, RefusesAScenarioWithoutALinkModel) {
  EXPECT_THROW(fly_linked(paper_split({})), std::invalid_argument);
}

}  // namespace
}  // namespace skein::launcher
