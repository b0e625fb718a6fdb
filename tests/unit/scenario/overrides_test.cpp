// --set KEY=VALUE overrides.
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::full_yaml;
using testing::load_error;
using testing::minimal_yaml;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_TRUE(contains((haystack), (needle))) << "in: " << (haystack)

Scenario load(const std::string& text, const std::vector<std::string>& overrides) {
  return load_scenario_text(text, "test.yaml", overrides);
}

TEST(ScenarioOverrides, ChangeAValueTheFileSets) {
  const Scenario s = load(full_yaml(), {"avoidance.recognition_range_m=150"});
  EXPECT_EQ(s.guidance.avoidance.recognition_range, 150.0);
  EXPECT_EQ(s.guidance.avoidance.gain_k, 0.4);  // the rest of the section is the file's
}

TEST(ScenarioOverrides, CreateASectionTheFileOmits) {
  const Scenario s = load(minimal_yaml(), {"avoidance.recognition_range_m=150"});
  EXPECT_EQ(s.guidance.avoidance.recognition_range, 150.0);
}

TEST(ScenarioOverrides, ValuesAreParsedAsYaml) {
  const Scenario s =
      load(full_yaml(), {"obstacles.0.position_m=[1, 2, 0]", "avoidance.split_enabled=true",
                         "avoidance.law=dg_boundary_layer", "avoidance.altitude_floor_m=null",
                         "description=hello world", "formation.heading_deg=-45"});
  EXPECT_EQ(s.obstacles[0].p0_W, Eigen::Vector3d(1, 2, 0));
  EXPECT_EQ(s.obstacles[0].safety_radius, 35.0);  // the file's
  EXPECT_TRUE(s.guidance.avoidance.split_enabled);
  EXPECT_EQ(s.guidance.avoidance.law, guidance::AvoidanceLaw::kDgBoundaryLayer);
  EXPECT_EQ(s.guidance.avoidance.altitude_floor, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.description, "hello world");
  EXPECT_EQ(s.formation.heading, -45.0 * guidance::kDegToRad);
}

TEST(ScenarioOverrides, TheLastOverrideOfAKeyWins) {
  const Scenario s = load(minimal_yaml(), {"time.dt_s=0.05", "time.dt_s=0.02"});
  EXPECT_EQ(s.dt, 0.02);
}

TEST(ScenarioOverrides, AppliedBeforeValidation) {
  // The file's dt is out of range; the override repairs it before anything is checked.
  const Scenario s = load(minimal_yaml() + "time:\n  dt_s: 0.5\n", {"time.dt_s=0.01"});
  EXPECT_EQ(s.dt, 0.01);
}

TEST(ScenarioOverrides, IndexOnePastTheEndAppendsAnElement) {
  const Scenario s =
      load(full_yaml(), {"obstacles.2.position_m=[2000, 5, 0]", "obstacles.2.safety_radius_m=20"});
  ASSERT_EQ(s.obstacles.size(), 3U);
  EXPECT_EQ(s.obstacles[2].id, 3U);
  EXPECT_EQ(s.obstacles[2].p0_W, Eigen::Vector3d(2000, 5, 0));
  EXPECT_EQ(s.obstacles[2].safety_radius, 20.0);
  EXPECT_EQ(s.obstacles[2].v_W, Eigen::Vector3d::Zero());  // default
}

TEST(ScenarioOverrides, CreateAListTheFileOmits) {
  const Scenario s = load(minimal_yaml(), {"obstacles.0.position_m=[800, 10, 0]"});
  ASSERT_EQ(s.obstacles.size(), 1U);
  EXPECT_EQ(s.obstacles[0].p0_W, Eigen::Vector3d(800, 10, 0));
}

TEST(ScenarioOverrides, ReplaceAWholeList) {
  EXPECT_TRUE(load(full_yaml(), {"obstacles=[]"}).obstacles.empty());
  const Scenario s = load(full_yaml(), {"obstacles=[{position_m: [5, 6, 7]}]"});
  ASSERT_EQ(s.obstacles.size(), 1U);
  EXPECT_EQ(s.obstacles[0].p0_W, Eigen::Vector3d(5, 6, 7));
}

TEST(ScenarioOverrides, PerAgentVehicleKey) {
  const Scenario s = load(full_yaml(), {"agents.1.vehicle.v_max_mps=23"});
  // agents[1] of the file is agent 2.
  EXPECT_EQ(s.agents[1].limits.v_max, 23.0);
  EXPECT_EQ(s.agents[1].limits.gamma_max, 10.0 * guidance::kDegToRad);  // the file's override
  EXPECT_EQ(s.agents[2].limits.v_max, 26.0);
}

TEST(ScenarioOverrides, TheOverrideAppearsInTheHash) {
  const Scenario a = load(full_yaml(), {});
  const Scenario b = load(full_yaml(), {"radar.seed=7"});
  EXPECT_NE(scenario_hash(a), scenario_hash(b));
  const Scenario c = load(full_yaml(), {"radar.seed=18446744073709551615"});
  EXPECT_EQ(scenario_hash(a), scenario_hash(c));  // same value as the file's
}

// --- errors ------------------------------------------------------------------------------------

TEST(ScenarioOverrideErrors, BadValueNamesTheOverride) {
  const ScenarioError e = load_error(full_yaml(), {"avoidance.gain_k_per_s=abc"});
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.override_text(), "avoidance.gain_k_per_s=abc");
  EXPECT_EQ(e.key(), "avoidance.gain_k_per_s");
  EXPECT_STREQ(e.what(),
               "test.yaml: --set avoidance.gain_k_per_s=abc: avoidance.gain_k_per_s: expected a "
               "number 1/s, got 'abc'");
}

