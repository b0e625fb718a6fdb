#include "skein/launcher/faults_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "json_files.hpp"

#include "skein/launcher/processes.hpp"
#include "skein/launcher/run.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"
#include "skein/supervisor/timing_report.hpp"

namespace skein::launcher {
namespace {

struct Case {
  guidance::AgentId agent = 0;
  std::string moment;
  double at_s = 0.0;
};

struct Row {
  Case c;
  int rc = 0;
  double detect_p50_ms = NAN;
  double detect_max_ms = NAN;
  std::size_t detectors = 0;
  double reconfig_s = NAN;
  double min_obstacle_m = NAN;
  double min_inter_agent_m = NAN;
  bool leader_changed = false;
  std::size_t false_losses = 0;  // agent_lost of another agent, radar_silent
  std::string outcome;
};

double num(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : NAN;
}

bool wanted(const std::vector<std::string>& filter, const std::string& v) {
  return filter.empty() || std::find(filter.begin(), filter.end(), v) != filter.end();
}

}  // namespace

int run_faults_matrix(const FaultsMatrixOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);
  if (!ls.s.faults.plan.empty()) {
    throw std::invalid_argument(o.common.scenario_path +
                                ": has a faults.plan already; the matrix makes its own");
  }
  // The moments, from the reference simulator: the first avoidance episode.
  const sim::RunRecord ref = sim::Simulator(ls.s).run();
  double t_start = NAN;
  double t_end = NAN;
  for (const sim::EventRecord& e : ref.events) {
    if (std::isnan(t_start) && e.type == "avoid_start") {
      t_start = e.t;
    }
    if (!std::isnan(t_start) && std::isnan(t_end) && e.type == "avoid_end" && e.t > t_start) {
      t_end = e.t;
    }
  }
  if (std::isnan(t_start)) {
    throw std::invalid_argument(o.common.scenario_path +
                                ": no avoidance manoeuvre in the reference run: nothing to time "
                                "the faults by");
  }
  if (std::isnan(t_end)) {
    t_end = t_start + 10.0;
  }
  // "during": after the split decision, inside the manoeuvre.
  const std::vector<std::pair<std::string, double>> moments{
      {"before", std::max(1.0, t_start - 5.0)},
      {"during", t_start + 0.4 * (t_end - t_start)},
      {"after", t_end + 5.0}};
  std::vector<Case> cases;
  for (const guidance::AgentSpec& a : ls.s.agents) {
    if (!wanted(o.agents, std::to_string(a.id))) {
      continue;
    }
    for (const auto& [name, t] : moments) {
      if (wanted(o.moments, name)) {
        cases.push_back(Case{a.id, name, std::round(t * 100.0) / 100.0});
      }
    }
  }
  const std::filesystem::path out = o.out.empty()
                                        ? std::filesystem::path("runs") / (ls.s.name + "-faults")
                                        : std::filesystem::path(o.out);
  // A faults folder holds faults.csv and a run folder per case; --force replaces one Skein wrote.
  sim::prepare_output_folder(out.string(), o.force, {o.common.scenario_path});
  std::filesystem::create_directories(out);
  sim::list_in_manifest(out.string(), sim::FolderKind::kFaults, "faults.csv");
  std::printf(
      "skein faults: %s, %zu cases (avoidance %.2f–%.2f s in the reference run), lease "
      "%.0f ms\n",
      ls.s.name.c_str(), cases.size(), t_start, t_end, ls.s.faults.lease_s * 1e3);
  std::fflush(stdout);

