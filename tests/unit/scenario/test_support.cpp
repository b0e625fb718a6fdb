#include "test_support.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

#include "skein/scenario/faults.hpp"

namespace skein::scenario::testing {

std::string yaml(const char* text) {
  std::string s(text);
  if (!s.empty() && s.front() == '\n') s.erase(0, 1);
  return s;
}

std::string minimal_yaml() { return "schema_version: 1\nname: minimal\n"; }

std::string full_yaml() {
  return yaml(R"(
schema_version: 1
name: full-test.1
description: "every key \"set\": two obstacles, ünïcode"
time:
  dt_s: 0.02
  duration_s: 95.5
  stop_when_arrived: false
vehicle:
  v_cruise_mps: 21
  v_min_mps: 14
  v_max_mps: 26
  tau_v_s: 1.2
  a_x_max_mps2: 2.5
  tau_psi_s: 0.6
  tau_gamma_s: 0.7
  omega_max_radps: 0.3
  a_lat_max_mps2: 6.5
  gamma_max_deg: 12.5
  q_max_radps: 0.25
formation:
  shape: v
  count: 4
  half_angle_deg: 40
  spacing_m: 35
  leader_start_m: [10, -20, 100]
  heading_deg: 30
goal:
  position_m: [2500, 400, 120]
  arrival_radius_m: 40
  gain_k_g_per_s: 0.6
obstacles:
  - position_m: [800, 60, 100]
    velocity_mps: [0, -2, 0]
    safety_radius_m: 35
  - position_m: [1500, -30, 110]
    safety_radius_m: 45
avoidance:
  guidance_margin: 0.15
  recognition_range_m: 350
  exit_margin: 1.1
  gain_k_per_s: 0.4
  boundary_layer_rad: 0.12
  d0_margin: 0.06
  inside_gain: 2.5
  split_enabled: false
  exit_rule: zeta_only
  law: heading_hold
  dwell_s: 1.5
  vertical_enabled: false
  altitude_floor_m: 50
formation_keeping:
  k_f_per_s: 0.45
  dv_max_mps: 4
  k_h_per_s: 1.6
  k_z_per_s: 0.6
radar:
  range_noise_sigma_m: 0.5
  dropout_probability: 0.05
  seed: 18446744073709551615
safety:
  min_inter_agent_m: 12
separation:
  enabled: false
  radius_m: 12.5
  horizon_s: 7.5
  tie_band_rad: 0.2
  same_group: true
agents:
  - id: 4
    slot_m: [-50, 50, 5]
    vehicle: { v_max_mps: 24, tau_psi_s: 0.4 }
  - id: 2
    vehicle:
      gamma_max_deg: 10
faults:
  lease_s: 1.5
  radar_hold_s: 0
  plan: [restart:4@40s, kill:4@30.25s, "stop:1@25s+5s", kill:radar@20, kill:supervisor@10s]
network:
  seed: 7
  delay_s: 0.05
  jitter_s: 0.01
  jitter: normal
  loss: 0.05
  ge_p: 0.01
  ge_r: 0.25
  ge_loss_bad: 0.8
  ge_loss_good: 0.01
  range_d0_m: 200
  range_dmax_m: 900
  duplicate: 0.01
  reorder: 0.02
  agent_state:
    delay_s: 0.1
  radar_track:
    loss: 0
  group_decision:
    jitter: uniform
  event:
    duplicate: 0
  pairs:
    - from: 2
      to: 3
      stream: agent_state
      loss: 0.5
)");
}

void TempDirTest::SetUp() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = std::filesystem::temp_directory_path() /
         ("skein_scenario_test_" + std::to_string(::getpid())) /
         (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

void TempDirTest::TearDown() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
  std::filesystem::remove(dir_.parent_path(), ec);  // only succeeds once empty
}

std::filesystem::path TempDirTest::write_file(const std::string& name,
                                              const std::string& contents) const {
  const std::filesystem::path p = dir_ / name;
  std::ofstream out(p, std::ios::binary);
  out << contents;
  out.close();
  EXPECT_TRUE(out.good()) << p;
  return p;
}

ScenarioError error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ScenarioError";
  return ScenarioError("", 0, "", "");
}

ScenarioError load_error(const std::string& text, const std::vector<std::string>& overrides) {
  return error_of([&] { load_scenario_text(text, "test.yaml", overrides); });
}

namespace {

void expect_same_limits(const guidance::VehicleLimits& a, const guidance::VehicleLimits& b,
                        const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.v_cruise, b.v_cruise);
  EXPECT_EQ(a.v_min, b.v_min);
  EXPECT_EQ(a.v_max, b.v_max);
  EXPECT_EQ(a.tau_v, b.tau_v);
  EXPECT_EQ(a.a_x_max, b.a_x_max);
  EXPECT_EQ(a.tau_psi, b.tau_psi);
  EXPECT_EQ(a.tau_gamma, b.tau_gamma);
  EXPECT_EQ(a.omega_max, b.omega_max);
  EXPECT_EQ(a.a_lat_max, b.a_lat_max);
  EXPECT_EQ(a.gamma_max, b.gamma_max);
  EXPECT_EQ(a.q_max, b.q_max);
}