TEST(ScenarioOverrideErrors, OutOfRangeNamesTheOverride) {
  const ScenarioError e = load_error(minimal_yaml(), {"time.dt_s=1"});
  EXPECT_EQ(e.override_text(), "time.dt_s=1");
  EXPECT_CONTAINS(std::string(e.what()), "[1e-04, 0.1]");
}

TEST(ScenarioOverrideErrors, UnknownKeyNamesTheOverride) {
  const ScenarioError e = load_error(full_yaml(), {"avoidance.gain_k_pr_s=0.3"});
  EXPECT_EQ(e.override_text(), "avoidance.gain_k_pr_s=0.3");
  EXPECT_CONTAINS(std::string(e.what()),
                  "test.yaml: --set avoidance.gain_k_pr_s=0.3: avoidance.gain_k_pr_s: unknown "
                  "key 'gain_k_pr_s'; did you mean 'gain_k_per_s'?");
}

TEST(ScenarioOverrideErrors, UnknownSectionNamesTheOverride) {
  const ScenarioError e = load_error(minimal_yaml(), {"avoidence.gain_k_per_s=0.3"});
  EXPECT_EQ(e.override_text(), "avoidence.gain_k_per_s=0.3");
  EXPECT_EQ(e.key(), "avoidence");
  EXPECT_CONTAINS(std::string(e.what()), "did you mean 'avoidance'?");
}

TEST(ScenarioOverrideErrors, IndexPastTheEnd) {
  const ScenarioError e = load_error(full_yaml(), {"obstacles.3.position_m=[1, 2, 0]"});
  EXPECT_EQ(e.override_text(), "obstacles.3.position_m=[1, 2, 0]");
  EXPECT_EQ(e.key(), "obstacles[3]");
  EXPECT_CONTAINS(std::string(e.what()), "past the end: the list has 2 elements");
  const ScenarioError fresh = load_error(minimal_yaml(), {"obstacles.1.position_m=[1, 2, 0]"});
  EXPECT_CONTAINS(std::string(fresh.what()), "past the end");
}

TEST(ScenarioOverrideErrors, ListNeedsAnIndex) {
  const ScenarioError e = load_error(full_yaml(), {"obstacles.first.position_m=[1, 2, 0]"});
  EXPECT_CONTAINS(std::string(e.what()),
                  "obstacles is a list: address an element by its 0-based index");
}

TEST(ScenarioOverrideErrors, CannotDescendIntoAValue) {
  const ScenarioError e = load_error(full_yaml(), {"time.dt_s.value=0.01"});
  EXPECT_EQ(e.key(), "time.dt_s");
  EXPECT_CONTAINS(std::string(e.what()), "time.dt_s is a value, not a section");
}

TEST(ScenarioOverrides, OneComponentOfAVector) {
  const Scenario s = load(full_yaml(), {"goal.position_m.1=-5"});
  EXPECT_EQ(s.goal_W, Eigen::Vector3d(2500, -5, 120));
  // Appending a fourth component breaks the vector; the message names the override.
  const ScenarioError e = load_error(full_yaml(), {"goal.position_m.3=1"});
  EXPECT_EQ(e.key(), "goal.position_m");
  EXPECT_CONTAINS(std::string(e.what()), "got a list of 4 (with --set goal.position_m.3=1)");
}

TEST(ScenarioOverrideErrors, MalformedOverrides) {
  EXPECT_CONTAINS(std::string(load_error(minimal_yaml(), {"time.dt_s"}).what()),
                  "test.yaml: --set time.dt_s: expected KEY=VALUE");
  EXPECT_CONTAINS(std::string(load_error(minimal_yaml(), {"time..dt_s=1"}).what()),
                  "empty key component");
  EXPECT_CONTAINS(std::string(load_error(minimal_yaml(), {"=1"}).what()), "empty key component");
  const ScenarioError yaml = load_error(minimal_yaml(), {"goal.position_m=[1, 2"});
  EXPECT_EQ(yaml.override_text(), "goal.position_m=[1, 2");
  EXPECT_CONTAINS(std::string(yaml.what()), "the value is not valid YAML");
}

TEST(ScenarioOverrideErrors, CrossKeyCheckAtTheFilesLineNamesTheOverride) {
  const ScenarioError e =
      load_error(minimal_yaml() + "vehicle:\n  v_cruise_mps: 20\n", {"vehicle.v_min_mps=22"});
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "vehicle");
  EXPECT_CONTAINS(std::string(e.what()),
                  "test.yaml:3: vehicle: speeds must satisfy v_min_mps <= v_cruise_mps <= "
                  "v_max_mps, got 22, 20, 25 (with --set vehicle.v_min_mps=22)");
}

TEST(ScenarioOverrideErrors, CrossKeyCheckInASectionTheOverrideCreated) {
  const ScenarioError e = load_error(minimal_yaml(), {"vehicle.v_min_mps=22"});
  EXPECT_EQ(e.override_text(), "vehicle.v_min_mps=22");
  EXPECT_EQ(e.key(), "vehicle");
}

TEST(ScenarioOverrideErrors, AgentIdSetByOverride) {
  const ScenarioError e = load_error(full_yaml(), {"agents.1.id=4"});
  EXPECT_EQ(e.override_text(), "agents.1.id=4");
  EXPECT_EQ(e.key(), "agents[1].id");
  EXPECT_CONTAINS(std::string(e.what()), "duplicate agent id 4");
}

TEST(ScenarioOverrideErrors, ErrorsElsewhereKeepTheirLine) {
  const ScenarioError e =
      load_error(minimal_yaml() + "time:\n  dt_s: 0.5\n", {"avoidance.gain_k_per_s=0.3"});
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.override_text(), "");
}

}  // namespace
}  // namespace skein::scenario
