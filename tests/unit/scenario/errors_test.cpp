// Every kind of error the loader reports, with its file, line and key.
#include <cctype>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::load_error;
using testing::minimal_yaml;
using testing::yaml;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_TRUE(contains((haystack), (needle))) << "in: " << (haystack)

// A file with a section after the two required lines: the section starts on line 3.
std::string with(const char* text) { return minimal_yaml() + yaml(text); }

TEST(ScenarioErrorFormat, WhatReadsFileLineKeyMessage) {
  const ScenarioError e("a.yaml", 7, "time.dt_s", "bad");
  EXPECT_STREQ(e.what(), "a.yaml:7: time.dt_s: bad");
  EXPECT_EQ(e.file(), "a.yaml");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "time.dt_s");
  EXPECT_EQ(e.override_text(), "");
  EXPECT_STREQ(ScenarioError("a.yaml", 0, "", "gone").what(), "a.yaml: gone");
  const ScenarioError o("a.yaml", std::string("time.dt_s=x"), "time.dt_s", "bad");
  EXPECT_STREQ(o.what(), "a.yaml: --set time.dt_s=x: time.dt_s: bad");
  EXPECT_EQ(o.line(), 0);
  EXPECT_EQ(o.override_text(), "time.dt_s=x");
}

// --- the file itself ---------------------------------------------------------------------------

class ScenarioFileErrors : public testing::TempDirTest {};