void expect_same_vector(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.z(), b.z());
}

}  // namespace

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.schema_version, b.schema_version);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.stop_when_arrived, b.stop_when_arrived);
  expect_same_limits(a.vehicle, b.vehicle, "vehicle");

  EXPECT_EQ(a.formation.shape, b.formation.shape);
  EXPECT_EQ(a.formation.count, b.formation.count);
  EXPECT_EQ(a.formation.half_angle, b.formation.half_angle);
  EXPECT_EQ(a.formation.spacing, b.formation.spacing);
  expect_same_vector(a.formation.leader_start_W, b.formation.leader_start_W, "leader_start");
  EXPECT_EQ(a.formation.heading, b.formation.heading);

  expect_same_vector(a.goal_W, b.goal_W, "goal");
  ASSERT_EQ(a.formations.size(), b.formations.size());
  for (std::size_t i = 0; i < a.formations.size(); ++i) {
    const std::string where = "formations[" + std::to_string(i) + "]";
    const FormationConfig& f = a.formations[i].formation;
    const FormationConfig& g = b.formations[i].formation;
    EXPECT_EQ(f.shape, g.shape) << where;
    EXPECT_EQ(f.count, g.count) << where;
    EXPECT_EQ(f.half_angle, g.half_angle) << where;
    EXPECT_EQ(f.spacing, g.spacing) << where;
    expect_same_vector(f.leader_start_W, g.leader_start_W, where + ".leader_start");
    EXPECT_EQ(f.heading, g.heading) << where;
    expect_same_vector(a.formations[i].goal_W, b.formations[i].goal_W, where + ".goal");
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const std::string where = "obstacle " + std::to_string(i);
    EXPECT_EQ(a.obstacles[i].id, b.obstacles[i].id) << where;
    expect_same_vector(a.obstacles[i].p0_W, b.obstacles[i].p0_W, where);
    expect_same_vector(a.obstacles[i].v_W, b.obstacles[i].v_W, where);
    EXPECT_EQ(a.obstacles[i].safety_radius, b.obstacles[i].safety_radius) << where;
  }

  const guidance::AvoidanceParams& p = a.guidance.avoidance;
  const guidance::AvoidanceParams& q = b.guidance.avoidance;
  EXPECT_EQ(p.eps_g, q.eps_g);
  EXPECT_EQ(p.recognition_range, q.recognition_range);
  EXPECT_EQ(p.exit_margin, q.exit_margin);
  EXPECT_EQ(p.gain_k, q.gain_k);
  EXPECT_EQ(p.boundary_layer, q.boundary_layer);
  EXPECT_EQ(p.eps_d, q.eps_d);
  EXPECT_EQ(p.c_in, q.c_in);
  EXPECT_EQ(p.split_enabled, q.split_enabled);
  EXPECT_EQ(p.exit_rule, q.exit_rule);
  EXPECT_EQ(p.law, q.law);
  EXPECT_EQ(p.dwell, q.dwell);
  EXPECT_EQ(p.vertical_enabled, q.vertical_enabled);
  EXPECT_EQ(p.altitude_floor, q.altitude_floor);

  EXPECT_EQ(a.guidance.goal.gain_k_g, b.guidance.goal.gain_k_g);
  EXPECT_EQ(a.guidance.goal.arrival_radius, b.guidance.goal.arrival_radius);
  EXPECT_EQ(a.guidance.formation.k_f, b.guidance.formation.k_f);
  EXPECT_EQ(a.guidance.formation.dv_max, b.guidance.formation.dv_max);
  EXPECT_EQ(a.guidance.formation.k_h, b.guidance.formation.k_h);
  EXPECT_EQ(a.guidance.formation.k_z, b.guidance.formation.k_z);

  EXPECT_EQ(a.radar.range_noise_sigma, b.radar.range_noise_sigma);
  EXPECT_EQ(a.radar.dropout_probability, b.radar.dropout_probability);
  EXPECT_EQ(a.radar.seed, b.radar.seed);
  EXPECT_EQ(a.min_inter_agent, b.min_inter_agent);
  EXPECT_EQ(a.guidance.separation.enabled, b.guidance.separation.enabled);
  EXPECT_EQ(a.guidance.separation.radius, b.guidance.separation.radius);
  EXPECT_EQ(a.guidance.separation.horizon, b.guidance.separation.horizon);
  EXPECT_EQ(a.guidance.separation.tie_band, b.guidance.separation.tie_band);
  EXPECT_EQ(a.guidance.separation.same_group, b.guidance.separation.same_group);

  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (std::size_t i = 0; i < a.agents.size(); ++i) {
    const std::string where = "agent " + std::to_string(i);
    EXPECT_EQ(a.agents[i].id, b.agents[i].id) << where;
    expect_same_vector(a.agents[i].slot_B, b.agents[i].slot_B, where);
    expect_same_limits(a.agents[i].limits, b.agents[i].limits, where);
  }

  EXPECT_EQ(a.faults.lease_s, b.faults.lease_s);
  EXPECT_EQ(a.faults.radar_hold_s, b.faults.radar_hold_s);
  ASSERT_EQ(a.faults.plan.size(), b.faults.plan.size());
  for (std::size_t i = 0; i < a.faults.plan.size(); ++i) {
    const Fault& f = a.faults.plan[i];
    const Fault& g = b.faults.plan[i];
    std::string where = "faults.plan[";
    where += std::to_string(i);
    where += ']';
    SCOPED_TRACE(where);
    EXPECT_EQ(f.action, g.action);
    EXPECT_EQ(f.target, g.target);
    EXPECT_EQ(f.agent, g.agent);
    EXPECT_EQ(f.at_s, g.at_s);
    EXPECT_EQ(f.duration_s, g.duration_s);
    EXPECT_EQ(f.text, g.text);
  }
  EXPECT_EQ(a.warnings, b.warnings);
}

}  // namespace skein::scenario::testing
