// skein — the command line: the reference simulator and the distributed swarm.
//
//   skein sim SCENARIO.yaml [--out DIR] [--set key=value …] [--force] [--no-plots] [--quiet]
//   skein montecarlo [--runs N] [--seed S] [--scenario FILE] [--out DIR] [--set …]
//   skein compare RUN_A RUN_B [--decisions]
//   skein run SCENARIO.yaml [--mode lockstep|realtime] [--rate HZ] [--speedup X] [--out DIR]
//             [--domain D] [--set …]                              (every role as a process)
//   skein agent --id N --scenario FILE [--domain D] …               (one role alone)
//   skein radar --scenario FILE …
//   skein supervisor --scenario FILE --out DIR …
//   skein rtt | skein swarm-bench [--out FILE]                      (figures of the swarm)
//   skein faults SCENARIO.yaml [--agents 1,4] [--moments during]    (the fault matrix)
//   skein inject --scenario FILE …                                  (bad samples, for tests)
//
// Every command that writes checks its output path before any work (sim/output_paths.hpp):
// missing parent folders are created; --force replaces only a folder Skein wrote; an output path
// that contains the input scenario is refused.
//
// Exit codes: app/exit_codes.hpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "skein/agent/agent_app.hpp"
#include "skein/app/exit_codes.hpp"
#include "skein/app/options.hpp"
#include "skein/launcher/bench.hpp"
#include "skein/launcher/discovery_bench.hpp"
#include "skein/launcher/faults_matrix.hpp"
#include "skein/launcher/inject.hpp"
#include "skein/launcher/linked_sim.hpp"
#include "skein/launcher/net_hosts.hpp"
#include "skein/launcher/raw_bench.hpp"
#include "skein/launcher/run.hpp"
#include "skein/launcher/sweep.hpp"
#include "skein/obstacle_sensor/radar_app.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/security/pki.hpp"
#include "skein/sim/compare.hpp"
#include "skein/sim/montecarlo.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/run_folder.hpp"
#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"
#include "skein/supervisor/supervisor_app.hpp"

namespace {

using skein::app::kExitBadInput;
using skein::app::kExitDifferent;
using skein::app::kExitInternal;
using skein::app::kExitOk;
using skein::app::kExitViolation;

std::string default_out(const std::string& name) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return "runs/" + name + "-" + stamp;
}

void print_warnings(const skein::scenario::Scenario& s) {
  for (const std::string& w : s.warnings) {
    std::cerr << "warning: " << s.source_path << ": " << w << "\n";
  }
}

int cmd_sim(const std::string& path, std::string out, const std::vector<std::string>& sets,
            bool force, bool no_plots, bool quiet) {
  const skein::scenario::Scenario s = skein::scenario::load_scenario(path, sets);
  print_warnings(s);
  if (!no_plots && !skein::sim::gnuplot_available()) {
    std::cerr << "error: gnuplot not found: install the Debian package gnuplot-nox (./skein setup "
                 "does), or pass --no-plots\n";
    return kExitBadInput;
  }
  if (out.empty()) {
    out = default_out(s.name);
  }
  skein::sim::prepare_output_folder(out, force, {path});
  const auto t0 = std::chrono::steady_clock::now();
  skein::launcher::LinkedStats link;
  skein::sim::RunRecord rec =
      s.network.enabled ? skein::launcher::fly_linked(s, &link) : skein::sim::Simulator(s).run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.scenario_hash = skein::scenario::scenario_hash(s);
  skein::sim::WriteOptions wo;
  wo.plots = !no_plots;
  wo.overwrite = force;
  skein::sim::write_run_folder(out, rec, skein::scenario::to_yaml(s), wo);
  const nlohmann::json summary = skein::sim::summarize(rec);
  if (!quiet) {
    std::cout << skein::sim::text_summary(summary);
    if (s.network.enabled) {
      std::printf(
          "link        %llu of %llu peer states lost; group tables: %llu ticks with a member's "
          "copy unlike its leader's, the longest %.2f s; %llu decisions adopted, %llu times a "
          "member left a leader that no longer counted it\n",
          static_cast<unsigned long long>(link.states_lost),
          static_cast<unsigned long long>(link.states_sent),
          static_cast<unsigned long long>(link.mismatch_ticks), link.longest_disagreement_s,
          static_cast<unsigned long long>(link.adopted),
          static_cast<unsigned long long>(link.left));
    }
    std::printf("flew %.1f s of simulated time in %.3f s wall (%.0fx real time)\n", rec.end_time,
                wall, wall > 0 ? rec.end_time / wall : 0.0);
    std::cout << "run folder: " << out << "\n";
    if (!no_plots) {
      std::cout << "plots: " << out << "/trajectory.png " << out << "/distance.png\n";
    }
  }
  const long violations = summary.at("overall").at("violations").get<long>();
  return violations > 0 ? kExitViolation : kExitOk;
}

