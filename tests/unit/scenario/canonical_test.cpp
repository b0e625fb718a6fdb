// to_yaml(): canonical form and round trip; scenario_hash(): stability and sensitivity.
#include <array>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/guidance/params.hpp"
#include "skein/scenario/faults.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::expect_same;
using testing::full_yaml;
using testing::minimal_yaml;
using testing::yaml;

Scenario round_trip(const Scenario& s) { return load_scenario_text(to_yaml(s), "canonical.yaml"); }

TEST(ScenarioCanonical, RoundTripOfEveryKey) {
  const Scenario s = load_scenario_text(full_yaml(), "full.yaml");
  const Scenario back = round_trip(s);
  expect_same(s, back);
  EXPECT_EQ(to_yaml(back), to_yaml(s));  // the canonical form is a fixed point
}

TEST(ScenarioCanonical, RoundTripOfDefaults) {
  const Scenario s = load_scenario_text(minimal_yaml(), "minimal.yaml");
  expect_same(s, round_trip(s));
}

TEST(ScenarioCanonical, RoundTripOfACustomFormationWithWarnings) {
  const Scenario s = load_scenario_text(minimal_yaml() + yaml(R"(
formation: {shape: custom, heading_deg: -123.456}
avoidance: {recognition_range_m: 60}
obstacles: [{position_m: [500, 0, 0]}]
agents:
  - {id: 2, slot_m: [-0.1, 1e-7, 3.3333333333333335], vehicle: {gamma_max_deg: 7.77}}
  - {id: 1, slot_m: [0, 0, 0]}
)"),
                                        "custom.yaml");
  ASSERT_FALSE(s.warnings.empty());
  expect_same(s, round_trip(s));
}

TEST(ScenarioCanonical, AnglesRoundTripExactly) {
  // Degrees → radians → degrees is not exact in floating point; to_yaml() prints the degree value
  // that reads back as exactly the stored radians.
  for (int i = 1; i < 400; ++i) {
    std::array<char, 32> buf{};
    std::snprintf(buf.data(), buf.size(), "%.6g", i * 0.2237 + 0.0113);
    const std::string deg = buf.data();
    const Scenario s = load_scenario_text(
        minimal_yaml(), "t", {"formation.half_angle_deg=" + deg, "formation.heading_deg=-" + deg});
    const Scenario back = round_trip(s);
    ASSERT_EQ(back.formation.half_angle, s.formation.half_angle) << deg;
    ASSERT_EQ(back.formation.heading, s.formation.heading) << deg;
  }
}

TEST(ScenarioCanonical, GoldenText) {
  // Independent of the V-slot computation: a custom formation. A change here changes every hash.
  const Scenario s = load_scenario_text(minimal_yaml() + yaml(R"(
formation: {shape: custom}
agents:
  - {id: 1, slot_m: [0, 0, 0]}
  - {id: 2, slot_m: [-30, 30, 0], vehicle: {v_max_mps: 24}}
)"),
                                        "golden.yaml", {"name=golden"});
  const std::string vehicle = R"(      v_cruise_mps: 20
      v_min_mps: 15
      v_max_mps: 25
      tau_v_s: 1
      a_x_max_mps2: 3
      tau_psi_s: 0.5
      tau_gamma_s: 0.5
      omega_max_radps: 0.35
      a_lat_max_mps2: 7
      gamma_max_deg: 15
      q_max_radps: 0.2
)";
  std::string vehicle_24 = vehicle;
  vehicle_24.replace(vehicle_24.find("25"), 2, "24");
  EXPECT_EQ(to_yaml(s), yaml(R"(
schema_version: 1
name: "golden"
description: ""
time:
  dt_s: 0.01
  duration_s: 180
  stop_when_arrived: true
vehicle:
  v_cruise_mps: 20
  v_min_mps: 15
  v_max_mps: 25
  tau_v_s: 1
  a_x_max_mps2: 3
  tau_psi_s: 0.5
  tau_gamma_s: 0.5
  omega_max_radps: 0.35
  a_lat_max_mps2: 7
  gamma_max_deg: 15
  q_max_radps: 0.2
formation:
  shape: custom
  count: 2
  half_angle_deg: 45
  spacing_m: 30
  leader_start_m: [0, 0, 0]
  heading_deg: 0
goal:
  position_m: [0, 0, 0]
  arrival_radius_m: 50
  gain_k_g_per_s: 0.5
obstacles: []
avoidance:
  guidance_margin: 0.1
  recognition_range_m: 300
  exit_margin: 1.05
  gain_k_per_s: 0.3
  boundary_layer_rad: 0.1
  d0_margin: 0.05
  inside_gain: 2
  split_enabled: true
  exit_rule: conflict_cleared
  law: dg_boundary_layer
  dwell_s: 1
  vertical_enabled: false
  altitude_floor_m: null
formation_keeping:
  k_f_per_s: 0.4
  dv_max_mps: 5
  k_h_per_s: 1.5
  k_z_per_s: 0.5
radar:
  range_noise_sigma_m: 0
  dropout_probability: 0
  seed: 1
safety:
  min_inter_agent_m: 15
agents:
  - id: 1
    slot_m: [0, 0, 0]
    vehicle:
)") + vehicle + "  - id: 2\n    slot_m: [-30, 30, 0]\n    vehicle:\n" +
                            vehicle_24 +
                            "faults:\n  lease_s: 0.5\n  radar_hold_s: 2\n  plan: []\n");
  // Pinned: FNV-1a 64 of the text above. The canonical form (and so every hash) changes only on
  // purpose.
  EXPECT_EQ(scenario_hash(s), "0aea26ce817e0515");  // cross-checked with a Python FNV-1a
}

