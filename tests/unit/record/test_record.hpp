// A small synthetic run shared by the run-folder tests: 3 agents in a V flying +x at 20 m/s,
// 300 ticks of 0.1 s, two obstacles (one static, one moving), one split, known closest
// approaches, slot errors, speeds, arrivals and headings. See make_record() for the numbers the
// tests expect.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "skein/guidance/params.hpp"
#include "skein/sim/run_record.hpp"
#include "skein/sim/separations.hpp"

namespace skein::sim::testing {

inline constexpr std::uint64_t kTicks = 300;
inline constexpr double kDt = 0.1;

inline scenario::Scenario make_scenario() {
  scenario::Scenario s;
  s.name = "synthetic";
  s.source_path = "synthetic.yaml";
  s.dt = kDt;
  s.duration = 30.0;
  s.min_inter_agent = 15.0;
  s.goal_W = Eigen::Vector3d(600.0, 0.0, 0.0);
  const std::vector<Eigen::Vector3d> slots = {
      {0.0, 0.0, 0.0}, {-20.0, 20.0, 0.0}, {-20.0, -20.0, 0.0}};
  for (std::size_t i = 0; i < slots.size(); ++i) {
    guidance::AgentSpec a;
    a.id = static_cast<guidance::AgentId>(i + 1);
    a.slot_B = slots[i];
    s.agents.push_back(a);
  }
  guidance::Obstacle o1;
  o1.id = 1;
  o1.p0_W = Eigen::Vector3d(300.0, 50.0, 0.0);
  o1.safety_radius = 40.0;
  guidance::Obstacle o2;
  o2.id = 2;
  o2.p0_W = Eigen::Vector3d(100.0, -200.0, 0.0);
  o2.v_W = Eigen::Vector3d(0.0, 5.0, 0.0);
  o2.safety_radius = 30.0;
  s.obstacles = {o1, o2};
  return s;
}

inline EventRecord make_event(double t, const char* type, guidance::GroupId group,
                              guidance::AgentId leader, const std::string& detail = "") {
  EventRecord e;
  e.t = t;
  e.tick = static_cast<std::uint64_t>(t * 10.0 + 0.5);
  e.type = type;
  e.group = group;
  e.leader = leader;
  e.detail = detail;
  return e;
}

// Expected (see the summary test):
//   agent 2 passes obstacle 1 at 30 m at tick 160, inside R_p = 40 for ticks 147..173 (27);
//   agents 1 and 3 pass obstacle 1 at 50 m (tick 150) and 70 m (tick 160);
//   tick 30: agent 3 is displaced by (10, 15) → 11.18 m from agent 1 (separation violation;
//            no slot error counted, t < 5 s);
//   tick 120: agent 2 displaced 9 m while it leads its own group → no slot error;
//   tick 200: agent 3 displaced 1.5 m → slot error 1.5; agent 2 rejoins leader 1 at tick 200;
//   tick 220: agent 2 displaced 6 m (within 5 s of the leader change → excluded);
//   tick 260: agent 2 displaced 0.75 m → slot error 0.75;
//   speeds 20 except agent 3: 18.5 at tick 50, 21.6 at tick 60; 0 once arrived (excluded);
//   arrivals at ticks 280, 285, 290; final headings −90°, 0°, 180°.
inline RunRecord make_record(bool three_d = false) {
  RunRecord rec;
  rec.scenario = make_scenario();
  rec.scenario_hash = "0123456789abcdef";
  rec.producer = "sim";
  const auto& agents = rec.scenario.agents;
  const std::uint64_t arrive_tick[3] = {280, 285, 290};
  for (std::uint64_t tick = 0; tick < kTicks; ++tick) {
    const double t = static_cast<double>(tick) * kDt;
    const Eigen::Vector3d p1(20.0 * t, 0.0, three_d ? 0.5 * t : 0.0);
    std::vector<guidance::AgentSnapshot> snap;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const guidance::AgentId id = agents[i].id;
      AgentTickRecord r;
      r.tick = tick;
      r.t = t;
      r.id = id;
      r.state.p_W = p1 + agents[i].slot_B;
      r.state.V = 20.0;
      r.state.psi = 0.0;
      if (id == 3 && tick == 30) r.state.p_W += Eigen::Vector3d(10.0, 15.0, 0.0);
      if (id == 2 && tick == 120) r.state.p_W.y() += 9.0;
      if (id == 3 && tick == 200) r.state.p_W.y() += 1.5;
      if (id == 2 && tick == 220) r.state.p_W.y() += 6.0;
      if (id == 2 && tick == 260) r.state.p_W.y() += 0.75;
      if (id == 3 && tick == 50) r.state.V = 18.5;
      if (id == 3 && tick == 60) r.state.V = 21.6;
      if (tick == kTicks - 1 && id == 1) r.state.psi = -guidance::kPi / 2.0;
      if (tick == kTicks - 1 && id == 3) r.state.psi = guidance::kPi;
      r.arrived = tick >= arrive_tick[i];
      if (r.arrived) r.state.V = 0.0;
      r.command.V_c = 20.0;
      r.command.psi_c = r.state.psi;
      r.omega_cmd = 0.001 * static_cast<double>(tick);
      if (tick < 100) {
        r.group = 1;
        r.leader = 1;
      } else if (tick < 200) {
        r.group = id == 2 ? 3 : 2;
        r.leader = id == 2 ? 2 : 1;
        r.mode = tick < 180 ? guidance::GroupMode::kAvoid : guidance::GroupMode::kCruise;
      } else {
        r.group = 4;
        r.leader = 1;
      }
      if (r.arrived) r.mode = guidance::GroupMode::kArrived;
      rec.states.push_back(r);
      guidance::AgentSnapshot a;
      a.id = id;
      a.state = r.state;
      a.alive = r.alive;
      a.arrived = r.arrived;
      snap.push_back(a);
    }
    rec.separations.push_back(measure_separations(tick, t, snap, rec.scenario.obstacles));
  }

