// Loading valid files: defaults, units, resolved agents, conversions, warnings.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/guidance/params.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::full_yaml;
using testing::minimal_yaml;
using testing::yaml;

constexpr double kDeg = guidance::kDegToRad;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(ScenarioLoad, MinimalFileGivesTheStructDefaults) {
  const Scenario s = load_scenario_text(minimal_yaml(), "minimal.yaml");
  const Scenario d;  // the struct defaults
  EXPECT_EQ(s.schema_version, 1);
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.dt, d.dt);
  EXPECT_EQ(s.duration, d.duration);
  EXPECT_EQ(s.stop_when_arrived, d.stop_when_arrived);
  EXPECT_EQ(s.vehicle.v_cruise, d.vehicle.v_cruise);
  EXPECT_EQ(s.vehicle.gamma_max, d.vehicle.gamma_max);
  EXPECT_EQ(s.formation.shape, "v");
  EXPECT_EQ(s.formation.count, 5);
  EXPECT_EQ(s.formation.half_angle, d.formation.half_angle);
  EXPECT_EQ(s.formation.spacing, 30.0);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.guidance.avoidance.recognition_range, 300.0);
  EXPECT_EQ(s.guidance.avoidance.exit_rule, guidance::ExitRule::kConflictCleared);
  EXPECT_EQ(s.guidance.avoidance.law, guidance::AvoidanceLaw::kDgBoundaryLayer);
  EXPECT_EQ(s.guidance.avoidance.altitude_floor, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.guidance.goal.arrival_radius, 50.0);
  EXPECT_EQ(s.guidance.formation.k_h, 1.5);
  EXPECT_EQ(s.radar.seed, 1U);
  EXPECT_EQ(s.min_inter_agent, 15.0);
  EXPECT_TRUE(s.guidance.separation.enabled);
  EXPECT_EQ(s.guidance.separation.radius, 15.0);
  EXPECT_EQ(s.guidance.separation.horizon, 5.0);
  EXPECT_EQ(s.guidance.separation.tie_band, 0.1);
  EXPECT_FALSE(s.guidance.separation.same_group);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.source_path, "minimal.yaml");
}

TEST(ScenarioLoad, FiveAgentVSlotsMatchGuidanceSection9) {
  const Scenario s = load_scenario_text(minimal_yaml(), "minimal.yaml");
  ASSERT_EQ(s.agents.size(), 5U);
  const double expected[5][2] = {{0.0, 0.0},
                                 {-21.2132, 21.2132},
                                 {-21.2132, -21.2132},
                                 {-42.4264, 42.4264},
                                 {-42.4264, -42.4264}};
  for (std::size_t i = 0; i < 5; ++i) {
    SCOPED_TRACE("UAV " + std::to_string(i + 1));
    EXPECT_EQ(s.agents[i].id, i + 1);
    EXPECT_NEAR(s.agents[i].slot_B.x(), expected[i][0], 1e-4);
    EXPECT_NEAR(s.agents[i].slot_B.y(), expected[i][1], 1e-4);
    EXPECT_EQ(s.agents[i].slot_B.z(), 0.0);
  }
}

