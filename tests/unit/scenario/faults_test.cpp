// Fault plans: parse_fault() and parse_fault_plan() on their own, and the faults: section of a
// scenario file (reading, canonical form, --set, errors with their lines, warnings).
#include "skein/scenario/faults.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::expect_same;
using testing::full_yaml;
using testing::load_error;
using testing::minimal_yaml;
using testing::yaml;

constexpr int kAgents = 5;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_TRUE(contains((haystack), (needle))) << "in: " << (haystack)

// The message of the std::invalid_argument thrown by f; fails the test when f throws none.
template <typename F>
std::string invalid_argument_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return "";
}

std::string fault_error(const std::string& item, int agent_count = kAgents) {
  return invalid_argument_of([&] { parse_fault(item, agent_count); });
}

std::string plan_error(const std::string& text, int agent_count = kAgents) {
  return invalid_argument_of([&] { parse_fault_plan(text, agent_count); });
}

// A file with a section after the two required lines: the section starts on line 3.
std::string with(const char* text) { return minimal_yaml() + yaml(text); }

Scenario load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_scenario_text(text, "test.yaml", overrides);
}

// --- one fault ---------------------------------------------------------------------------------

TEST(FaultParse, KillOfAnAgent) {
  const Fault f = parse_fault("kill:4@30s", kAgents);
  EXPECT_EQ(f.action, FaultAction::kKill);
  EXPECT_EQ(f.target, "4");
  EXPECT_EQ(f.agent, 4U);
  EXPECT_EQ(f.at_s, 30.0);
  EXPECT_EQ(f.duration_s, 0.0);
  EXPECT_EQ(f.text, "kill:4@30s");
}

// At the start: SIGKILL once every agent's state of tick 0 is heard, before anyone steps on.
TEST(FaultParse, KillOfAnAgentAtItsFirstWrite) {
  const Fault f = parse_fault(" kill:03@start", kAgents);
  EXPECT_EQ(f.action, FaultAction::kKill);
  EXPECT_EQ(f.agent, 3U);
  EXPECT_TRUE(f.at_start);
  EXPECT_EQ(f.at_s, 0.0);
  EXPECT_EQ(f.text, "kill:3@start");
  EXPECT_FALSE(parse_fault("kill:3@0s", kAgents).at_start);
  const std::vector<Fault> plan = parse_fault_plan("restart:3@5s, kill:3@start", kAgents);
  ASSERT_EQ(plan.size(), 2U);
  EXPECT_EQ(plan[0].text, "kill:3@start");
  EXPECT_CONTAINS(plan_error("kill:3@start, kill:3@2s"), "agent 3 is already killed at 0 s");
}

TEST(FaultParseErrors, StartIsForKillingAnAgentOnly) {
  const std::string why =
      "@start is for killing an agent only (kill:ID@start: SIGKILL once every agent's state of "
      "tick 0 is heard)";
  EXPECT_EQ(fault_error("stop:3@start"), "fault 'stop:3@start': " + why);
  EXPECT_EQ(fault_error("restart:3@start"), "fault 'restart:3@start': " + why);
  EXPECT_EQ(fault_error("kill:radar@start"), "fault 'kill:radar@start': " + why);
  EXPECT_EQ(fault_error("kill:3@start+1s"),
            "fault 'kill:3@start+1s': kill takes no duration '+1s' (only stop has one)");
  EXPECT_CONTAINS(fault_error("kill:3@starts"), "time 'starts' is not a number of seconds");
  EXPECT_CONTAINS(fault_error("kill:9@start"), "agent id 9 is out of range");
}

TEST(FaultParse, StopWithADuration) {
  const Fault f = parse_fault("stop:1@25s+5s", kAgents);
  EXPECT_EQ(f.action, FaultAction::kStop);
  EXPECT_EQ(f.target, "1");
  EXPECT_EQ(f.agent, 1U);
  EXPECT_EQ(f.at_s, 25.0);
  EXPECT_EQ(f.duration_s, 5.0);
  EXPECT_EQ(f.text, "stop:1@25s+5s");
}