  EventRecord e = make_event(9.9, "avoid_start", 1, 1, "split");
  e.side = guidance::Side::kRight;
  e.plane = "horizontal";
  e.commanding = 3;
  e.omega_c = -0.1255;
  e.omega_lim = 0.1079;
  rec.events.push_back(e);
  rec.events.push_back(make_event(10.0, "avoid_end", 1, 1, "split"));
  e = make_event(10.0, "split", 2, 1);
  e.parent = 1;
  e.members = {1, 3};
  e.side = guidance::Side::kRight;
  rec.events.push_back(e);
  e = make_event(10.0, "split", 3, 2);
  e.parent = 1;
  e.members = {2};
  e.side = guidance::Side::kLeft;
  rec.events.push_back(e);
  e = make_event(10.0, "avoid_start", 2, 1, "preserve");
  e.side = guidance::Side::kRight;
  e.plane = "horizontal";
  e.commanding = 1;
  e.omega_c = -0.09;
  e.omega_lim = 0.1524;
  rec.events.push_back(e);
  e = make_event(10.0, "avoid_start", 3, 2, "preserve, \"latched\" side");
  e.side = guidance::Side::kLeft;
  e.plane = "horizontal";
  e.commanding = 2;
  e.omega_c = 0.2;
  e.omega_lim = 0.3047;
  rec.events.push_back(e);
  rec.events.push_back(make_event(12.0, "limit_clip", 3, 2, "clip"));
  rec.events.push_back(make_event(18.0, "avoid_end", 2, 1, "passed"));

  guidance::Group g;
  g.id = 4;
  g.leader = 1;
  g.members = {1, 2, 3};
  g.mode = guidance::GroupMode::kArrived;
  rec.final_groups.groups.push_back(g);
  rec.final_groups.next_id = 5;
  rec.end_time = 30.0;
  rec.ticks = kTicks;
  return rec;
}

// Paths handed out by fresh_path(), removed when the test program ends.
inline std::vector<std::string>& fresh_paths() {
  static std::vector<std::string> paths;
  return paths;
}

// A fresh, empty path for one test (not created). Set SKEIN_KEEP_TEST_OUTPUT to keep it.
inline std::string fresh_path(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) /
                                  ("skein_record_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  fresh_paths().push_back(p.string());
  return p.string();
}

class RemoveFreshPaths : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::getenv("SKEIN_KEEP_TEST_OUTPUT") != nullptr) return;
    std::error_code ec;
    for (const std::string& p : fresh_paths()) std::filesystem::remove_all(p, ec);
  }
};

// The entries of dir's parent whose names start with dir's name followed by suffix.
inline std::vector<std::string> siblings_with(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> found;
  const std::filesystem::path p(dir);
  const std::string prefix = p.filename().string() + suffix;
  for (const auto& entry : std::filesystem::directory_iterator(p.parent_path())) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0) {
      found.push_back(entry.path().string());
    }
  }
  return found;
}

}  // namespace skein::sim::testing