TEST(ScenarioLoad, EveryKeyIsReadInItsUnits) {
  const Scenario s = load_scenario_text(full_yaml(), "full.yaml");
  EXPECT_EQ(s.name, "full-test.1");
  EXPECT_EQ(s.description, "every key \"set\": two obstacles, ünïcode");
  EXPECT_EQ(s.dt, 0.02);
  EXPECT_EQ(s.duration, 95.5);
  EXPECT_FALSE(s.stop_when_arrived);
  EXPECT_EQ(s.vehicle.v_cruise, 21.0);
  EXPECT_EQ(s.vehicle.v_min, 14.0);
  EXPECT_EQ(s.vehicle.v_max, 26.0);
  EXPECT_EQ(s.vehicle.tau_v, 1.2);
  EXPECT_EQ(s.vehicle.a_x_max, 2.5);
  EXPECT_EQ(s.vehicle.tau_psi, 0.6);
  EXPECT_EQ(s.vehicle.tau_gamma, 0.7);
  EXPECT_EQ(s.vehicle.omega_max, 0.3);
  EXPECT_EQ(s.vehicle.a_lat_max, 6.5);
  EXPECT_EQ(s.vehicle.gamma_max, 12.5 * kDeg);
  EXPECT_EQ(s.vehicle.q_max, 0.25);
  EXPECT_EQ(s.formation.count, 4);
  EXPECT_EQ(s.formation.half_angle, 40.0 * kDeg);
  EXPECT_EQ(s.formation.spacing, 35.0);
  EXPECT_EQ(s.formation.leader_start_W, Eigen::Vector3d(10, -20, 100));
  EXPECT_EQ(s.formation.heading, 30.0 * kDeg);
  EXPECT_EQ(s.goal_W, Eigen::Vector3d(2500, 400, 120));
  EXPECT_EQ(s.guidance.goal.arrival_radius, 40.0);
  EXPECT_EQ(s.guidance.goal.gain_k_g, 0.6);

  ASSERT_EQ(s.obstacles.size(), 2U);
  EXPECT_EQ(s.obstacles[0].id, 1U);
  EXPECT_EQ(s.obstacles[0].p0_W, Eigen::Vector3d(800, 60, 100));
  EXPECT_EQ(s.obstacles[0].v_W, Eigen::Vector3d(0, -2, 0));
  EXPECT_EQ(s.obstacles[0].safety_radius, 35.0);
  EXPECT_EQ(s.obstacles[1].id, 2U);
  EXPECT_EQ(s.obstacles[1].v_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.obstacles[1].safety_radius, 45.0);

  const guidance::AvoidanceParams& a = s.guidance.avoidance;
  EXPECT_EQ(a.eps_g, 0.15);
  EXPECT_EQ(a.recognition_range, 350.0);
  EXPECT_EQ(a.exit_margin, 1.1);
  EXPECT_EQ(a.gain_k, 0.4);
  EXPECT_EQ(a.boundary_layer, 0.12);
  EXPECT_EQ(a.eps_d, 0.06);
  EXPECT_EQ(a.c_in, 2.5);
  EXPECT_FALSE(a.split_enabled);
  EXPECT_EQ(a.exit_rule, guidance::ExitRule::kZetaOnly);
  EXPECT_EQ(a.law, guidance::AvoidanceLaw::kHeadingHold);
  EXPECT_EQ(a.dwell, 1.5);
  EXPECT_FALSE(a.vertical_enabled);
  EXPECT_EQ(a.altitude_floor, 50.0);

  EXPECT_EQ(s.guidance.formation.k_f, 0.45);
  EXPECT_EQ(s.guidance.formation.dv_max, 4.0);
  EXPECT_EQ(s.guidance.formation.k_h, 1.6);
  EXPECT_EQ(s.guidance.formation.k_z, 0.6);
  EXPECT_EQ(s.radar.range_noise_sigma, 0.5);
  EXPECT_EQ(s.radar.dropout_probability, 0.05);
  EXPECT_EQ(s.radar.seed, 18446744073709551615ULL);
  EXPECT_EQ(s.min_inter_agent, 12.0);
  EXPECT_FALSE(s.guidance.separation.enabled);
  EXPECT_EQ(s.guidance.separation.radius, 12.5);
  EXPECT_EQ(s.guidance.separation.horizon, 7.5);
  EXPECT_EQ(s.guidance.separation.tie_band, 0.2);
  EXPECT_TRUE(s.guidance.separation.same_group);
}