TEST(FaultParse, RestartAloneIsOneValidItem) {
  // The order rules (an earlier kill) are the plan's, not the item's.
  const Fault f = parse_fault("restart:3@40s", kAgents);
  EXPECT_EQ(f.action, FaultAction::kRestart);
  EXPECT_EQ(f.agent, 3U);
  EXPECT_EQ(f.at_s, 40.0);
  EXPECT_EQ(f.text, "restart:3@40s");
}

TEST(FaultParse, RadarAndSupervisorTargets) {
  const Fault radar = parse_fault("kill:radar@20s", kAgents);
  EXPECT_EQ(radar.target, "radar");
  EXPECT_EQ(radar.agent, 0U);
  EXPECT_EQ(radar.text, "kill:radar@20s");
  const Fault sup = parse_fault("kill:supervisor@10s", kAgents);
  EXPECT_EQ(sup.target, "supervisor");
  EXPECT_EQ(sup.agent, 0U);
  EXPECT_EQ(parse_fault("restart:supervisor@15s", kAgents).text, "restart:supervisor@15s");
  const Fault stop = parse_fault("stop:radar@1+2", kAgents);
  EXPECT_EQ(stop.target, "radar");
  EXPECT_EQ(stop.duration_s, 2.0);
}

TEST(FaultParse, UnitIsOptionalAndNumbersMayHaveDecimals) {
  const Fault f = parse_fault("stop:2@12.5+0.25", kAgents);
  EXPECT_EQ(f.at_s, 12.5);
  EXPECT_EQ(f.duration_s, 0.25);
  EXPECT_EQ(f.text, "stop:2@12.5s+0.25s");  // canonical: always with the unit
  EXPECT_EQ(parse_fault("kill:2@12.5", kAgents).text, "kill:2@12.5s");
  EXPECT_EQ(parse_fault("kill:2@0", kAgents).at_s, 0.0);
  EXPECT_EQ(parse_fault("kill:2@30.000", kAgents).text, "kill:2@30s");
}

TEST(FaultParse, SpacesAroundTheItemAndLeadingZerosAreCanonicalised) {
  const Fault f = parse_fault("  kill:05@30s ", kAgents);
  EXPECT_EQ(f.target, "5");
  EXPECT_EQ(f.agent, 5U);
  EXPECT_EQ(f.text, "kill:5@30s");
}

TEST(FaultParse, CanonicalTextReadsBackExactly) {
  for (const char* item :
       {"kill:1@0.1s", "kill:1@0.00001s", "kill:1@100000000000000000000s",
        "stop:3@1.0000000000000002s+0.30000000000000004s", "kill:1@1e-5", "kill:1@2.5e+3"}) {
    const Fault f = parse_fault(item, kAgents);
    const Fault back = parse_fault(f.text, kAgents);
    EXPECT_EQ(back.at_s, f.at_s) << item << " -> " << f.text;
    EXPECT_EQ(back.duration_s, f.duration_s) << item << " -> " << f.text;
    EXPECT_EQ(back.text, f.text) << item;
    EXPECT_EQ(to_string(back), f.text) << item;
    EXPECT_FALSE(contains(f.text, "e")) << f.text;  // fixed notation: no exponent
  }
  EXPECT_EQ(parse_fault("kill:1@2.5e+3", kAgents).at_s, 2500.0);
}

TEST(FaultParse, ActionNames) {
  EXPECT_STREQ(to_string(FaultAction::kKill), "kill");
  EXPECT_STREQ(to_string(FaultAction::kStop), "stop");
  EXPECT_STREQ(to_string(FaultAction::kRestart), "restart");
}

// --- one fault: errors -------------------------------------------------------------------------

TEST(FaultParseErrors, UnknownAction) {
  EXPECT_EQ(fault_error("kil:4@30s"),
            "fault 'kil:4@30s': unknown action 'kil' (kill, stop, restart)");
  EXPECT_EQ(fault_error("Kill:4@30s"),
            "fault 'Kill:4@30s': unknown action 'Kill' (kill, stop, restart)");
}