int cmd_montecarlo(int runs, std::uint64_t seed, const std::string& scenario_path,
                   const std::vector<std::string>& sets, std::string out, bool force, double dt,
                   double range_factor_min) {
  const skein::scenario::Scenario base = skein::scenario::load_scenario(scenario_path, sets);
  skein::sim::MonteCarloConfig cfg;
  cfg.runs = runs;
  cfg.seed = seed;
  cfg.dt = dt;
  cfg.range_factor_min = range_factor_min;
  if (out.empty()) {
    out = default_out("montecarlo");
  }
  skein::sim::prepare_output_folder(out, force, {scenario_path});
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<skein::sim::EncounterResult> results;
  results.reserve(static_cast<std::size_t>(runs));
  for (int i = 0; i < runs; ++i) {
    results.push_back(skein::sim::fly_encounter(base, cfg, i));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const skein::sim::MonteCarloSummary m = skein::sim::summarize(results);
  skein::sim::write_montecarlo_folder(out, results, m, cfg, force);
  std::printf("Monte Carlo: %d runs, seed %llu, base %s, dt %.3f s\n", m.runs,
              static_cast<unsigned long long>(seed), scenario_path.c_str(), dt);
  std::printf("  avoidance episodes: %d (%.1f%%), splits: %d (%.1f%% of runs)\n", m.avoided,
              100.0 * m.avoided / std::max(1, m.runs), m.splits,
              100.0 * m.splits / std::max(1, m.runs));
  std::printf("  collisions (closer than R_p): %d of %d (%.2f%%)\n", m.violations, m.runs,
              100.0 * m.violations / std::max(1, m.runs));
  std::printf(
      "  inside the envelope (beta <= %.2f, R_rcg >= d_req): %d runs, %d collisions, "
      "smallest min-distance / R_p = %.3f\n",
      cfg.beta_max, m.in_envelope, m.violations_in_envelope, m.min_margin_in_envelope);
  std::printf("  outside it (R_rcg < d_req): %d runs, %d collisions\n", m.runs - m.in_envelope,
              m.violations - m.violations_in_envelope);
  std::printf("  |offset| [m]  no conflict  preserved  split  violation\n");
  for (int b = 0; b * 10.0 < cfg.offset_max; ++b) {
    int c[4] = {0, 0, 0, 0};
    for (const skein::sim::EncounterResult& r : results) {
      if (std::abs(r.offset) >= b * 10.0 && std::abs(r.offset) < (b + 1) * 10.0) {
        ++c[r.violation ? 3 : r.split ? 2 : r.avoided ? 1 : 0];
      }
    }
    std::printf("  %4d-%-4d     %8d  %9d  %5d  %9d\n", b * 10, (b + 1) * 10, c[0], c[1], c[2],
                c[3]);
  }
  std::printf("  %.2f s wall, %.0f runs/s, %.0f agent-steps/s\n", wall, runs / wall,
              static_cast<double>(m.agent_steps) / wall);
  std::cout << "folder: " << out << " (montecarlo.csv, summary.json, outcome_vs_offset.png)\n";
  return m.violations_in_envelope > 0 ? kExitViolation : kExitOk;
}

int cmd_compare(const std::string& a, const std::string& b, bool decisions, bool skip_missing) {
  if (decisions) {
    const skein::sim::DecisionCompare d = skein::sim::compare_decisions(a, b);
    std::cout << skein::sim::format_decisions(d);
    return d.differences.empty() ? kExitOk : kExitDifferent;
  }
  const skein::sim::CompareResult r = skein::sim::compare_runs(a, b, skip_missing);
  std::cout << skein::sim::format_compare(r);
  if (!r.same_shape) {
    return kExitDifferent;
  }
  for (const skein::sim::ColumnDiff& c : r.columns) {
    if (c.max_abs_diff != 0.0) {
      return kExitDifferent;
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Skein: V-formation UAV swarm with differential-geometry collision avoidance"};
  app.require_subcommand(1);

  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool force = false;
  bool no_plots = false;
  bool quiet = false;
  CLI::App* sim =
      app.add_subcommand("sim", "Fly a scenario in the single-process reference simulator");
  sim->add_option("scenario", scenario, "Scenario YAML file")->required();
  sim->add_option("--out", out, "Run folder to write (default runs/<name>-<time>)");
  sim->add_option("--set", sets,
                  "Override a scenario key: --set avoidance.recognition_range_m=150");
  sim->add_option_function<std::string>(
      "--link", [&sets](const std::string& v) { skein::app::add_link(sets, v); },
      "Link model, as network.* overrides: --link delay_s=0.05,loss=0.1,seed=3; each agent then "
      "flies on its own view (docs/network.md)");
  sim->add_flag("--force", force, "Replace an existing run folder");
  sim->add_flag("--no-plots", no_plots, "Do not render PNG plots (no gnuplot needed)");
  sim->add_flag("--quiet", quiet, "Print nothing on success");

  skein::launcher::SweepOptions sweep_o;
  std::vector<std::string> vary_texts;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Fly a grid of impairments x seeds: sweep.csv, points.csv, plots, breaking point");
  sweep->add_option("scenarios", sweep_o.scenarios, "Scenario YAML files")
      ->required()
      ->check(CLI::ExistingFile);
  sweep->add_option("--vary", vary_texts,
                    "An axis of the grid, KEY=V1,V2,... (e.g. network.delay_s=0,0.05,0.1); the "
                    "first is the plots' x axis, the second their lines");
  sweep->add_option("--seeds", sweep_o.seeds, "Seeds per grid point (network.seed = 1..N)")
      ->check(CLI::Range(1, 100000));
  sweep->add_option("--engine", sweep_o.engine, "sim (default), lockstep or realtime")
      ->check(CLI::IsMember({"sim", "lockstep", "realtime"}));
  sweep->add_option_function<std::string>(
      "--layer",
      [&sweep_o](const std::string& v) {
        sweep_o.layer = skein::app::link_layer_from("--layer", v);
      },
      "Process engines: where the link acts, app (default), dds or kernel (hosts of their own, "
      "the loss in their kernels; root)");
  sweep->add_option("--jobs", sweep_o.jobs, "Runs at once (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  sweep->add_option("--out", sweep_o.out, "Sweep folder (a second call skips the runs done)")
      ->required();
  sweep->add_option("--set", sweep_o.sets, "Override a scenario key in every run");
  sweep->add_option_function<std::string>(
      "--link", [&sweep_o](const std::string& v) { skein::app::add_link(sweep_o.sets, v); },
      "Link model for every run, as network.* overrides");
  bool sweep_no_plots = false;
  sweep->add_flag("--no-plots", sweep_no_plots, "Do not render PNG plots");
  sweep
      ->add_option("--domain", sweep_o.domain_base,
                   "Process engines: first DDS domain (job j uses DOMAIN + j)")
      ->check(CLI::Range(0, 101));

  int runs = 1000;
  std::uint64_t seed = 1;
  double dt = 0.01;
  std::string mc_scenario = "scenarios/paper_preserved.yaml";
  CLI::App* mc = app.add_subcommand("montecarlo",
                                    "Random encounters: collision and split rates, safe envelope");
  mc->add_option("--runs", runs, "Number of encounters")->check(CLI::Range(1, 10000000));
  mc->add_option("--seed", seed, "Seed of the draws");
  mc->add_option("--scenario", mc_scenario, "Base scenario (formation and gains)");
  mc->add_option("--dt", dt, "Step [s]")->check(CLI::Range(0.001, 0.1));
  double range_factor_min = 1.0;
  mc->add_option("--range-factor-min", range_factor_min,
                 "Draw R_rcg from this fraction of the feasibility bound d_req upwards (below 1 "
                 "probes outside the envelope)")
      ->check(CLI::Range(0.1, 1.0));
  mc->add_option("--out", out, "Folder to write (default runs/montecarlo-<time>)");
  mc->add_option("--set", sets, "Override a key of the base scenario");
  mc->add_flag("--force", force, "Replace an existing folder");

  std::string run_a;
  std::string run_b;
  CLI::App* cmp =
      app.add_subcommand("compare", "Largest difference per column of two runs' states.csv");
  cmp->add_option("run_a", run_a, "First run folder")->required();
  cmp->add_option("run_b", run_b, "Second run folder")->required();
  bool cmp_decisions = false;
  cmp->add_flag("--decisions", cmp_decisions,
                "Compare the decisions instead (summary.json: avoidance episodes, splits, final "
                "groups), e.g. real time against lockstep");
  bool cmp_skip_missing = false;
  cmp->add_flag("--skip-missing", cmp_skip_missing,
                "Leave out the ticks either run names missing (summary.json \"missing\": a "
                "supervisor that was down): the rest must still be identical");

  // The distributed roles share these options (app/options.hpp).
  skein::app::CommonOptions common;
  auto add_common = [&common](CLI::App* c, bool scenario_positional) {
    skein::app::add_common_options(*c, common, scenario_positional);
  };
  skein::launcher::RunOptions run_opts;
  CLI::App* run = app.add_subcommand("run", "Fly a scenario as separate processes over DDS");
  add_common(run, true);
  // skein run --secure alone: a throw-away PKI for this run (run_swarm).
  run->get_option("--secure")
      ->expected(0, 1)
      ->description(
          "DDS Security with the PKI in this folder (skein pki init); without a folder, a PKI "
          "made for this run and removed after it (docs/security.md)");
  run->add_option("--out", run_opts.out, "Run folder (default runs/<name>-<time>)")
      ->envname("SKEIN_OUT");
  run->add_flag("--force", run_opts.force, "Replace an existing run folder");
  run->add_option("--start-order", run_opts.start_order,
                  "default | agents-first | reverse | random");
  run->add_option("--start-gap-ms", run_opts.start_gap_ms, "Pause between two process starts [ms]");
  bool run_no_plots = false;
  run->add_flag("--no-plots", run_no_plots, "Do not render PNG plots");
  run->add_flag("--quiet", run_opts.quiet, "No live status, events or summary from the supervisor");
  run->add_option("--faults", run_opts.faults,
                  "Fault plan in simulated time, e.g. kill:4@30s,stop:1@25s+5s,kill:radar@20s "
                  "(becomes the scenario's faults.plan)");
  run->add_option("--hosts", run_opts.hosts,
                  "Every process on a host of its own (per-process) or one per role (per-role): "
                  "network namespaces on a bridge, subnet 10.77.2D.0/23 for domain D; root")
      ->check(CLI::IsMember({"per-process", "per-role"}));
  run->add_option("--host-rate-kbit", run_opts.kernel_link.rate_kbit,
                  "With --hosts: a token bucket (tc tbf) of this rate on what each host sends")
      ->check(CLI::Range(1.0, 1e7));
  run->add_option("--host-burst-kb", run_opts.kernel_link.burst_kb,
                  "With --host-rate-kbit: the bucket [KiB] (default 10 ms at the rate, >= 4)")
      ->check(CLI::Range(1.0, 1e6));
  run->add_option("--host-loss", run_opts.kernel_link.loss,
                  "With --hosts: drop this fraction of what each host receives (iptables "
                  "statistic match; the kernel's random draws)")
      ->check(CLI::Range(0.0, 0.99));

  std::optional<int> net_domain;
  CLI::App* net_cmd = app.add_subcommand("net", "The network namespaces of `skein run --hosts`")
                          ->require_subcommand(1);
  CLI::App* net_clean = net_cmd->add_subcommand(
      "clean", "Remove the namespaces, veths and bridges a killed `skein run --hosts` left");
  net_clean->add_option("--domain", net_domain, "Only this DDS domain's")
      ->check(CLI::Range(0, 232));

  skein::agent::AgentOptions agent_opts;
  CLI::App* agent = app.add_subcommand("agent", "One UAV as its own process");
  add_common(agent, false);
  agent->add_option("--id", agent_opts.id, "Agent id (1..N)")
      ->required()
      ->envname("SKEIN_AGENT_ID");
  agent->add_flag("--rejoin", agent_opts.rejoin,
                  "A restarted agent: ask the swarm to let it back, as a group of its own "
                  "(lockstep; what restart:ID starts)");
  bool no_supervisor = false;
  agent->add_flag("--no-supervisor", no_supervisor, "Do not wait for a supervisor before tick 0");

  skein::obstacle_sensor::RadarOptions radar_opts;
  CLI::App* radar = app.add_subcommand("radar", "The simulated radar as its own process");
  add_common(radar, false);
  radar->add_flag("--no-supervisor", no_supervisor, "Do not wait for a supervisor");

  skein::supervisor::SupervisorOptions sup_opts;
  CLI::App* sup = app.add_subcommand("supervisor", "Log the run and write the run folder");
  add_common(sup, false);
  sup->add_option("--out", sup_opts.out, "Run folder")->required()->envname("SKEIN_OUT");
  sup->add_flag("--force", sup_opts.force, "Replace an existing run folder");
  bool sup_no_plots = false;
  sup->add_flag("--no-plots", sup_no_plots, "Do not render PNG plots");
  sup->add_flag("--quiet", sup_opts.quiet, "No live status");
  sup->add_flag("--resume", sup_opts.resume,
                "Carry on from the journal DIR.journal of a supervisor that was killed; the "
                "ticks flown meanwhile are named missing in the run folder");
  sup->add_option("--launched-at-ns", sup_opts.launched_at_ns,
                  "When the launcher started the run [CLOCK_REALTIME ns] (for launch -> first "
                  "tick)");

  skein::launcher::RttOptions rtt_opts;
  CLI::App* rtt = app.add_subcommand("rtt", "Fast DDS round trip between two processes");
  rtt->add_option("--domain", rtt_opts.domain_id, "DDS domain id")->check(CLI::Range(0, 101));
  bool rtt_default_profile = false;
  rtt->add_flag("--default-profile", rtt_default_profile,
                "Use the participant profile of real runs instead of the loopback one");
  rtt->add_option("--samples", rtt_opts.samples, "Round trips to time")
      ->check(CLI::Range(10, 10000000));
  rtt->add_flag("--echo", rtt_opts.echo, "Be the echo side (started by the measuring side)");

  skein::launcher::SwarmBenchOptions sb_opts;
  CLI::App* sb =
      app.add_subcommand("swarm-bench",
                         "Figures of the distributed swarm: DDS round trip, lockstep ticks/s for 5 "
                         "and 9 agents, launch to first tick, CPU/RSS per agent at 50 Hz");
  sb->add_option("--scenarios", sb_opts.scenarios_dir,
                 "Folder of the scenario files (default: the project's own)");
  sb->add_option("--out", sb_opts.out, "Also write the figures to this JSON file");
  sb->add_flag("--force", sb_opts.force, "Replace an existing --out file, and the --plot files");
  sb->add_option("--domain", sb_opts.domain_id, "First of the four DDS domain ids it uses")
      ->check(CLI::Range(0, 98));
  sb->add_option("--realtime-s", sb_opts.realtime_s,
                 "Length of the 50 Hz real-time run, or of each --scale run [s]")
      ->check(CLI::Range(2.0, 600.0));
  sb->add_option("--scale", sb_opts.scale,
                 "Cost curve instead: real time with each of these swarm sizes, e.g. 5,16,32")
      ->delimiter(',')
      ->check(CLI::Range(1, 256));
  sb->add_option("--rate", sb_opts.scale_rate_hz, "Tick rate of the --scale runs [Hz]")
      ->check(CLI::Range(1.0, 200.0));
  sb->add_option("--plot", sb_opts.plot,
                 "With --scale: also plot the cost curves into this PNG (with PNG.dat and PNG.gp "
                 "beside it)");
  sb->add_option("--plot-from", sb_opts.plot_from,
                 "Plot the cost curves of an earlier --scale --out FILE into --plot PNG instead "
                 "of measuring");
  CLI::Option* raw_flag =
      sb->add_flag("--raw", sb_opts.raw,
                   "Also run a bare program of the same topology, QoS and sample sizes without "
                   "guidance (the lockstep barrier with 5 and 16 agents, all-to-all at 50 Hz) and "
                   "print Skein's figures as a ratio of it");
  sb->add_option("--raw-rounds", sb_opts.raw_rounds,
                 "With --raw: each lockstep comparison this many times, Skein and raw in turn "
                 "(the median ratio is the figure)")
      ->check(CLI::Range(1, 20))
      ->needs(raw_flag);

  skein::launcher::RawPeerOptions raw_opts;
  CLI::App* raw = app.add_subcommand("raw-peer", "A process of swarm-bench --raw")->group("");
  raw->add_option("--role", raw_opts.role)->required();
  raw->add_option("--id", raw_opts.id);
  raw->add_option("--agents", raw_opts.agents)->check(CLI::Range(1, 256));
  raw->add_option("--ticks", raw_opts.ticks)->check(CLI::Range(1, 1000000));
  raw->add_option("--rate", raw_opts.rate_hz)->check(CLI::Range(0.0, 1000.0));
  raw->add_option("--domain", raw_opts.domain_id)->check(CLI::Range(0, 101));
  raw->add_option("--out-dir", raw_opts.out_dir);
  raw->add_option("--timeout", raw_opts.timeout_s)->check(CLI::Range(1.0, 3600.0));

  skein::launcher::DiscoveryBenchOptions db_opts;
  CLI::App* db = app.add_subcommand(
      "discovery-bench",
      "Discovery against the swarm size: N processes with an agent's endpoints on one host, the "
      "time until every one has matched every other, and their idle CPU");
  db->add_option("--agents", db_opts.agents, "Swarm sizes, e.g. 5,32,110")
      ->delimiter(',')
      ->check(CLI::Range(1, 256));
  db->add_flag("--server", db_opts.server,
               "Through a Discovery Server in this process (default: simple discovery)");
  CLI::Option* db_auto =
      db->add_flag("--auto-ids", db_opts.auto_ids,
                   "Fast DDS's automatic participant ids instead of the port plan's fixed ones");
  db->add_flag("--static", db_opts.static_edp,
               "STATIC endpoint discovery: every probe's endpoints described in a file written "
               "before they start (default: simple endpoint discovery)")
      ->excludes(db_auto)
      ->excludes("--server");
  db->add_option("--domain", db_opts.domain_id, "DDS domain id")->check(CLI::Range(0, 101));
  db->add_option("--timeout", db_opts.timeout_s, "Longest wait per swarm size [s]")
      ->check(CLI::Range(1.0, 3600.0));
  db->add_option("--idle-s", db_opts.idle_s, "CPU measured over this long once discovered [s]")
      ->check(CLI::Range(0.5, 600.0));
  db->add_option("--out", db_opts.out, "Also write the figures to this JSON file");
  db->add_flag("--force", db_opts.force, "Replace an existing --out file");
  db->add_option("--probe", db_opts.probe, "Be probe K (started by the measuring side)")->group("");
  db->add_option("--probe-agents", db_opts.probe_agents)->group("");
  db->add_option("--probe-dir", db_opts.probe_dir)->group("");
  db->add_option("--probe-server", db_opts.probe_server)->group("");
  db->add_option("--probe-static", db_opts.probe_static)->group("");

  skein::launcher::FaultsMatrixOptions fm_opts;
  CLI::App* fm = app.add_subcommand(
      "faults", "The fault matrix: every agent killed before, during and after the avoidance");
  add_common(fm, true);
  fm->add_option("--out", fm_opts.out,
                 "Folder for faults.csv and the cases (default runs/<name>-faults)");
  fm->add_flag("--keep", fm_opts.keep, "Keep every case's whole run folder (with plots)");
  fm->add_flag("--force", fm_opts.force, "Replace a faults folder that Skein wrote");
  fm->add_option("--agents", fm_opts.agents, "Only these agent ids")->delimiter(',');
  fm->add_option("--moments", fm_opts.moments, "Only these moments: before, during, after")
      ->delimiter(',')
      ->check(CLI::IsMember({"before", "during", "after"}));
  fm->add_option("--cpu-load", fm_opts.cpu_load,
                 "Keep N extra busy-looping processes running through the matrix (false losses "
                 "under load)")
      ->check(CLI::Range(0, 64));

  CLI::App* pki = app.add_subcommand("pki", "The PKI of DDS Security (docs/security.md)")
                      ->require_subcommand(1);
  CLI::App* pki_init =
      pki->add_subcommand("init",
                          "Make a CA, an identity per process, signed governance and "
                          "permissions, in DIR");
  std::string pki_dir;
  skein::security::InitOptions pki_opts;
  pki_init->add_option("dir", pki_dir, "Folder of the PKI (created)")->required();
  pki_init->add_option("--agents", pki_opts.agents, "Identities agent-1 .. agent-N")->required();
  pki_init->add_option("--days", pki_opts.days, "Validity of the certificates and grants [days]")
      ->check(CLI::Range(1, 36500));
  pki_init->add_flag("--force", pki_opts.force,
                     "Replace a PKI skein pki init wrote there (nothing else is ever removed)");

  skein::launcher::InjectOptions inject_opts;
  CLI::App* inject = app.add_subcommand("inject", "Test publisher of bad AgentState samples");
  add_common(inject, false);
  inject->add_option("--repeat", inject_opts.repeat, "Samples of each bad kind");
  inject
      ->add_option("--forge", inject_opts.forge,
                   "Forge this agent's samples instead, from a participant of its own: the next "
                   "tick 400 m off, two ticks ahead, a last sample (docs/distributed.md)")
      ->check(CLI::PositiveNumber);
  inject->add_option("--identity", common.identity,
                     "With --secure: the PKI identity to speak as (agent-2, radar, ...)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (sweep->parsed()) {
      for (const std::string& v : vary_texts) {
        sweep_o.vary.push_back(skein::launcher::parse_vary(v));
      }
      if (sweep->count("--jobs") == 0) {
        sweep_o.jobs = sweep_o.engine == "sim"
                           ? static_cast<int>(std::max(1U, std::thread::hardware_concurrency()))
                           : 1;
      }
      sweep_o.plots = !sweep_no_plots;
      if (sweep_o.plots && !skein::sim::gnuplot_available()) {
        std::cerr << "error: gnuplot not found: install gnuplot-nox, or pass --no-plots\n";
        return kExitBadInput;
      }
      sweep_o.skein_exe = std::filesystem::read_symlink("/proc/self/exe").string();
      return skein::launcher::run_sweep(sweep_o);
    }
    if (sim->parsed()) {
      return cmd_sim(scenario, out, sets, force, no_plots, quiet);
    }
    if (mc->parsed()) {
      return cmd_montecarlo(runs, seed, mc_scenario, sets, out, force, dt, range_factor_min);
    }
    if (cmp->parsed()) {
      return cmd_compare(run_a, run_b, cmp_decisions, cmp_skip_missing);
    }
    if (run->parsed()) {
      run_opts.common = common;
      run_opts.secure_throwaway = run->count("--secure") > 0 && common.secure_dir.empty();
      run_opts.start_gap_given = run->count("--start-gap-ms") > 0;
      run_opts.plots = !run_no_plots;
      if (run_opts.out.empty()) {
        run_opts.out =
            default_out(skein::scenario::load_scenario(common.scenario_path, common.sets).name);
      }
      return skein::launcher::run_swarm(run_opts);
    }
    if (net_clean->parsed()) {
      skein::launcher::net_clean(net_domain);
      return kExitOk;
    }
    if (rtt->parsed()) {
      rtt_opts.loopback = !rtt_default_profile;
      return skein::launcher::run_rtt(rtt_opts, nullptr);
    }
    if (sb->parsed()) {
      return skein::launcher::run_swarm_bench(sb_opts);
    }
    if (raw->parsed()) {
      return skein::launcher::run_raw_peer(raw_opts);
    }
    if (db->parsed()) {
      return skein::launcher::run_discovery_bench(db_opts);
    }
    if (fm->parsed()) {
      fm_opts.common = common;
      return skein::launcher::run_faults_matrix(fm_opts);
    }
    if (pki_init->parsed()) {
      const std::vector<std::string> files = skein::security::init_pki(pki_dir, pki_opts);
      std::cout << "pki: " << pki_dir << ": a CA, " << pki_opts.agents + 3
                << " identities (agent-1 .. agent-" << pki_opts.agents
                << ", radar, supervisor, watcher), signed governance and permissions; "
                << files.size() << " files, valid " << pki_opts.days << " days\n";
      return kExitOk;
    }
    if (inject->parsed()) {
      inject_opts.common = common;
      return skein::launcher::run_injector(inject_opts);
    }
    if (agent->parsed()) {
      agent_opts.common = common;
      agent_opts.expect_supervisor = !no_supervisor;
      return skein::agent::run_agent(agent_opts);
    }
    if (radar->parsed()) {
      radar_opts.common = common;
      radar_opts.expect_supervisor = !no_supervisor;
      return skein::obstacle_sensor::run_radar(radar_opts);
    }
    if (sup->parsed()) {
      sup_opts.common = common;
      sup_opts.plots = !sup_no_plots;
      return skein::supervisor::run_supervisor(sup_opts);
    }
  } catch (const skein::launcher::NetError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const skein::scenario::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const skein::security::SecurityError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