TEST(ScenarioLoad, PerAgentOverridesApplyToThatAgentOnly) {
  const Scenario s = load_scenario_text(full_yaml(), "full.yaml");
  ASSERT_EQ(s.agents.size(), 4U);
  // agents: lists 4 before 2; the result is sorted by id.
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(s.agents[i].id, i + 1);
  EXPECT_EQ(s.agents[3].slot_B, Eigen::Vector3d(-50, 50, 5));
  EXPECT_EQ(s.agents[3].limits.v_max, 24.0);
  EXPECT_EQ(s.agents[3].limits.tau_psi, 0.4);
  EXPECT_EQ(s.agents[3].limits.v_cruise, 21.0);  // not overridden: the file's vehicle: value
  EXPECT_EQ(s.agents[1].limits.gamma_max, 10.0 * kDeg);
  EXPECT_EQ(s.agents[1].limits.v_max, 26.0);
  EXPECT_EQ(s.agents[0].limits.v_max, 26.0);
  EXPECT_EQ(s.agents[0].limits.gamma_max, 12.5 * kDeg);
  // Agent 2 keeps its V slot (μ = 40°, ρ = 35 m, level 1, left).
  EXPECT_NEAR(s.agents[1].slot_B.x(), -35.0 * std::cos(40.0 * kDeg), 1e-9);
  EXPECT_NEAR(s.agents[1].slot_B.y(), 35.0 * std::sin(40.0 * kDeg), 1e-9);
}

TEST(ScenarioLoad, CustomShapeTakesSlotsAndCountFromTheAgentsList) {
  const Scenario s = load_scenario_text(yaml(R"(
schema_version: 1
name: custom
formation:
  shape: custom
agents:
  - {id: 3, slot_m: [-30, -30, 0]}
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2, slot_m: [-30, 30, 10], vehicle: {v_cruise_mps: 18}}
)"),
                                        "custom.yaml");
  EXPECT_EQ(s.formation.count, 3);
  ASSERT_EQ(s.agents.size(), 3U);
  EXPECT_EQ(s.agents[0].id, 1U);
  EXPECT_EQ(s.agents[1].slot_B, Eigen::Vector3d(-30, 30, 10));
  EXPECT_EQ(s.agents[1].limits.v_cruise, 18.0);
  EXPECT_EQ(s.agents[2].slot_B, Eigen::Vector3d(-30, -30, 0));
}

TEST(ScenarioLoad, AltitudeFloorAcceptsNullMinusInfinityAndNumbers) {
  const std::string base = minimal_yaml() + "avoidance:\n  altitude_floor_m: ";
  EXPECT_EQ(load_scenario_text(base + "null\n", "t").guidance.avoidance.altitude_floor,
            -std::numeric_limits<double>::infinity());
  EXPECT_EQ(load_scenario_text(base + "\n", "t").guidance.avoidance.altitude_floor,
            -std::numeric_limits<double>::infinity());
  EXPECT_EQ(load_scenario_text(base + "-.inf\n", "t").guidance.avoidance.altitude_floor,
            -std::numeric_limits<double>::infinity());
  EXPECT_EQ(load_scenario_text(base + "-25.5\n", "t").guidance.avoidance.altitude_floor, -25.5);
}

TEST(ScenarioLoad, EmptySectionsAndListsMeanDefaults) {
  const Scenario s = load_scenario_text(minimal_yaml() +
                                            "time:\navoidance: {}\nobstacles: []\n"
                                            "agents:\n",
                                        "t");
  EXPECT_EQ(s.dt, 0.01);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.agents.size(), 5U);
}

TEST(ScenarioLoad, NumbersInYamlSpellings) {
  const Scenario s = load_scenario_text(minimal_yaml() +
                                            "goal:\n  position_m: [3e3, +12, -.5]\n"
                                            "  gain_k_g_per_s: !!float 1\n",
                                        "t");
  EXPECT_EQ(s.goal_W, Eigen::Vector3d(3000, 12, -0.5));
  EXPECT_EQ(s.guidance.goal.gain_k_g, 1.0);
}

class ScenarioFile : public testing::TempDirTest {};

TEST_F(ScenarioFile, LoadsFromDiskAndRecordsThePath) {
  const std::filesystem::path p = write_file("paper.yaml", full_yaml());
  const Scenario s = load_scenario(p.string());
  EXPECT_EQ(s.source_path, p.string());
  EXPECT_EQ(s.name, "full-test.1");
  EXPECT_EQ(scenario_hash(s), scenario_hash(load_scenario_text(full_yaml(), "other.yaml")));
}