TEST(FaultParseErrors, NotTheForm) {
  EXPECT_EQ(fault_error("kill4@30s"),
            "fault 'kill4@30s': expected ACTION:TARGET@TIME[s][+DURATION[s]], e.g. kill:4@30s "
            "or stop:1@25s+5s");
  EXPECT_CONTAINS(fault_error("3"), "fault '3': expected ACTION:TARGET@TIME");
  EXPECT_CONTAINS(fault_error(""), "the fault is empty");
  EXPECT_EQ(fault_error("kill:4"),
            "fault 'kill:4': missing '@TIME' after the target (e.g. kill:4@30s)");
}

TEST(FaultParseErrors, Target) {
  EXPECT_EQ(fault_error("kill:@30s"),
            "fault 'kill:@30s': missing target (an agent id 1..5, radar or supervisor)");
  EXPECT_EQ(fault_error("kill:6@30s"),
            "fault 'kill:6@30s': agent id 6 is out of range: must be in 1..5");
  EXPECT_EQ(fault_error("kill:0@30s"),
            "fault 'kill:0@30s': agent id 0 is out of range: must be in 1..5");
  EXPECT_EQ(fault_error("kill:4@30s", 3),
            "fault 'kill:4@30s': agent id 4 is out of range: must be in 1..3");
  EXPECT_CONTAINS(fault_error("kill:99999999999999999999@30s"), "is out of range: must be in 1..5");
  EXPECT_EQ(fault_error("kill:radr@30s"),
            "fault 'kill:radr@30s': unknown target 'radr' (an agent id 1..5, radar or supervisor)");
  EXPECT_CONTAINS(fault_error("kill:-1@30s"), "unknown target '-1'");
  EXPECT_CONTAINS(fault_error("kill:2.0@30s"), "unknown target '2.0'");
  EXPECT_CONTAINS(fault_error("kill:Radar@30s"), "unknown target 'Radar'");
}

TEST(FaultParseErrors, TimeMustBeAFiniteNumberAtLeastZero) {
  EXPECT_EQ(fault_error("kill:4@-1s"), "fault 'kill:4@-1s': time '-1s' must be >= 0 s");
  EXPECT_EQ(fault_error("kill:4@infs"), "fault 'kill:4@infs': time 'infs' must be finite");
  EXPECT_EQ(fault_error("kill:4@nan"), "fault 'kill:4@nan': time 'nan' must be finite");
  EXPECT_EQ(fault_error("kill:4@30ms"),
            "fault 'kill:4@30ms': time '30ms' is not a number of seconds (e.g. 30s or 2.5)");
  EXPECT_EQ(fault_error("kill:4@"), "fault 'kill:4@': time is missing");
  EXPECT_EQ(fault_error("kill:4@s"), "fault 'kill:4@s': time 's' has no number");
  EXPECT_CONTAINS(fault_error("kill:4@1e999"), "time '1e999' is out of range");
  EXPECT_CONTAINS(fault_error("kill:4@ 30s"), "is not a number of seconds");
}

TEST(FaultParseErrors, StopNeedsAPositiveFiniteDuration) {
  EXPECT_EQ(fault_error("stop:1@25s"),
            "fault 'stop:1@25s': stop needs a duration: stop:TARGET@TIME+DURATION, e.g. "
            "stop:1@25s+5s (SIGCONT 5 s later)");
  EXPECT_EQ(fault_error("stop:1@25s+0s"), "fault 'stop:1@25s+0s': duration '0s' must be > 0 s");
  EXPECT_EQ(fault_error("stop:1@25s+-1"), "fault 'stop:1@25s+-1': duration '-1' must be > 0 s");
  EXPECT_EQ(fault_error("stop:1@25s+inf"), "fault 'stop:1@25s+inf': duration 'inf' must be finite");
  EXPECT_EQ(fault_error("stop:1@25s+"), "fault 'stop:1@25s+': duration is missing");
  EXPECT_CONTAINS(fault_error("stop:1@25s+5x"), "duration '5x' is not a number of seconds");
}

TEST(FaultParseErrors, KillAndRestartTakeNoDuration) {
  EXPECT_EQ(fault_error("kill:4@30s+5s"),
            "fault 'kill:4@30s+5s': kill takes no duration '+5s' (only stop has one)");
  EXPECT_EQ(fault_error("restart:4@30s+5s"),
            "fault 'restart:4@30s+5s': restart takes no duration '+5s' (only stop has one)");
}