  const CpuLoad load(o.cpu_load);
  if (load.size() > 0) {
    std::printf("skein faults: %zu busy-looping processes run through the matrix\n", load.size());
  }
  std::vector<Row> rows;
  std::vector<double> all_latencies;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    char at[32];
    std::snprintf(at, sizeof at, "%.2f", c.at_s);
    RunOptions r;
    r.common = o.common;
    r.common.domain_id = o.common.domain_id + static_cast<int>(i % 10);
    r.common.loopback = true;
    r.faults = "kill:" + std::to_string(c.agent) + "@" + at + "s";
    const std::string case_name = "kill" + std::to_string(c.agent) + "-" + c.moment;
    r.out = (out / case_name).string();
    r.force = true;  // a case folder of an earlier matrix in this (Skein's) folder is replaced
    sim::list_in_manifest(out.string(), sim::FolderKind::kFaults, case_name);
    r.plots = o.keep;
    r.quiet = true;
    r.self_exe = o.self_exe;
    std::printf("\n==> case %zu/%zu: %s (%s the avoidance)\n", i + 1, cases.size(),
                r.faults.c_str(), c.moment.c_str());
    std::fflush(stdout);
    Row row;
    row.c = c;
    row.rc = run_swarm(r);
    try {
      const nlohmann::json summary = sim::read_json(std::filesystem::path(r.out) / "summary.json");
      const nlohmann::json faults = sim::read_json(std::filesystem::path(r.out) / "faults.json");
      std::vector<double> lat;
      for (const nlohmann::json& d : faults.at(0).at("detections")) {
        lat.push_back(d.at("latency_ms").get<double>());
      }
      all_latencies.insert(all_latencies.end(), lat.begin(), lat.end());
      const supervisor::Percentiles p = supervisor::percentiles(lat);
      row.detectors = lat.size();
      row.detect_p50_ms = lat.empty() ? NAN : p.p50;
      row.detect_max_ms = lat.empty() ? NAN : p.max;
      const nlohmann::json& ov = summary.at("overall");
      row.min_obstacle_m = num(ov, "min_obstacle_distance_m");
      row.min_inter_agent_m = num(ov, "min_inter_agent_distance_m");
      const double fired_t = faults.at(0).value("fired_t_s", NAN);
      std::ifstream ev(std::filesystem::path(r.out) / "events.csv");
      std::string line;
      while (std::getline(ev, line)) {
        const bool lost = line.find(",member_lost,") != std::string::npos;
        const bool changed = line.find(",leader_changed,") != std::string::npos;
        if ((lost || changed) && std::isnan(row.reconfig_s)) {
          row.reconfig_s = std::stod(line.substr(0, line.find(','))) - fired_t;
        }
        row.leader_changed = row.leader_changed || changed;
        // events.csv: t_s,tick,event,group,agent,...: a loss of anyone but the killed agent, or
        // the radar reported silent, is false.
        const bool agent_lost = line.find(",agent_lost,") != std::string::npos;
        if (agent_lost || line.find(",radar_silent,") != std::string::npos) {
          std::size_t comma = 0;
          for (int field = 0; field < 4 && comma != std::string::npos; ++field) {
            comma = line.find(',', comma + 1);
          }
          const std::string who =
              comma == std::string::npos
                  ? ""
                  : line.substr(comma + 1, line.find(',', comma + 1) - comma - 1);
          if (!agent_lost || who != std::to_string(c.agent)) {
            ++row.false_losses;
          }
        }
      }
      const bool reached = ov.value("all_reached_goal", false);
      const bool violation =
          ov.value("violations", 0) > 0 || ov.value("separation_violations", 0) > 0;
      std::string why;
      if (row.rc != 0) why += "exit " + std::to_string(row.rc) + "; ";
      if (violation) why += "violation; ";
      if (!reached) why += "survivors not all at the goal; ";
      if (row.detectors + 1 < ls.s.agents.size()) why += "not every survivor detected it; ";
      if (row.false_losses > 0) why += std::to_string(row.false_losses) + " false losses; ";
      row.outcome = why.empty() ? "ok" : "FAIL: " + why.substr(0, why.size() - 2);
    } catch (const std::exception& e) {
      row.outcome = std::string("FAIL: ") + e.what();
    }
    rows.push_back(row);
    if (!o.keep) {
      // Keep the small files (summary, faults, events); drop the per-tick CSVs.
      std::error_code ec;
      std::filesystem::remove_all(r.out + "/states.csv", ec);
      std::filesystem::remove_all(r.out + "/separations.csv", ec);
    }
  }

  std::ostringstream csv;
  csv << "fault,moment,detectors,detect_p50_ms,detect_max_ms,reconfig_s,leader_changed,"
         "min_obstacle_m,min_inter_agent_m,false_losses,outcome\n";
  std::printf("\n%-18s %-7s %9s %12s %12s %11s %7s %9s %9s %6s  %s\n", "fault", "moment",
              "detected", "latency p50", "latency max", "reconfig", "leader", "min obs", "min pair",
              "false", "outcome");
  std::size_t false_losses = 0;
  bool all_ok = true;
  for (const Row& r : rows) {
    char fault[32];
    std::snprintf(fault, sizeof fault, "kill:%u@%.2fs", r.c.agent, r.c.at_s);
    std::printf("%-18s %-7s %9zu %9.0f ms %9.0f ms %9.2f s %7s %7.1f m %7.1f m %6zu  %s\n", fault,
                r.c.moment.c_str(), r.detectors, r.detect_p50_ms, r.detect_max_ms, r.reconfig_s,
                r.leader_changed ? "new" : "-", r.min_obstacle_m, r.min_inter_agent_m,
                r.false_losses, r.outcome.c_str());
    csv << fault << "," << r.c.moment << "," << r.detectors << "," << r.detect_p50_ms << ","
        << r.detect_max_ms << "," << r.reconfig_s << "," << (r.leader_changed ? 1 : 0) << ","
        << r.min_obstacle_m << "," << r.min_inter_agent_m << "," << r.false_losses << ",\""
        << r.outcome << "\"\n";
    false_losses += r.false_losses;
    all_ok = all_ok && r.outcome == "ok";
  }
  sim::write_file_atomically((out / "faults.csv").string(), csv.str());
  const supervisor::Percentiles p = supervisor::percentiles(all_latencies);
  std::printf(
      "\ndetection latency over the matrix (SIGKILL -> agent_lost at each survivor, lease "
      "%.0f ms): p50 %.0f ms, p99 %.0f ms, max %.0f ms over %zu detections\n",
      ls.s.faults.lease_s * 1e3, p.p50, p.p99, p.max, p.count);
  std::printf(
      "false losses (a healthy agent reported lost, or the radar silent): %zu over %zu "
      "cases%s\n",
      false_losses, rows.size(),
      load.size() > 0
          ? (", with " + std::to_string(load.size()) + " busy-looping processes").c_str()
          : "");
  std::printf("%zu of %zu cases ok; table in %s\n",
              static_cast<std::size_t>(std::count_if(
                  rows.begin(), rows.end(), [](const Row& r) { return r.outcome == "ok"; })),
              rows.size(), (out / "faults.csv").c_str());
  return all_ok ? 0 : 3;
}

}  // namespace skein::launcher