TEST(ScenarioHash, SixteenLowercaseHexDigits) {
  const std::string h = scenario_hash(load_scenario_text(full_yaml(), "t"));
  ASSERT_EQ(h.size(), 16U);
  for (const char c : h) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << h;
}

TEST(ScenarioHash, EquivalentFilesHashAlike) {
  const std::string a = yaml(R"(
schema_version: 1
name: same
time: {dt_s: 0.01, duration_s: 90}
goal:
  position_m: [3000, 0, 0]
obstacles:
  - position_m: [800, 10, 0]
)");
  // Other key order, comments, block style, other number spellings, explicit defaults.
  const std::string b = yaml(R"(
# the same scenario, written differently
name: same
goal:
  position_m:
    - 3.0e3
    - 0
    - 0.0
schema_version: 1
obstacles:
  - safety_radius_m: 40.0     # the default
    position_m: [800.0, +10, -0]
time:
  duration_s: 90.0
  dt_s: 1e-2
avoidance: {}
agents:
  - id: 3
    vehicle: {v_max_mps: 25}
)");
  const Scenario sa = load_scenario_text(a, "a.yaml");
  const Scenario sb = load_scenario_text(b, "b.yaml");
  EXPECT_EQ(scenario_hash(sa), scenario_hash(sb)) << to_yaml(sa) << "\n---\n" << to_yaml(sb);
}

// The separation: section is written only when it differs from the defaults, so a file without
// it keeps the hash it had before the section existed (GoldenText pins one), and writing the
// defaults out changes nothing.
TEST(ScenarioHash, SeparationAtItsDefaultsIsLeftOut) {
  const Scenario absent = load_scenario_text(minimal_yaml(), "a.yaml");
  const Scenario defaults = load_scenario_text(
      minimal_yaml() +
          "separation: {enabled: true, radius_m: 15, horizon_s: 5, tie_band_rad: 0.1, "
          "same_group: false}\n",
      "b.yaml");
  EXPECT_EQ(to_yaml(absent).find("separation:"), std::string::npos) << to_yaml(absent);
  EXPECT_EQ(scenario_hash(absent), scenario_hash(defaults));
  const Scenario off = load_scenario_text(minimal_yaml(), "c.yaml", {"separation.enabled=false"});
  EXPECT_NE(to_yaml(off).find("separation:\n  enabled: false\n  radius_m: 15\n"), std::string::npos)
      << to_yaml(off);
  EXPECT_NE(scenario_hash(absent), scenario_hash(off));
  expect_same(off, round_trip(off));
}