// --- a plan ------------------------------------------------------------------------------------

TEST(FaultPlan, CommaSeparatedListSortedByTime) {
  const std::vector<Fault> plan =
      parse_fault_plan("restart:3@40s, kill:3@20s,stop:1@25s+5s , kill:radar@20s", kAgents);
  ASSERT_EQ(plan.size(), 4U);
  // Stable: kill:3 and kill:radar are both at 20 s and keep the order given.
  EXPECT_EQ(plan[0].text, "kill:3@20s");
  EXPECT_EQ(plan[1].text, "kill:radar@20s");
  EXPECT_EQ(plan[2].text, "stop:1@25s+5s");
  EXPECT_EQ(plan[3].text, "restart:3@40s");
}

TEST(FaultPlan, OneItemAndTheEmptyPlan) {
  ASSERT_EQ(parse_fault_plan("kill:4@30s", kAgents).size(), 1U);
  EXPECT_TRUE(parse_fault_plan("", kAgents).empty());
  EXPECT_TRUE(parse_fault_plan("  ", kAgents).empty());
}

TEST(FaultPlan, KillRestartCyclesAndSupervisor) {
  EXPECT_EQ(parse_fault_plan("kill:3@20s,restart:3@40s", kAgents).size(), 2U);
  EXPECT_EQ(parse_fault_plan("kill:3@20s,restart:3@40s,kill:3@50s,restart:3@60s", kAgents).size(),
            4U);
  EXPECT_EQ(parse_fault_plan("kill:supervisor@10s,restart:supervisor@15s", kAgents).size(), 2U);
  // A kill right at the restart time is fine: the restart comes first (time order, then the order
  // given).
  EXPECT_EQ(parse_fault_plan("kill:3@20s,restart:3@30s,kill:3@30s", kAgents).size(), 3U);
}

TEST(FaultPlan, StopsOfLiveTargets) {
  EXPECT_EQ(parse_fault_plan("stop:1@25s+5s,stop:1@31s+5s", kAgents).size(), 2U);
  EXPECT_EQ(parse_fault_plan("stop:1@25s+5s,kill:1@27s", kAgents).size(),
            2U);  // kill while stopped
  EXPECT_EQ(parse_fault_plan("kill:1@20s,restart:1@30s,stop:1@31s+5s", kAgents).size(), 3U);
  EXPECT_EQ(parse_fault_plan("kill:1@20s,restart:1@30s,stop:1@30s+1s", kAgents).size(), 3U);
  // The kill ended the stop, so the restarted process can be stopped again at once.
  EXPECT_EQ(
      parse_fault_plan("stop:1@25s+50s,kill:1@27s,restart:1@28s,stop:1@29s+1s", kAgents).size(),
      4U);
}

TEST(FaultPlanErrors, RestartNeedsAnEarlierKill) {
  EXPECT_EQ(plan_error("restart:3@40s"),
            "fault 'restart:3@40s': agent 3 is not killed before 40 s (a restart needs a kill:3 at "
            "an earlier time)");
  EXPECT_CONTAINS(plan_error("kill:3@50s,restart:3@40s"), "agent 3 is not killed before 40 s");
  EXPECT_CONTAINS(plan_error("kill:2@20s,restart:3@40s"), "agent 3 is not killed before 40 s");
  EXPECT_EQ(plan_error("kill:3@40s,restart:3@40s"),
            "fault 'restart:3@40s': agent 3 is killed at the same time, 40 s: a restart must come "
            "after its kill");
  EXPECT_EQ(plan_error("kill:radar@10s,restart:radar@20s,restart:radar@30s"),
            "fault 'restart:radar@30s': radar is already restarted at 20 s and not killed since (a "
            "restart needs an earlier kill)");
  EXPECT_CONTAINS(plan_error("restart:supervisor@15s"), "supervisor is not killed before 15 s");
}

