// Checks 9 and 10 of GUIDANCE.md §12.2: a single UAV against static and moving obstacles —
// safety, the discrete Lyapunov decrease, convergence into the boundary layer, and the exit
// logic (with the paper's literal ζ-only exit as a regression that orbits).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace skein::sim::test {
namespace {

scenario::Scenario single(const std::string& obstacle_yaml, const std::string& extra = "") {
  const std::string text = std::string(
                               "schema_version: 1\n"
                               "name: single\n"
                               "time: {dt_s: 0.01, duration_s: 120}\n"
                               "formation: {shape: v, count: 1}\n"
                               "goal: {position_m: [3000, 0, 0]}\n"
                               "obstacles:\n") +
                           obstacle_yaml + extra;
  return scenario::load_scenario_text(text, "single.yaml");
}

struct LyapunovStats {
  int checked = 0;
  int violations = 0;
  double theta_e0 = 0.0;
  double t0 = -1.0;
  double beta = 0.0;
  double worst_after_convergence = 0.0;  // max |θ_e| after T_conv while in AVOID
  bool converged_checked = false;
};

LyapunovStats fly_and_check(const scenario::Scenario& s, double* min_d) {
  const Simulator sim(s);
  LyapunovStats st;
  bool have_prev = false;
  double prev_w = 0.0;
  bool prev_eligible = false;
  *min_d = 1e9;
  const double phi = s.guidance.avoidance.boundary_layer;
  const double k = s.guidance.avoidance.gain_k;
  (void)sim.run(SimOptions{false}, [&](const TickView& v) {
    const guidance::AgentSnapshot& a = (*v.agents)[0];
    *min_d = std::min(*min_d, (a.state.p_W - s.obstacles[0].position_at(v.t)).norm());
    const guidance::Group& g = v.groups->groups[0];
    const guidance::GroupCommand& gc = (*v.group_commands)[0];
    if (g.mode != guidance::GroupMode::kAvoid) {
      have_prev = false;
      return;
    }
    const double w = 0.5 * gc.dg.theta_e * gc.dg.theta_e;
    if (st.t0 < 0.0) {
      st.t0 = v.t;
      st.theta_e0 = gc.dg.theta_e;
      st.beta = gc.dg.beta;
    }
    if (have_prev && prev_eligible) {
      ++st.checked;
      if (w > prev_w + 1e-9) {
        ++st.violations;
      }
    }
    const double t_conv = (1.0 + st.beta) / k * std::log(std::abs(st.theta_e0) / phi) + 1.0;
    if (v.t > st.t0 + std::max(t_conv, 1.0)) {
      st.converged_checked = true;
      st.worst_after_convergence = std::max(st.worst_after_convergence, std::abs(gc.dg.theta_e));
    }
    prev_w = w;
    prev_eligible = std::abs(gc.dg.theta_e) > phi && !gc.saturated;
    have_prev = true;
  });
  return st;
}

struct Case {
  const char* name;
  const char* obstacle;
};

// Check 9.
TEST(SingleUav, SafeLyapunovDecreasingAndConvergent) {
  const Case cases[] = {
      {"static head-on", "  - {position_m: [800, 0, 0]}\n"},
      {"static offset (starts inside the layer)", "  - {position_m: [800, 25, 0]}\n"},
      {"crossing 10 m/s", "  - {position_m: [1000, 500, 0], velocity_mps: [0, -10, 0]}\n"},
      {"crossing 15 m/s", "  - {position_m: [1000, 750, 0], velocity_mps: [0, -15, 0]}\n"},
      {"head-on moving 10 m/s", "  - {position_m: [2000, 5, 0], velocity_mps: [-10, 0, 0]}\n"},
  };
  for (const Case& c : cases) {
    const scenario::Scenario s = single(c.obstacle, "avoidance: {recognition_range_m: 400}\n");
    double min_d = 0.0;
    const LyapunovStats st = fly_and_check(s, &min_d);
    EXPECT_GE(min_d, 40.0) << c.name;
    EXPECT_NEAR(min_d, 44.0, 3.0) << c.name << ": the tangent of R_g is flown";
    if (std::abs(st.theta_e0) > s.guidance.avoidance.boundary_layer + 0.02) {
      EXPECT_GT(st.checked, 10) << c.name << ": starts outside the layer, so steps are checked";
    }
    EXPECT_EQ(st.violations, 0) << c.name << " (" << st.checked << " steps checked)";
    EXPECT_TRUE(st.converged_checked) << c.name;
    EXPECT_LE(st.worst_after_convergence, s.guidance.avoidance.boundary_layer + 1e-6) << c.name;
  }
}

double closest_approach_time(const RunRecord& r, const scenario::Scenario& s) {
  double best = 1e18;
  double t_best = 0.0;
  for (const SeparationRecord& sep : r.separations) {
    if (sep.obstacle_distance[0] < best) {
      best = sep.obstacle_distance[0];
      t_best = sep.t;
    }
  }
  (void)s;
  return t_best;
}

// Check 10: with the §6.3 exit the UAV is back in CRUISE within 2 s of closest approach.
TEST(SingleUav, ExitsWithinTwoSecondsOfClosestApproach) {
  for (const char* obs : {"  - {position_m: [800, 0, 0]}\n", "  - {position_m: [800, 25, 0]}\n"}) {
    const scenario::Scenario s = single(obs);
    const RunRecord r = Simulator(s).run();
    const std::vector<const EventRecord*> ends = events_of(r, "avoid_end");
    ASSERT_EQ(ends.size(), 1U);
    EXPECT_LE(ends[0]->t, closest_approach_time(r, s) + 2.0);
  }
}

// Check 10, regression: the paper's literal ζ-only rule never leaves AVOID (it orbits).
TEST(SingleUav, ZetaOnlyExitOrbits) {
  const scenario::Scenario s =
      single("  - {position_m: [800, 0, 0]}\n", "avoidance: {exit_rule: zeta_only}\n");
  const RunRecord r = Simulator(s).run();
  const std::vector<const EventRecord*> starts = events_of(r, "avoid_start");
  ASSERT_EQ(starts.size(), 1U);
  for (const EventRecord* e : events_of(r, "avoid_end")) {
    EXPECT_GT(e->t, starts[0]->t + 60.0) << "left AVOID within 60 s";
  }
}

}  // namespace
}  // namespace skein::sim::test