TEST(ScenarioHash, ChangesWhenAnyOneValueChanges) {
  const Scenario base = load_scenario_text(full_yaml(), "full.yaml");
  ASSERT_GE(base.obstacles.size(), 2U);
  ASSERT_GE(base.agents.size(), 3U);
  ASSERT_EQ(base.faults.plan.size(), 5U);
  ASSERT_EQ(base.faults.plan[0].text, "kill:supervisor@10s");
  ASSERT_EQ(base.faults.plan[2].action, FaultAction::kStop);

  using Mutation = std::pair<std::string, std::function<void(Scenario&)>>;
  std::vector<Mutation> mutations = {
      {"schema_version", [](Scenario& s) { s.schema_version = 2; }},
      {"name", [](Scenario& s) { s.name += "x"; }},
      {"description", [](Scenario& s) { s.description += "x"; }},
      {"dt", [](Scenario& s) { s.dt = 0.03; }},
      {"duration", [](Scenario& s) { s.duration += 1; }},
      {"stop_when_arrived", [](Scenario& s) { s.stop_when_arrived = !s.stop_when_arrived; }},
      {"formation.shape", [](Scenario& s) { s.formation.shape = "custom"; }},
      {"formation.count", [](Scenario& s) { s.formation.count += 1; }},
      {"formation.half_angle",
       [](Scenario& s) { s.formation.half_angle = 41 * guidance::kDegToRad; }},
      {"formation.spacing", [](Scenario& s) { s.formation.spacing += 1; }},
      {"formation.heading", [](Scenario& s) { s.formation.heading = 31 * guidance::kDegToRad; }},
      {"goal.arrival_radius", [](Scenario& s) { s.guidance.goal.arrival_radius += 1; }},
      {"goal.gain_k_g", [](Scenario& s) { s.guidance.goal.gain_k_g += 0.01; }},
      {"obstacles[1].safety_radius", [](Scenario& s) { s.obstacles[1].safety_radius += 1; }},
      {"obstacles (one fewer)", [](Scenario& s) { s.obstacles.pop_back(); }},
      {"avoidance.eps_g", [](Scenario& s) { s.guidance.avoidance.eps_g += 0.01; }},
      {"avoidance.recognition_range",
       [](Scenario& s) { s.guidance.avoidance.recognition_range += 1; }},
      {"avoidance.exit_margin", [](Scenario& s) { s.guidance.avoidance.exit_margin += 0.01; }},
      {"avoidance.gain_k", [](Scenario& s) { s.guidance.avoidance.gain_k += 0.01; }},
      {"avoidance.boundary_layer",
       [](Scenario& s) { s.guidance.avoidance.boundary_layer += 0.01; }},
      {"avoidance.eps_d", [](Scenario& s) { s.guidance.avoidance.eps_d += 0.01; }},
      {"avoidance.c_in", [](Scenario& s) { s.guidance.avoidance.c_in += 0.1; }},
      {"avoidance.split_enabled",
       [](Scenario& s) {
         s.guidance.avoidance.split_enabled = !s.guidance.avoidance.split_enabled;
       }},
      {"avoidance.exit_rule",
       [](Scenario& s) { s.guidance.avoidance.exit_rule = guidance::ExitRule::kConflictCleared; }},
      {"avoidance.law",
       [](Scenario& s) { s.guidance.avoidance.law = guidance::AvoidanceLaw::kDgBoundaryLayer; }},
      {"avoidance.dwell", [](Scenario& s) { s.guidance.avoidance.dwell += 0.1; }},
      {"avoidance.vertical_enabled",
       [](Scenario& s) {
         s.guidance.avoidance.vertical_enabled = !s.guidance.avoidance.vertical_enabled;
       }},
      {"avoidance.altitude_floor",
       [](Scenario& s) {
         s.guidance.avoidance.altitude_floor = -std::numeric_limits<double>::infinity();
       }},
      {"formation_keeping.k_f", [](Scenario& s) { s.guidance.formation.k_f += 0.01; }},
      {"formation_keeping.dv_max", [](Scenario& s) { s.guidance.formation.dv_max += 0.1; }},
      {"formation_keeping.k_h", [](Scenario& s) { s.guidance.formation.k_h += 0.01; }},
      {"formation_keeping.k_z", [](Scenario& s) { s.guidance.formation.k_z += 0.01; }},
      {"radar.range_noise_sigma", [](Scenario& s) { s.radar.range_noise_sigma += 0.1; }},
      {"radar.dropout_probability", [](Scenario& s) { s.radar.dropout_probability += 0.01; }},
      {"radar.seed", [](Scenario& s) { s.radar.seed -= 1; }},
      {"min_inter_agent", [](Scenario& s) { s.min_inter_agent += 1; }},
      {"separation.enabled",
       [](Scenario& s) { s.guidance.separation.enabled = !s.guidance.separation.enabled; }},
      {"separation.radius", [](Scenario& s) { s.guidance.separation.radius += 0.5; }},
      {"separation.horizon", [](Scenario& s) { s.guidance.separation.horizon += 0.5; }},
      {"separation.tie_band", [](Scenario& s) { s.guidance.separation.tie_band += 0.01; }},
      {"separation.same_group",
       [](Scenario& s) { s.guidance.separation.same_group = !s.guidance.separation.same_group; }},
      {"agents (one fewer)", [](Scenario& s) { s.agents.pop_back(); }},
      {"faults.lease_s", [](Scenario& s) { s.faults.lease_s += 0.1; }},
      {"faults.radar_hold_s", [](Scenario& s) { s.faults.radar_hold_s += 0.1; }},
      {"faults.plan (one fewer)", [](Scenario& s) { s.faults.plan.pop_back(); }},
      {"faults.plan[0].action",
       [](Scenario& s) { s.faults.plan[0].action = FaultAction::kRestart; }},
      {"faults.plan[0].target", [](Scenario& s) { s.faults.plan[0].target = "radar"; }},
      {"faults.plan[0].at_s", [](Scenario& s) { s.faults.plan[0].at_s += 0.5; }},
      {"faults.plan[2].duration_s", [](Scenario& s) { s.faults.plan[2].duration_s += 0.5; }},
  };
  for (int k = 0; k < 3; ++k) {
    const auto index = static_cast<Eigen::Index>(k);
    const std::string axis(1, "xyz"[k]);
    mutations.push_back(
        {"leader_start." + axis, [index](Scenario& s) { s.formation.leader_start_W[index] += 1; }});
    mutations.push_back({"goal." + axis, [index](Scenario& s) { s.goal_W[index] += 1; }});
    mutations.push_back(
        {"obstacles[0].p0." + axis, [index](Scenario& s) { s.obstacles[0].p0_W[index] += 1; }});
    mutations.push_back(
        {"obstacles[0].v." + axis, [index](Scenario& s) { s.obstacles[0].v_W[index] += 0.5; }});
    mutations.push_back(
        {"agents[2].slot." + axis, [index](Scenario& s) { s.agents[2].slot_B[index] += 0.5; }});
  }
  using Limit = double guidance::VehicleLimits::*;
  const std::vector<std::pair<std::string, Limit>> limits = {
      {"v_cruise", &guidance::VehicleLimits::v_cruise},
      {"v_min", &guidance::VehicleLimits::v_min},
      {"v_max", &guidance::VehicleLimits::v_max},
      {"tau_v", &guidance::VehicleLimits::tau_v},
      {"a_x_max", &guidance::VehicleLimits::a_x_max},
      {"tau_psi", &guidance::VehicleLimits::tau_psi},
      {"tau_gamma", &guidance::VehicleLimits::tau_gamma},
      {"omega_max", &guidance::VehicleLimits::omega_max},
      {"a_lat_max", &guidance::VehicleLimits::a_lat_max},
      {"gamma_max", &guidance::VehicleLimits::gamma_max},
      {"q_max", &guidance::VehicleLimits::q_max}};
  ASSERT_EQ(limits.size(), 11U);  // every field of guidance::VehicleLimits
  for (const auto& [name, member] : limits) {
    const Limit m = member;
    mutations.push_back({"vehicle." + name, [m](Scenario& s) { s.vehicle.*m *= 1.01; }});
    mutations.push_back(
        {"agents[2].limits." + name, [m](Scenario& s) { s.agents[2].limits.*m *= 1.01; }});
  }

  const std::string base_hash = scenario_hash(base);
  std::set<std::string> seen = {base_hash};
  for (const auto& [name, mutate] : mutations) {
    Scenario s = base;
    mutate(s);
    const std::string h = scenario_hash(s);
    EXPECT_NE(h, base_hash) << name;
    EXPECT_TRUE(seen.insert(h).second) << name << ": hash collides with another mutation";
  }
  // Not part of the scenario: where it came from, and the derived warnings.
  Scenario moved = base;
  moved.source_path = "elsewhere.yaml";
  moved.warnings.push_back("w");
  EXPECT_EQ(scenario_hash(moved), base_hash);
}

TEST(ScenarioHash, StableForTheSameScenario) {
  const Scenario a = load_scenario_text(full_yaml(), "a.yaml");
  const Scenario b = load_scenario_text(full_yaml(), "b.yaml");
  EXPECT_EQ(scenario_hash(a), scenario_hash(b));
  EXPECT_EQ(scenario_hash(a), scenario_hash(round_trip(a)));
}

}  // namespace
}  // namespace skein::scenario