TEST_F(ScenarioFile, OverridesApplyToFilesToo) {
  const std::filesystem::path p = write_file("paper.yaml", minimal_yaml());
  const Scenario s = load_scenario(p.string(), {"formation.count=3"});
  EXPECT_EQ(s.agents.size(), 3U);
}

TEST(ScenarioConversion, SwarmSpecCarriesAgentsGoalHeadingParamsAndStep) {
  const Scenario s = load_scenario_text(full_yaml(), "full.yaml");
  const guidance::SwarmSpec spec = to_swarm_spec(s);
  ASSERT_EQ(spec.agents.size(), 4U);
  EXPECT_EQ(spec.agents[3].slot_B, Eigen::Vector3d(-50, 50, 5));
  EXPECT_EQ(spec.agents[3].limits.v_max, 24.0);
  EXPECT_EQ(spec.goal_W, s.goal_W);
  EXPECT_EQ(spec.formation_heading, 30.0 * kDeg);
  EXPECT_EQ(spec.params.avoidance.recognition_range, 350.0);
  EXPECT_EQ(spec.params.goal.gain_k_g, 0.6);
  EXPECT_EQ(spec.params.formation.k_f, 0.45);
  EXPECT_EQ(spec.dt, 0.02);
}

TEST(ScenarioConversion, InitialSnapshotRotatesSlotsAboutTheLeaderStart) {
  const Scenario s = load_scenario_text(yaml(R"(
schema_version: 1
name: snap
formation:
  shape: custom
  leader_start_m: [100, 200, 50]
  heading_deg: 90
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2, slot_m: [-20, 10, 5], vehicle: {v_cruise_mps: 22}}
)"),
                                        "snap.yaml");
  const std::vector<guidance::AgentSnapshot> snap = initial_snapshot(s);
  ASSERT_EQ(snap.size(), 2U);
  EXPECT_EQ(snap[0].id, 1U);
  EXPECT_NEAR((snap[0].state.p_W - Eigen::Vector3d(100, 200, 50)).norm(), 0.0, 1e-12);
  // Heading 90°: forward a → +y, left b → −x.
  EXPECT_EQ(snap[1].id, 2U);
  EXPECT_NEAR((snap[1].state.p_W - Eigen::Vector3d(90, 180, 55)).norm(), 0.0, 1e-12);
  EXPECT_EQ(snap[0].state.V, 20.0);
  EXPECT_EQ(snap[1].state.V, 22.0);
  for (const guidance::AgentSnapshot& a : snap) {
    EXPECT_NEAR(a.state.psi, guidance::kPi / 2, 1e-15);
    EXPECT_EQ(a.state.gamma, 0.0);
    EXPECT_TRUE(a.alive);
    EXPECT_FALSE(a.arrived);
  }
}

TEST(ScenarioConversion, InitialHeadingIsWrapped) {
  const auto psi = [](const std::string& deg) {
    const Scenario s =
        load_scenario_text(minimal_yaml() + "formation: {heading_deg: " + deg + "}\n", "t");
    return initial_snapshot(s).front().state.psi;
  };
  EXPECT_NEAR(psi("270"), -guidance::kPi / 2, 1e-12);
  EXPECT_NEAR(psi("-90"), -guidance::kPi / 2, 1e-12);
  EXPECT_NEAR(psi("180"), guidance::kPi, 1e-12);
  EXPECT_NEAR(psi("-180"), guidance::kPi, 1e-12);  // (−π, π]
  EXPECT_NEAR(psi("-360"), 0.0, 1e-12);
}

TEST(ScenarioWarnings, ShortRecognitionRangeForAFormation) {
  const std::string file = minimal_yaml() + "obstacles:\n  - position_m: [800, 10, 0]\n";
  EXPECT_TRUE(load_scenario_text(file, "t").warnings.empty());  // R_rcg = 300 m
  const Scenario s = load_scenario_text(file + "avoidance: {recognition_range_m: 150}\n", "t");
  ASSERT_EQ(s.warnings.size(), 1U);
  // 5-UAV V: ω_avail = ω_lim,out = 0.10789 rad/s; d_req = √(44² + (20/0.10789)²).
  EXPECT_EQ(s.warnings[0],
            "avoidance.recognition_range_m = 150 m is below the feasibility bound d_req = 190.5 m "
            "for obstacle 1 (GUIDANCE.md §4.4): expect a split or a violation");
  const Scenario no_split = load_scenario_text(
      file + "avoidance: {recognition_range_m: 150, split_enabled: false}\n", "t");
  ASSERT_EQ(no_split.warnings.size(), 1U);
  EXPECT_TRUE(contains(no_split.warnings[0], "expect a violation")) << no_split.warnings[0];
}

