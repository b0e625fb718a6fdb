#include "skein/launcher/bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_files.hpp"
#include "scratch_dir.hpp"

#include "skein/app/exit_codes.hpp"
#include "skein/launcher/processes.hpp"
#include "skein/launcher/raw_bench.hpp"
#include "skein/launcher/run.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/summary.hpp"
#include "skein/supervisor/timing_report.hpp"

namespace skein::launcher {
namespace {

using Clock = std::chrono::steady_clock;

constexpr guidance::AgentId kPing = 1;
constexpr guidance::AgentId kEcho = 2;

app::CommonOptions rtt_common(const RttOptions& o) {
  app::CommonOptions c;
  c.domain_id = o.domain_id;
  c.loopback = o.loopback;
  return c;
}

std::string self_exe(const std::string& given) { return given.empty() ? self_exe_path() : given; }

// Takes the next sample of `from` from r (others are skipped); nullopt after timeout.
std::optional<msg::AgentState> take_from(transport::Reader<msg::AgentState>& r,
                                         guidance::AgentId from,
                                         std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    const auto s =
        r.take(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
    if (s && s->msg.agent_id() == from) {
      return s->msg;
    }
  }
  return std::nullopt;
}

int rtt_echo(const RttOptions& o) {
  transport::Participant part = app::make_participant(rtt_common(o), "rtt-echo", kEcho);
  transport::Writer<msg::AgentState> w = part.make_writer<msg::AgentState>({.max_instances = 1});
  transport::Reader<msg::AgentState> r = part.make_reader<msg::AgentState>({.max_instances = 4});
  for (;;) {
    const std::optional<msg::AgentState> m = take_from(r, kPing, std::chrono::seconds(10));
    if (!m) {
      return app::kExitInternal;  // the measuring side is gone
    }
    msg::AgentState back = *m;
    back.agent_id(kEcho);
    while (!w.write(back)) {
    }
    if (m->last_sample()) {
      w.wait_for_acknowledgments(std::chrono::seconds(2));
      return app::kExitOk;
    }
  }
}

}  // namespace

int run_rtt(const RttOptions& o, RttResult* result) {
  if (o.echo) {
    return rtt_echo(o);
  }
  ProcessGroup pg;
  const std::set<std::string> shm_before = shm_files();
  std::vector<std::string> argv{self_exe(o.self_exe), "rtt", "--echo", "--domain",
                                std::to_string(o.domain_id)};
  if (!o.loopback) {
    argv.emplace_back("--default-profile");
  }
  int rc = 0;
  {
    transport::Participant part = app::make_participant(rtt_common(o), "rtt", kPing);
    transport::Writer<msg::AgentState> w = part.make_writer<msg::AgentState>({.max_instances = 1});
    transport::Reader<msg::AgentState> r = part.make_reader<msg::AgentState>({.max_instances = 4});
    pg.spawn("rtt echo", argv);
    if (!w.wait_matched(2, std::chrono::seconds(20)) ||
        !r.wait_matched(2, std::chrono::seconds(20))) {
      std::fprintf(stderr, "rtt: the echo process was not discovered on domain %d\n", o.domain_id);
      return app::kExitInternal;
    }
    const int warmup = 200;
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(o.samples));
    msg::AgentState m;
    m.version(msg::AGENT_STATE_VERSION);
    m.agent_id(kPing);
    for (int i = 0; i < warmup + o.samples; ++i) {
      m.tick(static_cast<std::uint64_t>(i));
      m.last_sample(i + 1 == warmup + o.samples);
      const auto t0 = Clock::now();
      while (!w.write(m)) {
      }
      std::optional<msg::AgentState> back;
      do {
        back = take_from(r, kEcho, std::chrono::seconds(2));
      } while (back && back->tick() != m.tick());
      if (!back) {
        std::fprintf(stderr, "rtt: no echo of sample %d within 2 s\n", i);
        rc = 1;
        break;
      }
      if (i >= warmup) {
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
    }
    const supervisor::Percentiles p = supervisor::percentiles(us);
    if (result != nullptr) {
      *result = RttResult{p.p50, p.p99, p.max, static_cast<int>(p.count)};
    }
    std::printf(
        "rtt: Fast DDS round trip between two processes (agent_state QoS, %s): p50 %.0f "
        "us, p99 %.0f us, max %.0f us over %zu samples\n",
        o.loopback ? "loopback profile" : "default profile", p.p50, p.p99, p.max, p.count);
    bool interrupted = false;
    while (!pg.all_done()) {
      if (pg.wait_any(std::chrono::seconds(5), &interrupted).empty() || interrupted) {
        pg.stop_all(std::chrono::seconds(1));
      }
    }
  }
  remove_stale_shm(shm_before);
  return rc;
}

namespace {

struct RunFigures {
  nlohmann::json timing;
  nlohmann::json processes;
  int rc = 0;
};

std::string scenarios_dir(const SwarmBenchOptions& o) {
  return o.scenarios_dir.empty() ? default_scenarios_dir() : o.scenarios_dir;
}

// A failed run (exit other than 0 and 3) throws, unless keep_failed and it wrote its run folder:
// then its figures are returned with its exit code (a --scale point past the machine's limit).
RunFigures fly(const SwarmBenchOptions& o, const std::string& scenario,
               const std::vector<std::string>& sets, app::TimeMode mode, double rate, int domain,
               const std::filesystem::path& out, bool keep_failed = false) {
  RunOptions r;
  r.common.scenario_path = scenarios_dir(o) + "/" + scenario + ".yaml";
  r.common.sets = sets;
  r.common.mode = mode;
  r.common.rate_hz = rate;
  r.common.domain_id = domain;
  r.common.loopback = true;
  r.out = out.string();
  r.force = true;
  r.plots = false;
  r.quiet = true;
  r.self_exe = o.self_exe;
  std::printf("swarm-bench: %s %s%s ...\n", app::to_string(mode), scenario.c_str(),
              rate > 0 ? (" at " + std::to_string(static_cast<int>(rate)) + " Hz").c_str() : "");
  std::fflush(stdout);
  RunFigures f;
  f.rc = run_swarm(r);
  std::error_code ec;
  const bool written = std::filesystem::exists(out / "summary.json", ec) &&
                       std::filesystem::exists(out / "processes.json", ec);
  if (f.rc != 0 && f.rc != 3 && !(keep_failed && written)) {
    throw std::runtime_error("skein run " + scenario + " failed (exit " + std::to_string(f.rc) +
                             ")");
  }
  f.timing = sim::read_json(out / "summary.json").value("timing", nlohmann::json::object());
  f.processes = sim::read_json(out / "processes.json");
  return f;
}

double num(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : -1.0;
}

// What a run's processes.json says of its processes: every process, and the agents alone.
struct ProcessFigures {
  double cpu_s_all = 0.0;  // every process's CPU [s]
  double wall_s = 0.0;     // the longest process [s]
  int agents = 0;
  double agent_cpu_s_sum = 0.0;
  double agent_cpu_percent_sum = 0.0;
  double agent_cpu_percent_max = 0.0;
  double agent_rss_max_mb = 0.0;
  double agent_pss_max_mb = 0.0;
  // The supervisor's (-1: none): its record grows with agents × ticks.
  double supervisor_rss_mb = -1.0;
  double supervisor_pss_mb = -1.0;
};

ProcessFigures process_figures(const nlohmann::json& processes) {
  ProcessFigures f;
  for (const nlohmann::json& p : processes) {
    f.cpu_s_all += num(p, "cpu_s");
    f.wall_s = std::max(f.wall_s, num(p, "wall_s"));
    const std::string name = p.at("name").get<std::string>();
    if (name == "supervisor") {
      f.supervisor_rss_mb = num(p, "max_rss_mb");
      f.supervisor_pss_mb = num(p, "max_pss_mb");
    }
    if (name.rfind("agent", 0) != 0) {
      continue;
    }
    ++f.agents;
    f.agent_cpu_s_sum += num(p, "cpu_s");
    f.agent_cpu_percent_sum += num(p, "cpu_percent");
    f.agent_cpu_percent_max = std::max(f.agent_cpu_percent_max, num(p, "cpu_percent"));
    f.agent_rss_max_mb = std::max(f.agent_rss_max_mb, num(p, "max_rss_mb"));
    f.agent_pss_max_mb = std::max(f.agent_pss_max_mb, num(p, "max_pss_mb"));
  }
  return f;
}

// One point of the cost curve: real time at o.scale_rate_hz with n agents.
nlohmann::json scale_point(const SwarmBenchOptions& o, int n, int domain,
                           const std::filesystem::path& out) {
  const RunFigures f = fly(
      o, "paper_preserved",
      {"formation.count=" + std::to_string(n), "time.duration_s=" + std::to_string(o.realtime_s)},
      app::TimeMode::kRealtime, o.scale_rate_hz, domain, out, true);
  if (f.rc != 0 && f.rc != 3) {
    std::printf("swarm-bench: %d agents: the run failed (exit %d); its figures are kept, marked\n",
                n, f.rc);
  }
  const ProcessFigures pf = process_figures(f.processes);
  const nlohmann::json age = f.timing.value("state_age_ms", nlohmann::json::object());
  // Agent-ticks the agents flew: every agent, every tick of the run (the CPU of start-up and
  // discovery is in it too: it is what an agent costs).
  const double agent_ticks = n * o.scale_rate_hz * o.realtime_s;
  const int missed = f.timing.value("missed_deadlines", -1);
  return {
      {"agents", n},
      {"rate_hz", o.scale_rate_hz},
      {"exit_code", f.rc},
      {"cpu_us_per_agent_tick", agent_ticks > 0 ? 1e6 * pf.agent_cpu_s_sum / agent_ticks : -1.0},
      {"cores", pf.wall_s > 0 ? pf.cpu_s_all / pf.wall_s : -1.0},
      {"state_age_ms_p99", num(age, "p99")},
      {"state_age_periods_p99",
       num(age, "p99") > 0 ? num(age, "p99") * o.scale_rate_hz / 1000.0 : -1.0},
      {"missed_deadlines", missed},
      {"missed_deadlines_percent", missed >= 0 ? 100.0 * missed / agent_ticks : -1.0},
      {"agent_max_rss_mb", pf.agent_rss_max_mb},
      {"agent_max_pss_mb", pf.agent_pss_max_mb},
      {"supervisor_max_rss_mb", pf.supervisor_rss_mb},
      {"supervisor_max_pss_mb", pf.supervisor_pss_mb},
      {"launch_to_first_tick_s", num(f.timing, "launch_to_first_tick_s")}};
}

// The median of xs (which it sorts); -1 when empty.
double median(std::vector<double>& xs) {
  if (xs.empty()) {
    return -1.0;
  }
  std::sort(xs.begin(), xs.end());
  const std::size_t m = xs.size() / 2;
  return xs.size() % 2 == 1 ? xs[m] : (xs[m - 1] + xs[m]) / 2.0;
}

double ratio(double a, double b) { return a > 0 && b > 0 ? a / b : -1.0; }

constexpr double kRawTimeoutS = 60.0;  // a raw process's discovery and its longest wait

std::string raw_failure(const nlohmann::json& raw) {
  const std::string f = raw.at("failed").get<std::string>();
  return f.empty() ? f : "  (raw: " + f + ")";
}

// One lockstep comparison, o.raw_rounds times in turn: Skein's run (flown by `fly_round`), then
// the bare program over as many ticks as that run flew. Taking them in turn puts both in the same
// minutes of this machine's drifting speed, and the median of the rounds' ratios is the figure
// (ticks/s; the CPU per tick of the roles' processes beside it: Skein's launcher, whose watcher
// runs in this process, is not counted, nor is anything of this process for raw).
nlohmann::json raw_lockstep(const SwarmBenchOptions& o, const char* label, int agents,
                            const std::function<RunFigures(int)>& fly_round) {
  const std::string self = self_exe(o.self_exe);
  const int domain = o.domain_id + 4;
  nlohmann::json rounds = nlohmann::json::array();
  std::vector<double> ratios, cpu_ratios;
  std::string line;
  // Per role over every round: CPU seconds and ticks, Skein's and raw's.
  std::map<std::string, double> skein_role_s, raw_role_s;
  double all_ticks = 0.0;
  for (int r = 0; r < o.raw_rounds; ++r) {
    const RunFigures s = fly_round(r);
    const double sk = num(s.timing, "ticks_per_s");
    const double wall = num(s.timing, "wall_s");
    const int ticks =
        sk > 0 && wall > 0 ? std::max(100, static_cast<int>(std::lround(sk * wall))) : 500;
    std::printf("swarm-bench: the raw program, %d agents, %d ticks ...\n", agents, ticks);
    std::fflush(stdout);
    const nlohmann::json raw = run_raw(self, agents, ticks, 0.0, domain, kRawTimeoutS);
    const double rw = num(raw, "ticks_per_s");
    const double sk_cpu_ms = 1e3 * process_figures(s.processes).cpu_s_all / ticks;
    const double raw_cpu_ms = 1e3 * num(raw, "cpu_s_all") / ticks;
    const double q = ratio(sk, rw);
    if (q > 0) {  // both measured: this round counts
      ratios.push_back(q);
      if (const double c = ratio(sk_cpu_ms, raw_cpu_ms); c > 0) {
        cpu_ratios.push_back(c);
      }
      all_ticks += ticks;
      for (const nlohmann::json& p : s.processes) {
        const std::string name = p.at("name").get<std::string>();
        skein_role_s[name.rfind("agent", 0) == 0 ? "agents" : name] += num(p, "cpu_s");
      }
      for (const auto& [role, cpu] : raw.at("cpu_s").items()) {
        raw_role_s[role] += cpu.get<double>();
      }
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%.0f/%.0f = %.2f%s", r == 0 ? "" : ", ", sk, rw, q,
                  raw_failure(raw).c_str());
    line += buf;
    rounds.push_back({{"skein_ticks_per_s", sk},
                      {"skein_cpu_ms_per_tick", sk_cpu_ms},
                      {"raw", raw},
                      {"raw_cpu_ms_per_tick", raw_cpu_ms},
                      {"ratio", q}});
  }
  const double lo = ratios.empty() ? -1.0 : *std::min_element(ratios.begin(), ratios.end());
  const double hi = ratios.empty() ? -1.0 : *std::max_element(ratios.begin(), ratios.end());
  const double med = median(ratios);
  const double cpu_med = median(cpu_ratios);
  std::printf("  %-30s median %.2f of raw (%.2f-%.2f); every process's CPU per tick %.2fx raw\n",
              label, med, lo, hi, cpu_med);
  std::printf("  %-30s Skein/raw ticks/s per round: %s\n", "", line.c_str());
  nlohmann::json by_role;
  std::string roles;
  for (const char* role : {"supervisor", "radar", "agents"}) {
    const double sk_ms = all_ticks > 0 ? 1e3 * skein_role_s[role] / all_ticks : -1.0;
    const double raw_ms = all_ticks > 0 ? 1e3 * raw_role_s[role] / all_ticks : -1.0;
    by_role[role] = {{"skein_cpu_ms_per_tick", sk_ms}, {"raw_cpu_ms_per_tick", raw_ms}};
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %.2f/%.2f", roles.empty() ? "" : ", ", role, sk_ms,
                  raw_ms);
    roles += buf;
  }
  std::printf("  %-30s Skein/raw CPU ms per tick: %s\n", "", roles.c_str());
  return {{"rounds", rounds}, {"cpu_ms_per_tick_by_role", by_role},
          {"ratio", med},     {"ratio_min", lo},
          {"ratio_max", hi},  {"cpu_per_tick_ratio", cpu_med}};
}

// --raw: the bare program beside Skein's runs, and Skein's figures as a ratio of it. Skein's
// 16-agent lockstep runs are flown here (paper_preserved with formation.count=16).
nlohmann::json raw_comparison(const SwarmBenchOptions& o, const RunFigures& rt,
                              const std::filesystem::path& work) {
  const std::string self = self_exe(o.self_exe);
  std::printf(
      "\nswarm-bench --raw (the bare program: the same processes, QoS and sample sizes, no "
      "guidance; target >= 0.9; %d rounds, Skein and raw in turn)\n",
      o.raw_rounds);
  std::fflush(stdout);
  const auto l5 = [&](int r) {
    return fly(o, "paper_split", {"time.duration_s=50"}, app::TimeMode::kLockstep, 0.0,
               o.domain_id + 1, work / ("l5-" + std::to_string(r)));
  };
  const auto l16 = [&](int r) {
    return fly(o, "paper_preserved", {"formation.count=16", "time.duration_s=30"},
               app::TimeMode::kLockstep, 0.0, o.domain_id + 5, work / ("l16-" + std::to_string(r)));
  };
  nlohmann::json report;
  report["lockstep_5"] = raw_lockstep(o, "lockstep, 5 agents", 5, l5);
  report["lockstep_16"] = raw_lockstep(o, "lockstep, 16 agents", 16, l16);
  const int rt_ticks = static_cast<int>(50.0 * o.realtime_s);
  const nlohmann::json raw_rt = run_raw(self, 5, rt_ticks, 50.0, o.domain_id + 4, kRawTimeoutS);
  const ProcessFigures pf = process_figures(rt.processes);
  const double skein_rt_us =
      pf.agents > 0 ? 1e6 * pf.agent_cpu_s_sum / (pf.agents * rt_ticks) : -1.0;
  const double rrt = num(raw_rt, "agent_process_cpu_us_per_tick");
  std::printf(
      "  real time 50 Hz, 5 agents      Skein %.0f us CPU per agent-tick, raw %.0f: %.2fx "
      "raw%s\n",
      skein_rt_us, rrt, ratio(skein_rt_us, rrt), raw_failure(raw_rt).c_str());
  report["realtime_50hz_5"] = {{"skein_agent_cpu_us_per_tick", skein_rt_us},
                               {"raw", raw_rt},
                               {"cpu_ratio", ratio(skein_rt_us, rrt)}};
  return report;
}

// One number of a point, NaN (a gap in the plot) where it is missing or negative (not measured).
double plotted(const nlohmann::json& p, const char* key) {
  const auto it = p.find(key);
  if (it == p.end() || !it->is_number() || it->get<double>() < 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return it->get<double>();
}

// The 6 panels of plot_scale: column of the .dat, title, y label, a target line (or none).
struct Panel {
  int column;
  const char* title;
  const char* ylabel;
  double target;  // NaN: none
};

int run_scale(const SwarmBenchOptions& o, const std::filesystem::path& work) {
  nlohmann::json points = nlohmann::json::array();
  for (const int n : o.scale) {
    // One after the other on one domain: run_swarm reaps a swarm before it returns.
    points.push_back(scale_point(o, n, o.domain_id + 1, work / ("n" + std::to_string(n))));
  }
  std::printf(
      "\nswarm-bench --scale: real time at %.0f Hz, %.0f s each, paper_preserved, loopback "
      "profile (targets: p99 <= 1.5 periods, < 1 %% missed)\n",
      o.scale_rate_hz, o.realtime_s);
  std::printf("  %6s %8s %7s %12s %9s %10s %8s %8s %8s %8s %12s\n", "agents", "us/tick", "cores",
              "p99 age ms", "periods", "missed %", "RSS MB", "PSS MB", "sup RSS", "sup PSS",
              "first tick s");
  for (const nlohmann::json& p : points) {
    std::printf(
        "  %6d %8.0f %7.2f %12.1f %9.2f %10.2f %8.1f %8.1f %8.1f %8.1f %12.2f%s\n",
        p.at("agents").get<int>(), p.at("cpu_us_per_agent_tick").get<double>(),
        p.at("cores").get<double>(), p.at("state_age_ms_p99").get<double>(),
        p.at("state_age_periods_p99").get<double>(), p.at("missed_deadlines_percent").get<double>(),
        p.at("agent_max_rss_mb").get<double>(), p.at("agent_max_pss_mb").get<double>(),
        p.at("supervisor_max_rss_mb").get<double>(), p.at("supervisor_max_pss_mb").get<double>(),
        p.at("launch_to_first_tick_s").get<double>(),
        p.at("exit_code").get<int>() == 0 ? "" : "  (run failed)");
  }
  if (!o.out.empty()) {
    sim::write_file_atomically(o.out, nlohmann::json{{"scale", points}}.dump(2) + "\n");
    std::printf("  written to %s\n", o.out.c_str());
  }
  if (!o.plot.empty()) {
    plot_scale(points, o.plot);
    std::printf("  plotted in %s\n", o.plot.c_str());
  }
  return app::kExitOk;
}

// The files --plot writes: the image, its data and its script.
std::vector<std::string> plot_files(const std::string& png) {
  return {png, png + ".dat", png + ".gp"};
}

}  // namespace

void plot_scale(const nlohmann::json& points, const std::string& png) {
  if (!points.is_array() || points.empty()) {
    throw std::invalid_argument(
        "no cost-curve points to plot (a --scale report has a non-empty "
        "\"scale\" array)");
  }
  std::ostringstream dat;
  dat << "# agents us_per_agent_tick cores p99_age_periods missed_percent rss_mb pss_mb "
         "first_tick_s failed supervisor_rss_mb supervisor_pss_mb\n";
  double rate = 0.0;
  int n_min = 0;
  int n_max = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const nlohmann::json& p = points[i];
    if (!p.is_object() || !p.contains("agents") || !p.at("agents").is_number_integer()) {
      throw std::invalid_argument("cost-curve point " + std::to_string(i) +
                                  " has no integer \"agents\"");
    }
    rate = plotted(p, "rate_hz");
    const int n = p.at("agents").get<int>();
    n_min = i == 0 ? n : std::min(n_min, n);
    n_max = i == 0 ? n : std::max(n_max, n);
    const auto put = [&](std::initializer_list<const char*> keys) {
      for (const char* key : keys) {
        const double v = plotted(p, key);
        dat << ' ' << (std::isnan(v) ? std::string("NaN") : std::to_string(v));
      }
    };
    dat << n;
    put({"cpu_us_per_agent_tick", "cores", "state_age_periods_p99", "missed_deadlines_percent",
         "agent_max_rss_mb", "agent_max_pss_mb", "launch_to_first_tick_s"});
    dat << ' ' << (p.value("exit_code", 0) != 0 ? 1 : 0);
    // After the failure flag: a report written before the supervisor was measured has none.
    put({"supervisor_max_rss_mb", "supervisor_max_pss_mb"});
    dat << '\n';
  }
  const std::filesystem::path path(png);
  const std::string dir = path.has_parent_path() ? path.parent_path().string() : ".";
  const std::string name = path.filename().string();
  const Panel panels[] = {
      {2, "CPU per agent-tick", "us", std::numeric_limits<double>::quiet_NaN()},
      {3, "cores in use, all processes", "cores", std::numeric_limits<double>::quiet_NaN()},
      {4, "p99 state age", "periods", 1.5},
      {5, "missed deadlines", "% of agent-ticks", 1.0},
      {6, "memory: the largest agent, the supervisor", "MB",
       std::numeric_limits<double>::quiet_NaN()},
      {8, "launch to first tick (discovery in it)", "s", std::numeric_limits<double>::quiet_NaN()},
  };
  std::ostringstream gp;
  gp << "# skein swarm-bench --scale: the cost curves against the swarm size (gnuplot " << name
     << ".gp renders " << name << " again)\n"
     << "set terminal pngcairo size 1500,900\nset output '" << name << "'\n"
     << "set datafile missing 'NaN'\nset grid\nset key top left\nset logscale x 2\n"
     << "set xlabel 'agents'\nset xrange [" << n_min / 1.25 << ":" << n_max * 1.25 << "]\n"
     << "set multiplot layout 2,3 title 'skein swarm-bench --scale, real time at "
     << (std::isnan(rate) ? std::string("?") : std::to_string(static_cast<int>(rate)))
     << " Hz (dashed: the target)'\n";
  const std::string data = "'" + name + ".dat'";
  for (const Panel& panel : panels) {
    // The state age spans one period to seconds when the swarm collapses: a log scale.
    gp << (panel.column == 4 ? "set logscale y\nset yrange [*:*]\n"
                             : "unset logscale y\nset yrange [0:*]\n");
    gp << "set title '" << panel.title << "'\nset ylabel '" << panel.ylabel << "'\n";
    gp << "plot " << data << " using 1:" << panel.column << " with linespoints lw 2 pt 7 title '"
       << (panel.column == 6 ? "RSS" : "measured") << "'";
    if (panel.column == 6) {
      gp << ", " << data << " using 1:7 with linespoints lw 2 pt 5 title 'PSS'"
         << ", " << data << " using 1:10 with linespoints lw 2 dt 3 pt 7 title 'supervisor RSS'"
         << ", " << data << " using 1:11 with linespoints lw 2 dt 3 pt 5 title 'supervisor PSS'";
    }
    gp << ", " << data << " using 1:($9 > 0 ? $" << panel.column
       << " : NaN) with points pt 2 ps 2.5 lc rgb 'black' title 'run failed'";
    if (!std::isnan(panel.target)) {
      gp << ", " << panel.target << " with lines dt 2 lc rgb 'red' title 'target'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  try {
    sim::write_file_atomically(png + ".dat", dat.str());
    sim::write_file_atomically(png + ".gp", gp.str());
    sim::run_gnuplot_script(dir, name + ".gp");
  } catch (...) {
    // Nothing half-written: gnuplot may have begun the image. (These are the files the caller
    // checked were new, or may be replaced.)
    std::error_code ec;
    for (const std::string& f : plot_files(png)) {
      std::filesystem::remove(f, ec);
    }
    throw;
  }
}

std::string default_scenarios_dir() {
  for (const char* dir : {SKEIN_SCENARIOS_INSTALL_DIR, SKEIN_SCENARIOS_SOURCE_DIR}) {
    if (std::filesystem::is_directory(dir)) {
      return dir;
    }
  }
  throw std::runtime_error(std::string("the project's scenarios are in neither ") +
                           SKEIN_SCENARIOS_INSTALL_DIR + " nor " + SKEIN_SCENARIOS_SOURCE_DIR +
                           ": give --scenarios DIR");
}

int run_swarm_bench(const SwarmBenchOptions& o) {
  if (!o.plot.empty() && o.scale.empty() && o.plot_from.empty()) {
    throw std::invalid_argument(
        "--plot draws the cost curves: give it with --scale N,... or "
        "--plot-from FILE");
  }
  if (!o.plot_from.empty() && (o.plot.empty() || !o.scale.empty() || o.raw || !o.out.empty())) {
    throw std::invalid_argument(
        "--plot-from FILE plots an earlier --scale report: give it with "
        "--plot PNG only");
  }
  if (!o.plot.empty()) {
    if (!sim::gnuplot_available()) {
      throw std::invalid_argument("--plot needs gnuplot: install the Debian package gnuplot-nox");
    }
    for (const std::string& f : plot_files(o.plot)) {
      sim::prepare_output_file(f, o.force);  // before minutes of measuring
    }
  }
  if (!o.plot_from.empty()) {
    nlohmann::json report;
    try {
      report = sim::read_json(o.plot_from);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());  // the user's file: bad input
    }
    if (!report.is_object() || !report.contains("scale")) {
      throw std::invalid_argument(o.plot_from +
                                  ": not a swarm-bench --scale report (no \"scale\")");
    }
    plot_scale(report.at("scale"), o.plot);
    std::printf("swarm-bench: plotted %s in %s\n", o.plot_from.c_str(), o.plot.c_str());
    return app::kExitOk;
  }
  if (!o.out.empty()) {
    sim::prepare_output_file(o.out, o.force);  // before a minute of measuring
  }
  const ScratchDir scratch("skein-swarm-bench");
  const std::filesystem::path& work = scratch.path();