TEST(FaultPlanErrors, KillOfAKilledTarget) {
  EXPECT_EQ(plan_error("kill:3@20s,kill:3@30s"),
            "fault 'kill:3@30s': agent 3 is already killed at 20 s (restart it before killing it "
            "again)");
  EXPECT_CONTAINS(plan_error("kill:3@20s,kill:3@20s"), "agent 3 is already killed at 20 s");
}

TEST(FaultPlanErrors, StopOfAKilledTarget) {
  EXPECT_EQ(plan_error("kill:1@20s,stop:1@25s+5s"),
            "fault 'stop:1@25s+5s': agent 1 is killed at 20 s and not restarted by 25 s: a killed "
            "process cannot be stopped");
  EXPECT_CONTAINS(plan_error("kill:1@20s,stop:1@20s+1s"), "agent 1 is killed at 20 s");
}

TEST(FaultPlanErrors, OverlappingStops) {
  EXPECT_EQ(plan_error("stop:1@25s+5s,stop:1@27s+1s"),
            "fault 'stop:1@27s+1s': agent 1 is already stopped from 25 s until 30 s: a second stop "
            "must start after its SIGCONT");
  EXPECT_CONTAINS(plan_error("stop:1@25s+5s,stop:1@30s+1s"), "already stopped");
}

TEST(FaultPlanErrors, TheFirstBadItemInTimeOrderIsReported) {
  const std::vector<Fault> plan = {parse_fault("restart:2@50s", kAgents),
                                   parse_fault("restart:4@45s", kAgents)};
  const std::optional<FaultPlanProblem> p = check_fault_plan(plan);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->index, 1U);  // an index into the plan as given
  EXPECT_CONTAINS(p->message, "fault 'restart:4@45s'");
  EXPECT_FALSE(check_fault_plan(parse_fault_plan("kill:2@1,restart:2@2", kAgents)).has_value());
}

TEST(FaultPlanErrors, ItemErrorsNameTheItem) {
  EXPECT_EQ(plan_error("kill:4@30s,kil:3@5s"),
            "fault 'kil:3@5s': unknown action 'kil' (kill, stop, restart)");
  EXPECT_EQ(plan_error("kill:4@30s,,kill:3@5s"),
            "fault list 'kill:4@30s,,kill:3@5s': item 2 is empty (separate the faults with single "
            "commas)");
  EXPECT_CONTAINS(plan_error("kill:4@30s,"), "item 2 is empty");
  EXPECT_CONTAINS(plan_error("kill:6@30s", 5), "agent id 6 is out of range: must be in 1..5");
}

// --- the faults: section -----------------------------------------------------------------------

TEST(ScenarioFaults, DefaultsWhenTheSectionIsMissingOrEmpty) {
  for (const std::string& text : {minimal_yaml(), with("faults:\n"), with("faults: {}\n"),
                                  with("faults:\n  plan: []\n"), with("faults:\n  plan:\n")}) {
    const Scenario s = load(text);
    const FaultConfig d;
    EXPECT_EQ(s.faults.lease_s, d.lease_s) << text;
    EXPECT_EQ(s.faults.lease_s, 0.5) << text;
    EXPECT_EQ(s.faults.radar_hold_s, 2.0) << text;
    EXPECT_TRUE(s.faults.plan.empty()) << text;
  }
}

