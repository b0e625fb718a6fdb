// The loader's bounds (docs/scenario-reference.md, "Bounds"): every physical quantity and the
// tick count, each violation named with its line, key, bound and value; and the problems a
// mutation run of scenario files found on main (issue 15, item 5).
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::load_error;
using testing::minimal_yaml;
using testing::yaml;

// minimal_yaml() is two lines: a section given here starts on line 3.
std::string bounded_file(const char* text) { return minimal_yaml() + yaml(text); }

void expect_names(const ScenarioError& e, int line, const std::string& key,
                  const std::vector<std::string>& parts) {
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.key(), key) << e.what();
  for (const std::string& p : parts) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " not in: " << e.what();
  }
}

// Given a step of 1e-7 s (main: a run of 1.8e9 ticks, std::bad_alloc) or 1e-300 s (main: the
// tick count overflowed and the run flew one tick), when loaded, then time.dt_s is refused.
TEST(ScenarioBounds, TinyStepsAreRefused) {
  expect_names(load_error(bounded_file("time:\n  dt_s: 1e-7\n")), 4, "time.dt_s",
               {"value 1e-07 is out of range: must be [1e-04, 0.1] s"});
  expect_names(load_error(bounded_file("time:\n  dt_s: 1e-300\n")), 4, "time.dt_s",
               {"1e-300", "[1e-04, 0.1]"});
  const ScenarioError e = load_error(minimal_yaml(), {"time.dt_s=1e-7"});
  EXPECT_EQ(e.override_text(), "time.dt_s=1e-7");
}

TEST(ScenarioBounds, TheTickCountIsBounded) {
  expect_names(load_error(bounded_file("time:\n  dt_s: 0.001\n  duration_s: 36000\n")), 5,
               "time.duration_s",
               {"duration_s / dt_s = 36000 / ", "is 36000000 ticks", "more than the 10000000"});
  // 256 agents for 3.6e6 ticks: 9.2e8 rows of a run record.
  expect_names(load_error(bounded_file("time:\n  duration_s: 36000\nformation:\n  count: 256\n")),
               4, "time.duration_s", {"256 agents", "50000000 agent-ticks"});
}

TEST(ScenarioBounds, ALongFlightWithinTheBoundsLoads) {
  const Scenario s = load_scenario_text(
      bounded_file("time:\n  duration_s: 36000\nformation:\n  count: 1\n"), "long.yaml");
  EXPECT_EQ(last_tick(s), 3'600'000U);
}

// Given an obstacle at x = 1e300 (main: accepted as finite; gnuplot then failed and the run
// folder was lost), then the coordinate is refused with its index.
TEST(ScenarioBounds, FarCoordinatesAreRefused) {
  expect_names(load_error(bounded_file("obstacles:\n  - position_m: [1e300, 0, 0]\n")), 4,
               "obstacles[0].position_m[0]",
               {"value 1e+300 is out of range: must be in [-1e+06, 1e+06] m"});
  expect_names(load_error(bounded_file("goal:\n  position_m: [0, -2e6, 0]\n")), 4,
               "goal.position_m[1]", {"[-1e+06, 1e+06] m"});
  expect_names(load_error(bounded_file("formation:\n  leader_start_m: [0, 0, 1.5e6]\n")), 4,
               "formation.leader_start_m[2]", {"value 1500000 is out of range"});
  const ScenarioError e = load_error(minimal_yaml(), {"obstacles.0.position_m=[1e300, 0, 0]"});
  EXPECT_EQ(e.override_text(), "obstacles.0.position_m=[1e300, 0, 0]");
  EXPECT_EQ(e.key(), "obstacles[0].position_m[0]");
}