  if (!o.scale.empty()) {
    return run_scale(o, work);
  }
  RttOptions ro;
  ro.domain_id = o.domain_id;
  ro.self_exe = o.self_exe;
  RttResult rtt;
  if (run_rtt(ro, &rtt) != 0) {
    return app::kExitInternal;
  }
  const RunFigures l5 = fly(o, "paper_split", {"time.duration_s=50"}, app::TimeMode::kLockstep, 0.0,
                            o.domain_id + 1, work / "l5");
  const RunFigures l9 = fly(o, "v9", {"time.duration_s=40"}, app::TimeMode::kLockstep, 0.0,
                            o.domain_id + 2, work / "l9");
  const RunFigures rt = fly(o, "paper_split", {"time.duration_s=" + std::to_string(o.realtime_s)},
                            app::TimeMode::kRealtime, 50.0, o.domain_id + 3, work / "rt");

  // Per agent process in real time: the mean and the largest over the agents.
  const ProcessFigures pf = process_figures(rt.processes);
  const double cpu_mean = pf.agents > 0 ? pf.agent_cpu_percent_sum / pf.agents : -1.0;
  const double hop_bound = rtt.p50_us > 0 ? 1e6 / (1.5 * rtt.p50_us) : -1.0;  // 3 hops = 1.5 RTT
  nlohmann::json report = {
      {"rtt_us", {{"p50", rtt.p50_us}, {"p99", rtt.p99_us}, {"max", rtt.max_us}}},
      {"three_hop_bound_ticks_per_s", hop_bound},
      {"lockstep_5_agents",
       {{"ticks_per_s", num(l5.timing, "ticks_per_s")},
        {"launch_to_first_tick_s", num(l5.timing, "launch_to_first_tick_s")},
        {"state_age_ms_p50", num(l5.timing.at("state_age_ms"), "p50")}}},
      {"lockstep_9_agents",
       {{"ticks_per_s", num(l9.timing, "ticks_per_s")},
        {"launch_to_first_tick_s", num(l9.timing, "launch_to_first_tick_s")}}},
      {"realtime_50hz_5_agents",
       {{"agent_cpu_percent_mean", cpu_mean},
        {"agent_cpu_percent_max", pf.agent_cpu_percent_max},
        {"agent_max_rss_mb", pf.agent_rss_max_mb},
        {"agent_max_pss_mb", pf.agent_pss_max_mb},
        {"missed_deadlines", rt.timing.value("missed_deadlines", -1)},
        {"state_age_ms_p50", num(rt.timing.at("state_age_ms"), "p50")},
        {"state_age_ms_p99", num(rt.timing.at("state_age_ms"), "p99")},
        {"launch_to_first_tick_s", num(rt.timing, "launch_to_first_tick_s")}}}};