TEST_F(ScenarioFileErrors, MissingFile) {
  const std::string path = (dir_ / "nope.yaml").string();
  const ScenarioError e = testing::error_of([&] { load_scenario(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 0);
  EXPECT_CONTAINS(std::string(e.what()), path + ": cannot open the scenario file: ");
  EXPECT_CONTAINS(std::string(e.what()), "No such file");
}

TEST_F(ScenarioFileErrors, DirectoryInsteadOfFile) {
  const ScenarioError e = testing::error_of([&] { load_scenario(dir_.string()); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_CONTAINS(std::string(e.what()), "is a directory");
}

TEST_F(ScenarioFileErrors, EmptyFileOnDisk) {
  const std::filesystem::path p = write_file("empty.yaml", "");
  const ScenarioError e = testing::error_of([&] { load_scenario(p.string()); });
  EXPECT_EQ(e.file(), p.string());
  EXPECT_EQ(e.line(), 0);
  EXPECT_CONTAINS(std::string(e.what()), "the file is empty");
}

TEST_F(ScenarioFileErrors, SyntaxErrorInAFileHasItsLine) {
  const std::filesystem::path p =
      write_file("bad.yaml", "schema_version: 1\nname: x\ntime:\n  dt_s: 0.01\n   bad: 1\n");
  const ScenarioError e = testing::error_of([&] { load_scenario(p.string()); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_CONTAINS(std::string(e.what()), p.string() + ":5: YAML syntax error: ");
}

TEST(ScenarioErrors, OnlyCommentsIsEmpty) {
  const ScenarioError e = load_error("# nothing here\n\n");
  EXPECT_EQ(e.line(), 0);
  EXPECT_CONTAINS(std::string(e.what()), "empty");
}

TEST(ScenarioErrors, UnclosedFlowList) {
  const ScenarioError e = load_error(with("goal:\n  position_m: [1, 2, 3\nsafety: {}\n"));
  EXPECT_GE(e.line(), 4);  // yaml-cpp reports where it gave up looking for the ']'
  EXPECT_EQ(e.key(), "");
  EXPECT_CONTAINS(std::string(e.what()), "YAML syntax error");
}

TEST(ScenarioErrors, MoreThanOneDocument) {
  const ScenarioError e = load_error(minimal_yaml() + "---\nname: second\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "more than one YAML document");
}

TEST(ScenarioErrors, TopLevelMustBeAMap) {
  const ScenarioError e = load_error("- schema_version: 1\n- name: x\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_CONTAINS(std::string(e.what()), "map of sections");
}

// --- required keys -----------------------------------------------------------------------------

TEST(ScenarioErrors, SchemaVersionRequired) {
  const ScenarioError e = load_error("name: x\n");
  EXPECT_EQ(e.key(), "schema_version");
  EXPECT_EQ(e.line(), 0);
  EXPECT_CONTAINS(std::string(e.what()), "required key missing");
}

TEST(ScenarioErrors, SchemaVersionMustBeOne) {
  const ScenarioError e = load_error("name: x\nschema_version: 2\nfuture_section: {}\n");
  EXPECT_EQ(e.key(), "schema_version");
  EXPECT_EQ(e.line(), 2);
  EXPECT_CONTAINS(std::string(e.what()),
                  "test.yaml:2: schema_version: unsupported schema version 2: this build reads "
                  "schema_version 1");
}

TEST(ScenarioErrors, NameRequiredAndRestricted) {
  EXPECT_EQ(load_error("schema_version: 1\n").key(), "name");
  const ScenarioError e = load_error("schema_version: 1\nname: paper split\n");
  EXPECT_EQ(e.key(), "name");
  EXPECT_EQ(e.line(), 2);
  EXPECT_CONTAINS(std::string(e.what()), "not a valid name");
  EXPECT_EQ(load_error("schema_version: 1\nname: \"\"\n").line(), 2);
  EXPECT_EQ(load_error("schema_version: 1\nname:\n").line(), 2);
}

// --- unknown keys ------------------------------------------------------------------------------

TEST(ScenarioErrors, UnknownKeyInASectionSuggestsTheNearMiss) {
  const ScenarioError e = load_error(with(R"(
avoidance:
  guidance_margin: 0.1
  gain_k_pr_s: 0.3
)"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "avoidance.gain_k_pr_s");
  const std::string what = e.what();
  EXPECT_CONTAINS(what, "test.yaml:5: avoidance.gain_k_pr_s: unknown key 'gain_k_pr_s'");
  EXPECT_CONTAINS(what, "did you mean 'gain_k_per_s'?");
  EXPECT_CONTAINS(what,
                  "Allowed keys in avoidance: guidance_margin, recognition_range_m, "
                  "exit_margin, gain_k_per_s,");
  EXPECT_CONTAINS(what, "altitude_floor_m");
}

TEST(ScenarioErrors, UnknownKeyWithoutTheUnitSuffix) {
  const ScenarioError e = load_error(with("time:\n  dt: 0.01\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "did you mean 'dt_s'?");
}

TEST(ScenarioErrors, UnknownTopLevelSection) {
  const ScenarioError e = load_error(with("avoidence:\n  gain_k_per_s: 0.3\n"));
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "avoidence");
  EXPECT_CONTAINS(std::string(e.what()), "did you mean 'avoidance'?");
  EXPECT_CONTAINS(std::string(e.what()), "Allowed keys: schema_version, name, description, time");
}

TEST(ScenarioErrors, UnknownKeyFarFromAnyAllowedOneHasNoSuggestion) {
  const ScenarioError e = load_error(with("colour: red\n"));
  EXPECT_EQ(e.line(), 3);
  EXPECT_FALSE(contains(e.what(), "did you mean")) << e.what();
}

TEST(ScenarioErrors, UnknownKeyInAListElement) {
  const ScenarioError e = load_error(with(R"(
obstacles:
  - position_m: [800, 0, 0]
  - position_m: [900, 0, 0]
    radius: 40
)"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "obstacles[1].radius");
}

TEST(ScenarioErrors, UnknownKeyInAnAgentsVehicleOverride) {
  const ScenarioError e = load_error(with(R"(
agents:
  - id: 2
    vehicle:
      v_max: 23
)"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "agents[0].vehicle.v_max");
  EXPECT_CONTAINS(std::string(e.what()), "did you mean 'v_max_mps'?");
}

TEST(ScenarioErrors, DuplicateKey) {
  const ScenarioError e = load_error(with("time:\n  dt_s: 0.01\n  dt_s: 0.02\n"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "time.dt_s");
  EXPECT_CONTAINS(std::string(e.what()), "duplicate key (first given at line 4)");
}

// --- wrong types -------------------------------------------------------------------------------

TEST(ScenarioErrors, StringWhereANumberIsExpected) {
  const ScenarioError e = load_error(with("time:\n  dt_s: fast\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "time.dt_s");
  EXPECT_CONTAINS(std::string(e.what()), "test.yaml:4: time.dt_s: expected a number s, got 'fast'");
}

TEST(ScenarioErrors, QuotedNumberIsAString) {
  const ScenarioError e = load_error(with("vehicle:\n  v_cruise_mps: \"20\"\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "the quoted string \"20\"");
}

TEST(ScenarioErrors, MapWhereAScalarIsExpected) {
  const ScenarioError e = load_error(with("time:\n  duration_s: {value: 90}\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "got a map");
}

TEST(ScenarioErrors, NullWhereANumberIsExpected) {
  const ScenarioError e = load_error(with("time:\n  duration_s:\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "got null");
}

TEST(ScenarioErrors, VectorOfTheWrongLength) {
  const ScenarioError e =
      load_error(with("goal:\n  arrival_radius_m: 50\n  position_m: [3000, 0]\n"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "goal.position_m");
  EXPECT_CONTAINS(std::string(e.what()),
                  "expected a list of 3 numbers [x, y, z] m, got a list of 2");
}

TEST(ScenarioErrors, VectorElementOfTheWrongTypeOnItsOwnLine) {
  const ScenarioError e = load_error(with(R"(
formation:
  leader_start_m:
    - 0
    - zero
    - 0
)"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "formation.leader_start_m[1]");
}

TEST(ScenarioErrors, ScalarWhereAVectorIsExpected) {
  const ScenarioError e = load_error(with("obstacles:\n  - position_m: 800\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "obstacles[0].position_m");
}

TEST(ScenarioErrors, SectionThatIsNotAMap) {
  const ScenarioError e = load_error(with("radar: 5\n"));
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "radar");
  EXPECT_CONTAINS(std::string(e.what()), "expected a map of keys, got '5'");
}

TEST(ScenarioErrors, MapWhereAListIsExpected) {
  const ScenarioError e = load_error(with("obstacles:\n  position_m: [800, 0, 0]\n"));
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "obstacles");
  EXPECT_CONTAINS(std::string(e.what()), "expected a list");
}

TEST(ScenarioErrors, ListElementThatIsNotAMap) {
  const ScenarioError e = load_error(with("obstacles:\n  - [800, 0, 0]\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "obstacles[0]");
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  const ScenarioError nan = load_error(with("vehicle:\n  tau_v_s: .nan\n"));
  EXPECT_EQ(nan.line(), 4);
  EXPECT_CONTAINS(std::string(nan.what()), "expected a finite number, got .nan");
  const ScenarioError inf = load_error(with("obstacles:\n  - position_m: [0, .inf, 0]\n"));
  EXPECT_EQ(inf.line(), 4);
  EXPECT_EQ(inf.key(), "obstacles[0].position_m[1]");
  // altitude_floor_m documents null and -.inf, not +.inf.
  const ScenarioError floor = load_error(with("avoidance:\n  altitude_floor_m: .inf\n"));
  EXPECT_EQ(floor.line(), 4);
  EXPECT_CONTAINS(std::string(floor.what()), "finite number or null");
  // Words from_chars would take are not YAML numbers.
  EXPECT_EQ(load_error(with("time:\n  dt_s: inf\n")).line(), 4);
  EXPECT_EQ(load_error(with("time:\n  dt_s: nan\n")).line(), 4);
}

TEST(ScenarioErrors, BooleansAreTrueOrFalse) {
  const ScenarioError e = load_error(with("time:\n  stop_when_arrived: yes\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "expected true or false, got 'yes'");
}

TEST(ScenarioErrors, IntegersHaveNoFraction) {
  const ScenarioError e = load_error(with("formation:\n  count: 2.5\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_CONTAINS(std::string(e.what()), "expected an integer, got '2.5'");
  EXPECT_EQ(load_error(with("radar:\n  seed: -1\n")).line(), 4);
}

TEST(ScenarioErrors, UnknownChoiceSuggestsTheNearMiss) {
  const ScenarioError e = load_error(with("avoidance:\n  law: dg_boundary\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "avoidance.law");
  EXPECT_CONTAINS(std::string(e.what()),
                  "expected one of dg_boundary_layer | heading_hold, got 'dg_boundary'; did you "
                  "mean 'dg_boundary_layer'?");
  EXPECT_EQ(load_error(with("formation:\n  shape: V\n")).line(), 4);
}

// --- ranges ------------------------------------------------------------------------------------

struct RangeCase {
  const char* file_text;
  int line;
  const char* key;
  const char* range;
};

void PrintTo(const RangeCase& c, std::ostream* os) { *os << c.key << " in " << c.file_text; }

// "time_dt_s_0" for the first case of time.dt_s.
std::string case_name(const ::testing::TestParamInfo<RangeCase>& info) {
  std::string name = info.param.key;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name + "_" + std::to_string(info.index);
}

class ScenarioRangeErrors : public ::testing::TestWithParam<RangeCase> {};

TEST_P(ScenarioRangeErrors, SayTheRange) {
  const RangeCase& c = GetParam();
  const ScenarioError e = load_error(with(c.file_text));
  EXPECT_EQ(e.line(), c.line);
  EXPECT_EQ(e.key(), c.key);
  EXPECT_CONTAINS(std::string(e.what()), c.range);
}

INSTANTIATE_TEST_SUITE_P(
    Keys, ScenarioRangeErrors,
    ::testing::Values(
        RangeCase{"time:\n  dt_s: 0.2\n", 4, "time.dt_s",
                  "value 0.2 is out of range: must be [1e-04, 0.1] s"},
        RangeCase{"time:\n  dt_s: 0\n", 4, "time.dt_s", "[1e-04, 0.1]"},
        RangeCase{"time:\n  duration_s: 36001\n", 4, "time.duration_s", "(0, 36000] s"},
        RangeCase{"vehicle:\n  tau_psi_s: -0.5\n", 4, "vehicle.tau_psi_s", "must be (0, 1000] s"},
        RangeCase{"vehicle:\n  gamma_max_deg: 90\n", 4, "vehicle.gamma_max_deg", "(0, 90) deg"},
        RangeCase{"formation:\n  count: 257\n", 4, "formation.count", "must be in 1..256"},
        RangeCase{"formation:\n  count: 0\n", 4, "formation.count", "1..256"},
        RangeCase{"formation:\n  half_angle_deg: 0\n", 4, "formation.half_angle_deg", "(0, 90)"},
        RangeCase{"formation:\n  spacing_m: 0\n", 4, "formation.spacing_m", "(0, 1e+05] m"},
        RangeCase{"goal:\n  arrival_radius_m: 0\n", 4, "goal.arrival_radius_m", "(0, 1e+05] m"},
        RangeCase{"obstacles:\n  - safety_radius_m: -1\n", 4, "obstacles[0].safety_radius_m",
                  "(0, 1e+05] m"},
        RangeCase{"avoidance:\n  exit_margin: 0.9\n", 4, "avoidance.exit_margin", "[1, 1000]"},
        RangeCase{"avoidance:\n  guidance_margin: 1.5\n", 4, "avoidance.guidance_margin", "[0, 1]"},
        RangeCase{"avoidance:\n  dwell_s: -1\n", 4, "avoidance.dwell_s", "[0, 36000] s"},
        RangeCase{"formation_keeping:\n  k_h_per_s: 0\n", 4, "formation_keeping.k_h_per_s",
                  "(0, 1000] 1/s"},
        RangeCase{"radar:\n  dropout_probability: 1\n", 4, "radar.dropout_probability", "[0, 1)"},
        RangeCase{"safety:\n  min_inter_agent_m: -1\n", 4, "safety.min_inter_agent_m",
                  "[0, 1e+05] m"},
        RangeCase{"separation:\n  radius_m: 0\n", 4, "separation.radius_m", "(0, 1e+05] m"},
        RangeCase{"separation:\n  horizon_s: 0\n", 4, "separation.horizon_s", "(0, 600] s"},
        RangeCase{"separation:\n  tie_band_rad: -0.1\n", 4, "separation.tie_band_rad", "rad"},
        RangeCase{"faults:\n  lease_s: 0.05\n", 4, "faults.lease_s", "(0.05, 60] s"},
        RangeCase{"faults:\n  lease_s: 61\n", 4, "faults.lease_s", "(0.05, 60] s"},
        RangeCase{"faults:\n  radar_hold_s: -1\n", 4, "faults.radar_hold_s", "[0, 600] s"},
        RangeCase{"faults:\n  radar_hold_s: 600.5\n", 4, "faults.radar_hold_s", "[0, 600] s"}),
    case_name);

// --- cross-key checks --------------------------------------------------------------------------

TEST(ScenarioErrors, SpeedsOutOfOrder) {
  const ScenarioError e = load_error(with("vehicle:\n  v_min_mps: 21\n"));
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "vehicle");
  EXPECT_CONTAINS(std::string(e.what()),
                  "speeds must satisfy v_min_mps <= v_cruise_mps <= v_max_mps, got 21, 20, 25");
}

TEST(ScenarioErrors, PerAgentSpeedsOutOfOrder) {
  const ScenarioError e = load_error(with(R"(
agents:
  - id: 3
    vehicle: {v_max_mps: 19}
)"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "agents[0].vehicle");
}

TEST(ScenarioErrors, DuplicateAgentIds) {
  const ScenarioError e = load_error(with(R"(
agents:
  - id: 2
    slot_m: [-20, 20, 0]
  - id: 2
)"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "agents[1].id");
  EXPECT_CONTAINS(std::string(e.what()), "duplicate agent id 2 (also in agents[0])");
}

TEST(ScenarioErrors, AgentIdOutOfRange) {
  const ScenarioError e = load_error(with("formation: {count: 3}\nagents:\n  - id: 4\n"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "agents[0].id");
  EXPECT_CONTAINS(std::string(e.what()), "agent id 4 is out of range: must be in 1..3");
  EXPECT_EQ(load_error(with("agents:\n  - id: 0\n")).line(), 4);
}

TEST(ScenarioErrors, AgentWithoutId) {
  const ScenarioError e = load_error(with("agents:\n  - slot_m: [0, 0, 0]\n"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "agents[0]");
  EXPECT_CONTAINS(std::string(e.what()), "id is required");
}

TEST(ScenarioErrors, CustomShapeWithoutAgents) {
  const ScenarioError e = load_error(with("formation:\n  count: 3\n  shape: custom\n"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "formation.shape");
  EXPECT_CONTAINS(std::string(e.what()), "shape custom needs an agents: list");
}

TEST(ScenarioErrors, CustomShapeAgentWithoutSlot) {
  const ScenarioError e = load_error(with(R"(
formation: {shape: custom}
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2}
)"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "agents[1]");
  EXPECT_CONTAINS(std::string(e.what()), "slot_m is required");
}

TEST(ScenarioErrors, CustomShapeCountMustMatch) {
  const ScenarioError e = load_error(with(R"(
formation:
  shape: custom
  count: 3
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2, slot_m: [-20, 20, 0]}
)"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "formation.count");
  EXPECT_CONTAINS(std::string(e.what()), "count 3 does not match the 2 entries of agents:");
}

TEST(ScenarioErrors, CustomShapeIdsMustBeOneToN) {
  const ScenarioError e = load_error(with(R"(
formation: {shape: custom}
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 3, slot_m: [-20, 20, 0]}
)"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "agents[1].id");
  EXPECT_CONTAINS(std::string(e.what()), "must be in 1..2 (the number of agents: entries)");
}

TEST(ScenarioErrors, TheFirstErrorInReadingOrderIsReported) {
  // Nothing half-read comes back: one exception, for the first problem.
  const ScenarioError e = load_error(with("time:\n  dt_s: -1\nvehicle:\n  tau_v_s: -1\n"));
  EXPECT_EQ(e.key(), "time.dt_s");
}

}  // namespace
}  // namespace skein::scenario
