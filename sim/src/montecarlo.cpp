#include "skein/sim/montecarlo.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "skein/guidance/formation.hpp"
#include "skein/guidance/sensing.hpp"
#include "skein/guidance/swarm_guidance.hpp"
#include "skein/scenario/feasibility.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/run_folder.hpp"
#include "skein/sim/simulator.hpp"

namespace skein::sim {

EncounterResult fly_encounter(const scenario::Scenario& base, const MonteCarloConfig& config,
                              int run) {
  using guidance::uniform01;
  if (!base.formations.empty()) {
    // The encounter is set up for one formation, its leader at the origin heading +x.
    throw std::invalid_argument(
        "montecarlo: the base scenario must have one formation (formation: "
        "and goal:), not a formations: list");
  }
  const auto stream = static_cast<std::uint64_t>(run);
  EncounterResult r;
  r.run = run;
  r.offset = (2.0 * uniform01(config.seed, 11U, stream, 0U) - 1.0) * config.offset_max;
  r.radius = config.radius_min +
             (config.radius_max - config.radius_min) * uniform01(config.seed, 11U, stream, 1U);
  const double v_cruise = base.vehicle.v_cruise;
  r.speed = config.beta_max * v_cruise * uniform01(config.seed, 11U, stream, 2U);
  r.heading = (2.0 * uniform01(config.seed, 11U, stream, 3U) - 1.0) * guidance::kPi;

  scenario::Scenario s = base;
  s.dt = config.dt;
  s.stop_when_arrived = false;
  s.radar = scenario::RadarConfig{};
  const guidance::SwarmSpec spec0 = scenario::to_swarm_spec(s);
  std::vector<guidance::TurnMember> members;
  for (const guidance::AgentSpec& a : spec0.agents) {
    members.push_back(
        guidance::TurnMember{a.slot_B.x(), a.slot_B.y(), a.limits.v_min, a.limits.v_max});
  }
  const double w_lim =
      std::min({guidance::formation_turn_limit(members, v_cruise, guidance::Side::kLeft),
                guidance::formation_turn_limit(members, v_cruise, guidance::Side::kRight),
                base.vehicle.omega_max});
  const double beta = r.speed / v_cruise;
  const double r_g = guidance::guidance_radius(s.guidance.avoidance, r.radius);
  r.d_req = scenario::feasibility_range(r_g, r.speed, v_cruise, w_lim);
  const double range_lo = config.range_factor_min * r.d_req;
  r.recognition_range = range_lo + (r.d_req + config.range_margin_max - range_lo) *
                                       uniform01(config.seed, 11U, stream, 4U);
  r.in_envelope = beta <= config.beta_max + 1e-12 && r.recognition_range >= r.d_req;
  s.guidance.avoidance.recognition_range = r.recognition_range;

  // The leader starts at the origin heading +x; the obstacle would sit at (x_enc, offset) when
  // the leader, flying straight, reaches x_enc.
  const double x_enc = r.recognition_range + 40.0;  // detection 2 s after the start
  const double t_enc = x_enc / v_cruise;
  s.formation.leader_start_W = Eigen::Vector3d::Zero();
  s.formation.heading = 0.0;
  s.goal_W = Eigen::Vector3d(x_enc + 3000.0, 0.0, 0.0);
  const Eigen::Vector3d v_o(r.speed * std::cos(r.heading), r.speed * std::sin(r.heading), 0.0);
  s.obstacles = {
      guidance::Obstacle{1, Eigen::Vector3d(x_enc, r.offset, 0.0) - t_enc * v_o, v_o, r.radius}};
  s.duration = t_enc + (2.0 * r.radius + 200.0) / v_cruise;

  const Simulator sim(s);
  r.min_distance = std::numeric_limits<double>::infinity();
  r.min_inter_agent = std::numeric_limits<double>::infinity();
  const TickObserver observer = [&](const TickView& v) {
    for (const guidance::GuidanceEvent& e : *v.events) {
      r.avoided = r.avoided || e.type == guidance::EventType::kAvoidStart;
      r.split = r.split || e.type == guidance::EventType::kSplit;
    }
    const Eigen::Vector3d p_o = s.obstacles[0].position_at(v.t);
    const std::vector<guidance::AgentSnapshot>& a = *v.agents;
    for (std::size_t i = 0; i < a.size(); ++i) {
      r.min_distance = std::min(r.min_distance, (a[i].state.p_W - p_o).norm());
      for (std::size_t j = i + 1; j < a.size(); ++j) {
        r.min_inter_agent = std::min(r.min_inter_agent, (a[i].state.p_W - a[j].state.p_W).norm());
      }
    }
    r.agent_steps += a.size();
    // Done once every group is back in CRUISE and every agent recedes from the obstacle: with
    // β < 1 nothing can close in again.
    bool done = v.t > 1.0;
    for (const guidance::Group& g : v.groups->groups) {
      done = done && g.mode != guidance::GroupMode::kAvoid;
    }
    for (std::size_t i = 0; done && i < a.size(); ++i) {
      const Eigen::Vector3d rel = p_o - a[i].state.p_W;
      done = rel.dot(guidance::velocity_W(a[i].state) - v_o) < 0.0 && rel.norm() > 2.0 * r.radius;
    }
    *v.stop = done;
  };
  SimOptions opt;
  opt.record = false;
  (void)sim.run(opt, observer);
  r.violation = r.min_distance < r.radius;
  return r;
}

MonteCarloSummary summarize(const std::vector<EncounterResult>& results) {
  MonteCarloSummary m;
  m.runs = static_cast<int>(results.size());
  m.min_margin_in_envelope = std::numeric_limits<double>::infinity();
  for (const EncounterResult& r : results) {
    m.in_envelope += r.in_envelope ? 1 : 0;
    m.violations += r.violation ? 1 : 0;
    m.violations_in_envelope += (r.violation && r.in_envelope) ? 1 : 0;
    m.splits += r.split ? 1 : 0;
    m.avoided += r.avoided ? 1 : 0;
    m.agent_steps += r.agent_steps;
    if (r.in_envelope) {
      m.min_margin_in_envelope = std::min(m.min_margin_in_envelope, r.min_distance / r.radius);
    }
  }
  return m;
}

namespace {

std::string outcome(const EncounterResult& r) {
  if (r.violation) {
    return "violation";
  }
  if (r.split) {
    return "split";
  }
  return r.avoided ? "preserved" : "no_conflict";
}

}  // namespace

void write_montecarlo_folder(const std::string& dir, const std::vector<EncounterResult>& results,
                             const MonteCarloSummary& m, const MonteCarloConfig& cfg,
                             bool overwrite) {
  namespace fs = std::filesystem;
  write_folder_atomically(dir, FolderKind::kMonteCarlo, overwrite, [&](const std::string& tmp) {
    std::string csv =
        "run,offset_m,radius_m,speed_mps,heading_rad,recognition_range_m,d_req_m,in_envelope,"
        "outcome,avoided,split,violation,min_distance_m,margin,min_inter_agent_m\n";
    char line[512];
    for (const EncounterResult& r : results) {
      std::snprintf(
          line, sizeof line, "%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%s,%d,%d,%d,%.6g,%.6g,%.6g\n",
          r.run, r.offset, r.radius, r.speed, r.heading, r.recognition_range, r.d_req,
          r.in_envelope ? 1 : 0, outcome(r).c_str(), r.avoided ? 1 : 0, r.split ? 1 : 0,
          r.violation ? 1 : 0, r.min_distance, r.min_distance / r.radius, r.min_inter_agent);
      csv += line;
    }
    write_file((fs::path(tmp) / "montecarlo.csv").string(), csv);
    nlohmann::json j;
    j["schema_version"] = 1;
    j["runs"] = m.runs;
    j["seed"] = cfg.seed;
    j["dt_s"] = cfg.dt;
    j["draws"] = {{"offset_max_m", cfg.offset_max},
                  {"radius_min_m", cfg.radius_min},
                  {"radius_max_m", cfg.radius_max},
                  {"beta_max", cfg.beta_max},
                  {"range_margin_max_m", cfg.range_margin_max}};
    j["collision_rate"] = m.runs > 0 ? static_cast<double>(m.violations) / m.runs : 0.0;
    j["split_rate"] = m.runs > 0 ? static_cast<double>(m.splits) / m.runs : 0.0;
    j["avoidance_rate"] = m.runs > 0 ? static_cast<double>(m.avoided) / m.runs : 0.0;
    j["violations"] = m.violations;
    j["envelope"] = {{"definition", "beta <= beta_max and R_rcg >= d_req (GUIDANCE.md 4.4)"},
                     {"runs", m.in_envelope},
                     {"violations", m.violations_in_envelope},
                     {"min_distance_over_safety_radius", m.min_margin_in_envelope}};
    j["agent_steps"] = m.agent_steps;
    j["draws"]["range_factor_min"] = cfg.range_factor_min;
    // Outcome against |offset| in 10 m bins: where the formation is preserved, split, untouched.
    nlohmann::json bins = nlohmann::json::array();
    for (int b = 0; b * 10.0 < cfg.offset_max; ++b) {
      int counts[4] = {0, 0, 0, 0};
      for (const EncounterResult& r : results) {
        if (std::abs(r.offset) >= b * 10.0 && std::abs(r.offset) < (b + 1) * 10.0) {
          ++counts[r.violation ? 3 : r.split ? 2 : r.avoided ? 1 : 0];
        }
      }
      bins.push_back({{"abs_offset_from_m", b * 10.0},
                      {"abs_offset_to_m", (b + 1) * 10.0},
                      {"no_conflict", counts[0]},
                      {"preserved", counts[1]},
                      {"split", counts[2]},
                      {"violation", counts[3]}});
    }
    j["outcome_by_offset"] = bins;
    write_file((fs::path(tmp) / "summary.json").string(), j.dump(2) + "\n");
    const std::string script =
        "set terminal pngcairo size 1200,700 noenhanced\n"
        "set output 'outcome_vs_offset.png'\n"
        "set datafile separator ','\n"
        "set title 'Monte Carlo: closest approach against obstacle offset (" +
        std::to_string(m.runs) +
        " runs)'\n"
        "set xlabel 'obstacle offset across the leader path [m]'\n"
        "set ylabel 'min distance / R_p'\n"
        "set grid\n"
        "set key outside right\n"
        "plot 1 with lines lw 2 lc rgb 'red' title 'R_p', \\\n"
        "  'montecarlo.csv' every ::1 using ((strcol(9) eq 'no_conflict') ? $2 : 1/0):14 with "
        "points pt 7 ps 0.4 lc rgb '#999999' title 'no conflict', \\\n"
        "  '' every ::1 using ((strcol(9) eq 'preserved') ? $2 : 1/0):14 with points pt 7 ps 0.4 "
        "lc rgb '#1f77b4' title 'avoided, formation preserved', \\\n"
        "  '' every ::1 using ((strcol(9) eq 'split') ? $2 : 1/0):14 with points pt 7 ps 0.4 lc "
        "rgb '#2ca02c' title 'avoided with a split', \\\n"
        "  '' every ::1 using ((strcol(9) eq 'violation') ? $2 : 1/0):14 with points pt 9 ps 1.2 "
        "lc rgb 'red' title 'violation'\n";
    write_file((fs::path(tmp) / "plot_outcome.gp").string(), script);
    if (gnuplot_available()) {
      run_gnuplot_script(tmp, "plot_outcome.gp");
    }
  });
}

}  // namespace skein::sim