TEST(ScenarioBounds, SpeedsRatesAndLengthsAreBounded) {
  expect_names(load_error(bounded_file("obstacles:\n  - velocity_mps: [0, 1e4, 0]\n")), 4,
               "obstacles[0].velocity_mps[1]", {"[-1000, 1000] m/s"});
  expect_names(load_error(bounded_file("vehicle:\n  v_max_mps: 1e9\n")), 4, "vehicle.v_max_mps",
               {"(0, 1000] m/s"});
  expect_names(load_error(bounded_file("vehicle:\n  omega_max_radps: 1e3\n")), 4,
               "vehicle.omega_max_radps", {"(0, 100] rad/s"});
  expect_names(load_error(bounded_file("obstacles:\n  - safety_radius_m: 1e200\n")), 4,
               "obstacles[0].safety_radius_m", {"(0, 1e+05] m"});
  expect_names(load_error(bounded_file("avoidance:\n  recognition_range_m: 1e7\n")), 4,
               "avoidance.recognition_range_m", {"(0, 1e+06] m"});
  expect_names(load_error(bounded_file("avoidance:\n  altitude_floor_m: -1e300\n")), 4,
               "avoidance.altitude_floor_m", {"[-1e+06, 1e+06] m or null"});
}

std::string obstacles_file(std::size_t n) {
  std::string text = minimal_yaml() + "obstacles:\n";
  for (std::size_t i = 0; i < n; ++i) {
    text += "  - position_m: [" + std::to_string(i) + ", 90000, 0]\n    safety_radius_m: 5\n";
  }
  return text;
}

// 10,000 obstacles, 20,000 keys: loads (main took over a second for this, quadratically longer
// for more); one more obstacle is refused.
TEST(ScenarioBounds, TheMostObstaclesLoadAndOneMoreIsRefused) {
  const Scenario s = load_scenario_text(obstacles_file(kMaxObstacles), "many.yaml");
  ASSERT_EQ(s.obstacles.size(), static_cast<std::size_t>(kMaxObstacles));
  EXPECT_EQ(s.obstacles.back().id, static_cast<guidance::ObstacleId>(kMaxObstacles));
  EXPECT_DOUBLE_EQ(s.obstacles.back().p0_W.x(), kMaxObstacles - 1.0);
  expect_names(load_error(obstacles_file(kMaxObstacles + 1)), 3, "obstacles",
               {"at most 10000 obstacles, got 10001"});
}

// Given a key twice in the file and a --set of the same key (main: blamed on the --set, the
// file's line dropped), then the error names the file's line.
TEST(ScenarioBounds, ADuplicateKeyOfTheFileIsTheFilesFault) {
  const std::string text = bounded_file("time:\n  dt_s: 0.01\n  dt_s: 0.02\n");
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"time.dt_s=0.05"}, std::vector<std::string>{"time=null"},
        std::vector<std::string>{"avoidance.gain_k_per_s=0.3"}}) {
    const ScenarioError e = load_error(text, sets);
    EXPECT_EQ(e.override_text(), "") << e.what();
    expect_names(e, 5, "time.dt_s",
                 {"test.yaml:5: time.dt_s: duplicate key (first given at line 4)"});
  }
  const ScenarioError nested =
      load_error(bounded_file("obstacles:\n  - position_m: [1, 0, 0]\n    position_m: [2, 0, 0]\n"),
                 {"obstacles.0.position_m=[3, 0, 0]"});
  expect_names(nested, 5, "obstacles[0].position_m", {"first given at line 4"});
}

// Given a document that starts with a stray ',' (yaml-cpp 0.7's LoadAll never returned on it,
// allocating gigabytes: found by fuzz_scenario_loader), then it is a syntax error at its line.
TEST(ScenarioBounds, AStrayCommaIsASyntaxErrorNotAHang) {
  const ScenarioError e = load_error(", x\nschema_version: 1\nname: comma\n");
  EXPECT_EQ(e.line(), 1) << e.what();
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  EXPECT_EQ(load_error("# a comment\n,\n").line(), 2);
}

}  // namespace
}  // namespace skein::scenario