TEST(ScenarioWarnings, ShortRecognitionRangeForASingleAgent) {
  const std::string file = minimal_yaml() +
                           "formation: {count: 1}\n"
                           "obstacles:\n  - position_m: [800, 10, 0]\n";
  EXPECT_TRUE(
      load_scenario_text(file + "avoidance: {recognition_range_m: 80}\n", "t").warnings.empty());
  const Scenario s = load_scenario_text(file + "avoidance: {recognition_range_m: 60}\n", "t");
  ASSERT_EQ(s.warnings.size(), 1U);
  // ω_avail = ω_max = 0.35 rad/s: d_req = √(44² + (20/0.35)²) = 72.1 m.
  EXPECT_TRUE(contains(s.warnings[0], "d_req = 72.1 m for obstacle 1")) << s.warnings[0];
  EXPECT_TRUE(contains(s.warnings[0], "expect a violation")) << s.warnings[0];
}

TEST(ScenarioWarnings, OneWarningPerObstacleThatNeedsMoreRange) {
  // Obstacle 2 moves at 10 m/s: β = 0.5, v_r = 30 m/s, so it needs far more range.
  const Scenario s = load_scenario_text(minimal_yaml() + yaml(R"(
formation: {count: 1}
avoidance: {recognition_range_m: 100}
obstacles:
  - position_m: [800, 10, 0]
  - position_m: [900, 10, 0]
    velocity_mps: [-10, 0, 0]
)"),
                                        "t");
  ASSERT_EQ(s.warnings.size(), 1U);
  // d_req = √(44² + (1.5 · 30 / 0.35)²) = 135.9 m.
  EXPECT_TRUE(contains(s.warnings[0], "d_req = 135.9 m for obstacle 2")) << s.warnings[0];
}

TEST(ScenarioWarnings, ObstacleAsFastAsTheAgents) {
  const Scenario s = load_scenario_text(
      minimal_yaml() +
          "obstacles:\n  - {position_m: [800, 0, 0], velocity_mps: [-20, 0, 0]}\n"
          "avoidance: {recognition_range_m: 5000}\n",
      "t");
  ASSERT_EQ(s.warnings.size(), 1U);
  EXPECT_TRUE(contains(s.warnings[0], "obstacles[0].velocity_mps")) << s.warnings[0];
  EXPECT_TRUE(contains(s.warnings[0], "beta >= 1")) << s.warnings[0];
}

TEST(ScenarioWarnings, MemberThatCannotFlyAtTheLeadersSpeed) {
  const Scenario s = load_scenario_text(
      minimal_yaml() + "agents:\n  - {id: 3, vehicle: {v_cruise_mps: 17, v_max_mps: 18}}\n", "t");
  ASSERT_EQ(s.warnings.size(), 1U);
  EXPECT_EQ(s.warnings[0],
            "agent 3 cannot fly at the leader's v_cruise 20 m/s (its speeds are 15..18 m/s): it "
            "cannot hold its slot even in straight flight");
}

TEST(ScenarioWarnings, SlotsCloserThanTheSeparationLimit) {
  const Scenario s = load_scenario_text(minimal_yaml() + "formation: {spacing_m: 10}\n", "t");
  // Level spacing 10 m: neighbours on a branch are 10 m apart, UAVs 2 and 3 14.1 m apart.
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_EQ(s.warnings[0],
            "agents 1 and 2 start 10.0 m apart, closer than safety.min_inter_agent_m = 15 m");
}

}  // namespace
}  // namespace skein::scenario