  std::printf("\nswarm-bench (this machine, loopback profile; targets in brackets)\n");
  std::printf(
      "  Fast DDS round trip            p50 %.0f us, p99 %.0f us (3 hops/tick allow ~%.0f "
      "ticks/s)\n",
      rtt.p50_us, rtt.p99_us, hop_bound);
  std::printf("  lockstep, 5 agents             %.0f ticks/s  [>= 2000]\n",
              num(l5.timing, "ticks_per_s"));
  std::printf("  lockstep, 9 agents             %.0f ticks/s\n", num(l9.timing, "ticks_per_s"));
  std::printf("  launch -> first tick, 7 procs  %.2f s  [<= 1 s]   (9 agents, 11 procs: %.2f s)\n",
              num(l5.timing, "launch_to_first_tick_s"), num(l9.timing, "launch_to_first_tick_s"));
  std::printf(
      "  real time 50 Hz, per agent     CPU %.1f %% mean (%.1f %% max), RSS %.1f MB max "
      "[<= 20 MB], PSS %.1f MB max\n",
      cpu_mean, pf.agent_cpu_percent_max, pf.agent_rss_max_mb, pf.agent_pss_max_mb);
  std::printf("  real time 50 Hz, state age     p50 %.2f ms, p99 %.2f ms, %d missed deadlines\n",
              num(rt.timing.at("state_age_ms"), "p50"), num(rt.timing.at("state_age_ms"), "p99"),
              rt.timing.value("missed_deadlines", -1));
  if (o.raw) {
    report["raw"] = raw_comparison(o, rt, work);
  }
  if (!o.out.empty()) {
    sim::write_file_atomically(o.out, report.dump(2) + "\n");
    std::printf("  written to %s\n", o.out.c_str());
  }
  return app::kExitOk;
}

}  // namespace skein::launcher