TEST(ScenarioFaults, ReadsTheSectionAndSortsThePlan) {
  const Scenario s = load(with(R"(
faults:
  lease_s: 1
  radar_hold_s: 0.5
  plan:
    - restart:4@40s
    - "kill:4@30"
    - stop:1@25s+5s
)"));
  EXPECT_EQ(s.faults.lease_s, 1.0);
  EXPECT_EQ(s.faults.radar_hold_s, 0.5);
  ASSERT_EQ(s.faults.plan.size(), 3U);
  EXPECT_EQ(s.faults.plan[0].text, "stop:1@25s+5s");
  EXPECT_EQ(s.faults.plan[1].text, "kill:4@30s");
  EXPECT_EQ(s.faults.plan[1].agent, 4U);
  EXPECT_EQ(s.faults.plan[2].text, "restart:4@40s");
}

TEST(ScenarioFaults, FlowListOfPlainAndQuotedStrings) {
  const Scenario s = load(with("faults:\n  plan: [kill:4@30s, \"stop:1@25s+5s\"]\n"));
  ASSERT_EQ(s.faults.plan.size(), 2U);
  EXPECT_EQ(s.faults.plan[0].text, "stop:1@25s+5s");
  EXPECT_EQ(s.faults.plan[1].text, "kill:4@30s");
}

TEST(ScenarioFaults, AgentTargetsFollowTheResolvedCount) {
  // With shape custom the count comes from the agents: list.
  const Scenario s = load(with(R"(
formation: {shape: custom}
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2, slot_m: [-30, 30, 0]}
faults: {plan: [kill:2@3]}
)"));
  ASSERT_EQ(s.faults.plan.size(), 1U);
  EXPECT_EQ(s.faults.plan[0].agent, 2U);
  const ScenarioError e = load_error(with(R"(
formation: {shape: custom}
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2, slot_m: [-30, 30, 0]}
faults:
  plan: [kill:3@3]
)"));
  EXPECT_EQ(e.line(), 8);
  EXPECT_EQ(e.key(), "faults.plan[0]");
  EXPECT_CONTAINS(std::string(e.what()), "agent id 3 is out of range: must be in 1..2");
}

TEST(ScenarioFaults, CanonicalFormAndRoundTrip) {
  const Scenario s = load(full_yaml());
  const std::string text = to_yaml(s);
  EXPECT_CONTAINS(text, yaml(R"(
faults:
  lease_s: 1.5
  radar_hold_s: 0
  plan:
    - "kill:supervisor@10s"
    - "kill:radar@20s"
    - "stop:1@25s+5s"
    - "kill:4@30.25s"
    - "restart:4@40s"
)"));
  // faults: is the last section but for network:, which only a file that has one shows.
  const std::string last = "    - \"restart:4@40s\"\nnetwork:\n";
  EXPECT_CONTAINS(text, last);
  const Scenario back = load_scenario_text(text, "canonical.yaml");
  expect_same(s, back);
  EXPECT_EQ(to_yaml(back), text);
  EXPECT_CONTAINS(to_yaml(load(minimal_yaml())),
                  "faults:\n  lease_s: 0.5\n  radar_hold_s: 2\n  plan: []\n");
}

TEST(ScenarioFaults, PlanLayoutDoesNotChangeTheHash) {
  const Scenario a = load(with("faults:\n  plan: [kill:4@30s, \"stop:1@25s+5s\"]\n"));
  const Scenario b = load(with("faults:\n  plan:\n    - stop:1@25.0+5\n    - kill:04@3e1s\n"));
  EXPECT_EQ(scenario_hash(a), scenario_hash(b));
  EXPECT_NE(scenario_hash(a), scenario_hash(load(minimal_yaml())));
  // Spelling out the defaults does not change it either.
  EXPECT_EQ(scenario_hash(load(minimal_yaml())),
            scenario_hash(load(with("faults: {lease_s: 0.5, radar_hold_s: 2, plan: []}\n"))));
}

TEST(ScenarioFaults, SetThePlanAndTheLease) {
  const Scenario s = load(minimal_yaml(), {"faults.plan=[kill:4@30s]", "faults.lease_s=1"});
  ASSERT_EQ(s.faults.plan.size(), 1U);
  EXPECT_EQ(s.faults.plan[0].text, "kill:4@30s");
  EXPECT_EQ(s.faults.lease_s, 1.0);
  EXPECT_EQ(s.faults.radar_hold_s, 2.0);

  const Scenario two = load(
      minimal_yaml(), {"faults.plan=[kill:3@20s, \"restart:3@40s\"]", "faults.radar_hold_s=0"});
  ASSERT_EQ(two.faults.plan.size(), 2U);
  EXPECT_EQ(two.faults.radar_hold_s, 0.0);

  // Replace, clear, append one item.
  const std::string file = with("faults:\n  plan: [kill:4@30s]\n");
  EXPECT_EQ(load(file, {"faults.plan=[kill:2@5]"}).faults.plan[0].text, "kill:2@5s");
  EXPECT_TRUE(load(file, {"faults.plan=[]"}).faults.plan.empty());
  const Scenario appended = load(file, {"faults.plan.1=kill:1@1s"});
  ASSERT_EQ(appended.faults.plan.size(), 2U);
  EXPECT_EQ(appended.faults.plan[0].text, "kill:1@1s");
  EXPECT_EQ(load(minimal_yaml(), {"faults.plan.0=kill:1@1s"}).faults.plan.size(), 1U);
}

TEST(ScenarioFaults, AFaultAtOrAfterTheEndIsAWarning) {
  const Scenario s = load(minimal_yaml() + yaml(R"(
time: {duration_s: 20}
faults: {plan: [kill:4@19.99s, kill:3@20s, kill:radar@25s]}
)"));
  ASSERT_EQ(s.faults.plan.size(), 3U);  // kept: not an error
  ASSERT_EQ(s.warnings.size(), 2U);
  EXPECT_EQ(s.warnings[0],
            "faults.plan: fault 'kill:3@20s' is at or after the end of the run (time.duration_s = "
            "20 s): it never happens");
  EXPECT_CONTAINS(s.warnings[1], "fault 'kill:radar@25s'");
  EXPECT_TRUE(load(minimal_yaml() + "faults: {plan: [kill:4@179.5s]}\n").warnings.empty());
}

// --- the faults: section: errors ---------------------------------------------------------------

TEST(ScenarioFaultErrors, BadItemOnItsOwnLine) {
  const ScenarioError e = load_error(with(R"(
faults:
  lease_s: 0.5
  plan:
    - kill:4@30s
    - kil:4@30s
)"));
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "faults.plan[1]");
  EXPECT_STREQ(e.what(),
               "test.yaml:7: faults.plan[1]: fault 'kil:4@30s': unknown action 'kil' (kill, stop, "
               "restart)");
}

TEST(ScenarioFaultErrors, BadItemOfAFlowListHasTheListsLine) {
  const ScenarioError e =
      load_error(with("faults:\n  lease_s: 0.5\n  plan: [kill:4@30s, \"stop:1@25s\"]\n"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "faults.plan[1]");
  EXPECT_CONTAINS(std::string(e.what()),
                  "test.yaml:5: faults.plan[1]: fault 'stop:1@25s': stop "
                  "needs a duration");
}

TEST(ScenarioFaultErrors, OrderRuleReportedAtTheItemThatBreaksIt) {
  // File order: the restart is item 2 (line 7), though it is the earliest fault.
  const ScenarioError e = load_error(with(R"(
faults:
  plan:
    - kill:3@20s
    - kill:2@30s
    - restart:2@10s
    - restart:3@40s
)"));
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "faults.plan[2]");
  EXPECT_STREQ(e.what(),
               "test.yaml:7: faults.plan[2]: fault 'restart:2@10s': agent 2 is not killed before "
               "10 s (a restart needs a kill:2 at an earlier time)");
  const ScenarioError twice =
      load_error(with("faults:\n  plan:\n    - kill:3@20s\n    - kill:3@30s\n"));
  EXPECT_EQ(twice.line(), 6);
  EXPECT_EQ(twice.key(), "faults.plan[1]");
  EXPECT_CONTAINS(std::string(twice.what()), "already killed at 20 s");
}

TEST(ScenarioFaultErrors, PlanMustBeAListOfText) {
  const ScenarioError number = load_error(with("faults:\n  plan: 5\n"));
  EXPECT_EQ(number.line(), 4);
  EXPECT_EQ(number.key(), "faults.plan");
  EXPECT_STREQ(number.what(),
               "test.yaml:4: faults.plan: expected a list of text items ([a, b] or \"- a\" lines), "
               "got '5'");
  const ScenarioError one_string = load_error(with("faults:\n  plan: kill:4@30s\n"));
  EXPECT_EQ(one_string.key(), "faults.plan");
  EXPECT_CONTAINS(std::string(one_string.what()), "expected a list of text items");
  const ScenarioError map = load_error(with("faults:\n  plan: {kill: 4}\n"));
  EXPECT_CONTAINS(std::string(map.what()), "got a map");
}

TEST(ScenarioFaultErrors, PlanItemsMustBeFaultStrings) {
  const ScenarioError number = load_error(with("faults:\n  plan: [3]\n"));
  EXPECT_EQ(number.line(), 4);
  EXPECT_EQ(number.key(), "faults.plan[0]");
  EXPECT_STREQ(
      number.what(),
      "test.yaml:4: faults.plan[0]: fault '3': expected ACTION:TARGET@TIME[s][+DURATION[s]], "
      "e.g. kill:4@30s or stop:1@25s+5s");
  const ScenarioError map =
      load_error(with("faults:\n  plan:\n    - kill:4@30s\n    - {kill: 4}\n"));
  EXPECT_EQ(map.line(), 6);
  EXPECT_EQ(map.key(), "faults.plan[1]");
  EXPECT_CONTAINS(std::string(map.what()), "faults.plan[1]: expected text, got a map");
  const ScenarioError list = load_error(with("faults:\n  plan: [[kill:4@30s]]\n"));
  EXPECT_CONTAINS(std::string(list.what()), "expected text, got a list of 1");
  const ScenarioError null = load_error(with("faults:\n  plan: [kill:4@30s, ~]\n"));
  EXPECT_EQ(null.key(), "faults.plan[1]");
  EXPECT_CONTAINS(std::string(null.what()), "expected text, got null");
}

TEST(ScenarioFaultErrors, UnknownKeySuggestsTheNearMiss) {
  const ScenarioError e = load_error(with("faults:\n  lease: 1\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "faults.lease");
  EXPECT_STREQ(e.what(),
               "test.yaml:4: faults.lease: unknown key 'lease'; did you mean 'lease_s'? Allowed "
               "keys in faults: lease_s, radar_hold_s, plan");
  EXPECT_CONTAINS(std::string(load_error(with("faults:\n  plans: []\n")).what()),
                  "did you mean 'plan'?");
  EXPECT_CONTAINS(std::string(load_error(with("fault:\n  plan: []\n")).what()),
                  "did you mean 'faults'?");
}

TEST(ScenarioFaultErrors, SectionMustBeAMapAndNumbersNumbers) {
  const ScenarioError e = load_error(with("faults: [kill:4@30s]\n"));
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "faults");
  EXPECT_CONTAINS(std::string(e.what()), "expected a map of keys");
  const ScenarioError lease = load_error(with("faults:\n  lease_s: half\n"));
  EXPECT_EQ(lease.line(), 4);
  EXPECT_CONTAINS(std::string(lease.what()), "expected a number s, got 'half'");
}

TEST(ScenarioFaultErrors, ABadOverrideIsNamed) {
  const ScenarioError e = load_error(minimal_yaml(), {"faults.plan=[kil:4@30s]"});
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.override_text(), "faults.plan=[kil:4@30s]");
  EXPECT_STREQ(e.what(),
               "test.yaml: --set faults.plan=[kil:4@30s]: faults.plan[0]: fault 'kil:4@30s': "
               "unknown action 'kil' (kill, stop, restart)");
  const ScenarioError order = load_error(minimal_yaml(), {"faults.plan=[restart:2@5s]"});
  EXPECT_EQ(order.override_text(), "faults.plan=[restart:2@5s]");
  EXPECT_EQ(order.key(), "faults.plan[0]");
  const ScenarioError lease = load_error(minimal_yaml(), {"faults.lease_s=0"});
  EXPECT_EQ(lease.override_text(), "faults.lease_s=0");
  EXPECT_CONTAINS(std::string(lease.what()), "(0.05, 60] s");
}

TEST(ScenarioFaultErrors, AnAppendedItemThatBreaksAnOrderRule) {
  // The file's plan is fine; the appended kill repeats it.
  const ScenarioError e =
      load_error(with("faults:\n  plan:\n    - kill:4@30s\n"), {"faults.plan.1=kill:4@40s"});
  EXPECT_EQ(e.override_text(), "faults.plan.1=kill:4@40s");
  EXPECT_EQ(e.key(), "faults.plan[1]");
  EXPECT_CONTAINS(std::string(e.what()), "agent 4 is already killed at 30 s");
}

}  // namespace
}  // namespace skein::scenario
