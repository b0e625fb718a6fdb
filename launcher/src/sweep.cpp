#include "skein/launcher/sweep.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "skein/app/exit_codes.hpp"
#include "skein/app/role.hpp"
#include "skein/launcher/linked_sim.hpp"
#include "skein/launcher/net_hosts.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"

namespace skein::launcher {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kManifest = "sweep.json";

// The columns of one run's result, in sweep.csv order (after the parameters and the seed).
const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> kNames = {
      "min_obstacle_m", "min_inter_agent_m", "violations",     "max_slot_error_m", "time_to_goal_s",
      "decision_s",     "decision_shift_s",  "agreement_s",    "mismatch_ticks",   "false_losses",
      "delivery_ratio", "state_age_p50_s",   "state_age_p99_s"};
  return kNames;
}

struct Run {
  std::size_t scenario = 0;         // index into SweepOptions::scenarios
  std::vector<std::string> values;  // one per --vary key
  int seed = 1;
  std::string id;                      // file name stem, from the values and the seed
  std::vector<std::string> overrides;  // --set texts of this run
};

std::string safe(const std::string& text) {
  std::string out;
  for (char c : text)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return out;
}

std::string last_part(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// Every grid point × seed of every scenario, in grid order.
std::vector<Run> expand(const SweepOptions& o) {
  std::vector<std::vector<std::string>> points{{}};
  for (const auto& [key, values] : o.vary) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points) {
      for (const std::string& v : values) {
        next.push_back(p);
        next.back().push_back(v);
      }
    }
    points = std::move(next);
  }
  std::vector<Run> runs;
  for (std::size_t sc = 0; sc < o.scenarios.size(); ++sc) {
    for (const auto& p : points) {
      for (int seed = 1; seed <= o.seeds; ++seed) {
        Run r;
        r.scenario = sc;
        r.values = p;
        r.seed = seed;
        r.overrides = o.sets;
        for (std::size_t i = 0; i < p.size(); ++i) {
          r.overrides.push_back(o.vary[i].first + "=" + p[i]);
          r.id += safe(last_part(o.vary[i].first)) + "=" + safe(p[i]) + "_";
        }
        r.overrides.push_back("network.seed=" + std::to_string(seed));
        r.id += "seed=" + std::to_string(seed);
        runs.push_back(std::move(r));
      }
    }
  }
  return runs;
}

// The real-time engine's speed-up: its state ages (wall clock) times this are simulated seconds,
// the unit of the other engines' ages.
constexpr double kRealtimeSpeedup = 5.0;

// The worst agent's age [simulated s] from the timing report's wall-clock ages [ms].
double age_ms_to_s(const json& agents, const char* key, double speedup) {
  double worst = 0.0;
  for (const json& a : agents) worst = std::max(worst, a.value(key, 0.0) / 1e3 * speedup);
  return worst;
}

// The metrics every engine has, from a run's summary.
json common_metrics(const json& summary, double ref_decision_s) {
  const json& ov = summary.at("overall");
  json m;
  m["min_obstacle_m"] = ov.value("min_obstacle_distance_m", json());
  m["min_inter_agent_m"] = ov.value("min_inter_agent_distance_m", json());
  m["violations"] = ov.value("violations", 0);
  m["max_slot_error_m"] = ov.value("max_slot_error_m", json());
  m["time_to_goal_s"] = ov.value("time_to_goal_s", json());
  const json& av = summary.value("avoidance", json::array());
  if (!av.empty()) {
    m["decision_s"] = av.front().value("start_s", json());
    if (m["decision_s"].is_number() && ref_decision_s >= 0.0) {
      m["decision_shift_s"] = m["decision_s"].get<double>() - ref_decision_s;
    }
  }
  return m;
}

json fly_sim(const scenario::Scenario& s, double ref_decision_s) {
  LinkedStats st;
  const sim::RunRecord rec = fly_linked(s, &st);
  json m = common_metrics(sim::summarize(rec), ref_decision_s);
  m["agreement_s"] = st.longest_disagreement_s;
  m["mismatch_ticks"] = st.mismatch_ticks;
  m["false_losses"] = 0;  // the sim engine declares nobody lost (docs/network.md)
  m["delivery_ratio"] = st.states_sent == 0 ? 1.0
                                            : 1.0 - static_cast<double>(st.states_lost) /
                                                        static_cast<double>(st.states_sent);
  m["state_age_p50_s"] = st.age_quantile_s(0.5, s.dt);
  m["state_age_p99_s"] = st.age_quantile_s(0.99, s.dt);
  return m;
}

// The delivery ratio below the application, where something there measured it (null else):
// kernel, the agents' hosts' loss rule and tbf (network.json, from the kernel's counters); dds,
// the agents' shims ("agent N: dds link: R datagrams received, D dropped" in the run's log).
json below_app_delivery(app::LinkLayer layer, const std::string& dir) {
  if (layer == app::LinkLayer::kKernel) {
    const fs::path net = fs::path(dir) / "network.json";
    if (!fs::exists(net)) return json();
    const json j = sim::read_json(net);
    const json& rx = j.value("agent_receive_delivery", json());
    const json& tx = j.value("agent_tbf_delivery", json());
    if (!rx.is_number() && !tx.is_number()) return json();
    return (rx.is_number() ? rx.get<double>() : 1.0) * (tx.is_number() ? tx.get<double>() : 1.0);
  }
  if (layer == app::LinkLayer::kDds) {
    std::ifstream log(dir + ".log");
    static const std::regex line(R"(agent \d+: dds link: (\d+) datagrams received, (\d+) dropped)");
    double received = 0.0;
    double dropped = 0.0;
    for (std::string l; std::getline(log, l);) {
      std::smatch m;
      if (std::regex_search(l, m, line)) {
        received += std::stod(m[1].str());
        dropped += std::stod(m[2].str());
      }
    }
    return received > 0.0 ? json(1.0 - dropped / received) : json();
  }
  return json();
}

// A process engine: `skein run` as a child, then its summary.json.
json fly_process(const SweepOptions& o, const Run& r, const std::string& dir, int domain,
                 double ref_decision_s) {
  std::vector<std::string> args = {o.skein_exe,
                                   "run",
                                   o.scenarios[r.scenario],
                                   "--mode",
                                   o.engine == "lockstep" ? "lockstep" : "realtime",
                                   "--out",
                                   dir,
                                   "--force",
                                   "--no-plots",
                                   "--quiet",
                                   "--loopback",
                                   "--domain",
                                   std::to_string(domain)};
  if (o.engine == "realtime") {
    args.insert(args.end(), {"--speedup", app::number_text(kRealtimeSpeedup)});
  }
  if (o.layer != app::LinkLayer::kApp) {
    args.insert(args.end(), {"--link-layer", app::to_string(o.layer)});
  }
  if (o.layer == app::LinkLayer::kKernel) {  // hosts of their own instead of loopback
    const auto lo = std::find(args.begin(), args.end(), "--loopback");
    *lo = "--hosts";
    args.insert(std::next(lo), "per-process");
  }
  for (const std::string& s : r.overrides) args.insert(args.end(), {"--set", s});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    const std::string log = dir + ".log";
    if (std::FILE* f = std::freopen(log.c_str(), "w", stdout)) (void)f;
    ::dup2(::fileno(stdout), 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const fs::path summary = fs::path(dir) / "summary.json";
  if (!fs::exists(summary)) {
    throw std::runtime_error("sweep: " + dir + " has no summary.json (see " + dir + ".log)");
  }
  const json sj = sim::read_json(summary);
  json m = common_metrics(sj, ref_decision_s);
  const json agents = sj.value("timing", json::object()).value("agents", json::array());
  const double speedup = o.engine == "realtime" ? kRealtimeSpeedup : 1.0;
  m["state_age_p50_s"] = age_ms_to_s(agents, "state_age_ms_p50", speedup);
  m["state_age_p99_s"] = age_ms_to_s(agents, "state_age_ms_p99", speedup);
  // Agents reported lost (no fault is planned in a sweep): the agent column of events.csv's
  // agent_lost rows (its first five columns are never quoted).
  std::set<std::string> lost;
  std::ifstream ev(fs::path(dir) / "events.csv");
  std::string line;
  std::getline(ev, line);  // t_s,tick,event,group,agent,...
  while (std::getline(ev, line)) {
    std::istringstream row(line);
    std::string f[5];
    for (std::string& x : f) std::getline(row, x, ',');
    if (f[2] == "agent_lost") lost.insert(f[4]);
  }
  m["false_losses"] = lost.size();
  m["delivery_ratio"] = below_app_delivery(o.layer, dir);
  return m;
}

std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  return v.is_string() ? v.get<std::string>() : v.dump();
}

struct Point {
  std::size_t scenario = 0;
  std::vector<std::string> values;
  std::vector<const json*> runs;
};

double violation_rate(const Point& p) {
  int v = 0;
  for (const json* j : p.runs) v += j->value("violations", 0) > 0 ? 1 : 0;
  return static_cast<double>(v) / static_cast<double>(p.runs.size());
}

void write_tables(const SweepOptions& o, const std::vector<std::string>& names,
                  const std::vector<Run>& runs, const std::vector<json>& results,
                  std::vector<Point>& points) {
  std::ostringstream sweep;
  std::ostringstream pts;
  std::string head = "scenario";
  for (const auto& [key, values] : o.vary) head += "," + key;
  sweep << head << ",seed";
  pts << head << ",seeds,violation_rate";
  for (const std::string& m : metric_names()) {
    sweep << "," << m;
    pts << "," << m << "_mean," << m << "_min," << m << "_max";
  }
  sweep << "\n";
  pts << "\n";
  std::map<std::pair<std::size_t, std::vector<std::string>>, std::size_t> index;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    sweep << names[r.scenario];
    for (const std::string& v : r.values) sweep << "," << v;
    sweep << "," << r.seed;
    for (const std::string& m : metric_names()) sweep << "," << cell(results[i].value(m, json()));
    sweep << "\n";
    const auto key = std::make_pair(r.scenario, r.values);
    if (index.count(key) == 0) {
      index[key] = points.size();
      points.push_back(Point{r.scenario, r.values, {}});
    }
    points[index[key]].runs.push_back(&results[i]);
  }
  for (const Point& p : points) {
    pts << names[p.scenario];
    for (const std::string& v : p.values) pts << "," << v;
    pts << "," << p.runs.size() << "," << cell(violation_rate(p));
    for (const std::string& m : metric_names()) {
      double sum = 0.0;
      double lo = INFINITY;
      double hi = -INFINITY;
      int n = 0;
      for (const json* j : p.runs) {
        const json v = j->value(m, json());
        if (!v.is_number()) continue;
        const double x = v.get<double>();
        sum += x;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        ++n;
      }
      if (n == 0) {
        pts << ",,,";
      } else {
        pts << "," << cell(sum / n) << "," << cell(lo) << "," << cell(hi);
      }
    }
    pts << "\n";
  }
  sim::write_file_atomically((fs::path(o.out) / "sweep.csv").string(), sweep.str());
  sim::write_file_atomically((fs::path(o.out) / "points.csv").string(), pts.str());
}

double mean_of(const Point& p, const char* m) {
  double sum = 0.0;
  int n = 0;
  for (const json* j : p.runs) {
    const json v = j->value(m, json());
    if (v.is_number()) {
      sum += v.get<double>();
      ++n;
    }
  }
  return n == 0 ? NAN : sum / n;
}

// Pareto-minimal violating points: no other violating point is ≤ in every key (numerically).
std::vector<const Point*> breaking_points(const std::vector<Point>& points, std::size_t scenario) {
  std::vector<const Point*> bad;
  for (const Point& p : points) {
    if (p.scenario == scenario && violation_rate(p) > 0.0) bad.push_back(&p);
  }
  auto num = [](const std::string& v) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    return *end == '\0' ? x : NAN;  // a value that is not a number is comparable to nothing
  };
  auto le = [&](const Point& a, const Point& b) {  // a ≤ b in every key, and a ≠ b
    bool differ = false;
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      const double x = num(a.values[i]);
      const double y = num(b.values[i]);
      if (std::isnan(x) || std::isnan(y)) {
        if (a.values[i] != b.values[i]) return false;
        continue;
      }
      if (x > y) return false;
      differ = differ || x < y;
    }
    return differ;
  };
  std::vector<const Point*> out;
  for (const Point* p : bad) {
    if (std::none_of(bad.begin(), bad.end(), [&](const Point* q) { return le(*q, *p); })) {
      out.push_back(p);
    }
  }
  return out;
}

std::string describe(const SweepOptions& o, const Point& p) {
  std::string out;
  for (std::size_t i = 0; i < p.values.size(); ++i) {
    out += (i ? ", " : "") + o.vary[i].first + " = " + p.values[i];
  }
  return out.empty() ? "the base scenario" : out;
}

// The plots of one scenario: gnuplot data and scripts, rendered when plots are on.
void write_plots(const SweepOptions& o, const std::string& name, std::size_t sc,
                 const std::vector<Point>& points) {
  if (o.vary.empty()) return;
  const fs::path dir(o.out);
  std::map<std::string, std::vector<const Point*>> lines;  // by the second key's value
  for (const Point& p : points) {
    if (p.scenario != sc) continue;
    lines[o.vary.size() > 1 ? p.values[1] : std::string("all")].push_back(&p);
  }
  std::ostringstream dat;
  dat << "# " << o.vary[0].first << " min_obstacle_m_mean violation_rate agreement_s_mean\n";
  for (const auto& [line, ps] : lines) {
    dat << "\"" << (o.vary.size() > 1 ? last_part(o.vary[1].first) + " " + line : line) << "\"\n";
    for (const Point* p : ps) {
      dat << p->values[0] << " " << mean_of(*p, "min_obstacle_m") << " " << violation_rate(*p)
          << " " << mean_of(*p, "agreement_s") << "\n";
    }
    dat << "\n\n";
  }
  const std::string data = name + "_points.dat";
  sim::write_file_atomically((dir / data).string(), dat.str());
  const std::string x = o.vary[0].first;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600\nset key outside right\nset grid\n"
     << "set xlabel '" << x << "'\n"
     << "set output '" << name << "_min_separation.png'\n"
     << "set title '" << name << ": minimum obstacle distance (mean over seeds)'\n"
     << "set ylabel 'm'\n"
     << "plot for [i=0:" << lines.size() - 1 << "] '" << data
     << "' index i using 1:2 with linespoints title columnheader(1)\n"
     << "set output '" << name << "_agreement.png'\n"
     << "set title '" << name << ": longest disagreement of the group tables (mean over seeds)'\n"
     << "set ylabel 's'\n"
     << "plot for [i=0:" << lines.size() - 1 << "] '" << data
     << "' index i using 1:4 with linespoints title columnheader(1)\n";
  if (o.vary.size() > 1) {
    std::ostringstream heat;
    const auto& xs = o.vary[0].second;
    const auto& ys = o.vary[1].second;
    for (std::size_t yi = 0; yi < ys.size(); ++yi) {
      for (std::size_t xi = 0; xi < xs.size(); ++xi) {
        double rate = NAN;
        for (const Point& p : points) {
          if (p.scenario == sc && p.values[0] == xs[xi] && p.values[1] == ys[yi]) {
            rate = violation_rate(p);
          }
        }
        heat << xi << " " << yi << " " << rate << "\n";
      }
      heat << "\n";
    }
    sim::write_file_atomically((dir / (name + "_heat.dat")).string(), heat.str());
    gp << "set output '" << name << "_violation_rate.png'\n"
       << "set title '" << name << ": share of seeds with an R_p violation'\n"
       << "unset grid\nset xlabel '" << x << "'\nset ylabel '" << o.vary[1].first << "'\n"
       << "set cbrange [0:1]\nset xtics (";
    for (std::size_t i = 0; i < xs.size(); ++i) gp << (i ? ", " : "") << "'" << xs[i] << "' " << i;
    gp << ")\nset ytics (";
    for (std::size_t i = 0; i < ys.size(); ++i) gp << (i ? ", " : "") << "'" << ys[i] << "' " << i;
    gp << ")\nplot '" << name << "_heat.dat' using 1:2:3 with image notitle\n";
  }
  const std::string script = name + "_plots.gp";
  sim::write_file_atomically((dir / script).string(), gp.str());
  if (o.plots) sim::run_gnuplot_script(o.out, script);
}

// The folder: new, empty, or a sweep folder from an earlier call.
void prepare(const SweepOptions& o) {
  const fs::path dir(o.out);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw std::invalid_argument(o.out + " exists and is not a folder");
    }
    if (!fs::is_empty(dir, ec) && !fs::exists(dir / kManifest, ec)) {
      throw std::invalid_argument(o.out + " is not empty and is not a sweep folder (no " +
                                  kManifest + "): choose another --out");
    }
  }
  fs::create_directories(dir / "runs");
  json m;
  m["kind"] = "sweep";
  m["engine"] = o.engine;
  m["layer"] = app::to_string(o.layer);
  m["scenarios"] = o.scenarios;
  json vary = json::object();
  for (const auto& [k, v] : o.vary) vary[k] = v;
  m["vary"] = vary;
  m["seeds"] = o.seeds;
  m["sets"] = o.sets;
  sim::write_file_atomically((dir / kManifest).string(), m.dump(2) + "\n");
}

}  // namespace

std::pair<std::string, std::vector<std::string>> parse_vary(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == 0 || eq == std::string::npos || eq + 1 == text.size()) {
    throw std::invalid_argument("--vary '" + text +
                                "' is not KEY=V1,V2,… (e.g. --vary network.delay_s=0,0.05,0.1)");
  }
  std::vector<std::string> values;
  std::stringstream in(text.substr(eq + 1));
  for (std::string v; std::getline(in, v, ',');) {
    if (v.empty()) throw std::invalid_argument("--vary '" + text + "' has an empty value");
    values.push_back(v);
  }
  return {text.substr(0, eq), values};
}

int run_sweep(const SweepOptions& o) {
  if (o.engine != "sim" && o.engine != "lockstep" && o.engine != "realtime") {
    throw std::invalid_argument("--engine " + o.engine + ": use sim, lockstep or realtime");
  }
  if (o.layer != app::LinkLayer::kApp && o.engine == "sim") {
    throw std::invalid_argument(std::string("--layer ") + app::to_string(o.layer) +
                                " needs processes: --engine lockstep or realtime");
  }
  const std::vector<Run> runs = expand(o);
  // Every grid point must load before anything runs or is written.
  std::vector<std::string> names;
  std::vector<double> ref_decision(o.scenarios.size(), -1.0);
  std::vector<scenario::Scenario> loaded;  // each run's scenario, loaded once
  std::vector<std::string> hashes;
  loaded.reserve(runs.size());
  for (const Run& r : runs) {
    loaded.push_back(scenario::load_scenario(o.scenarios[r.scenario], r.overrides));
    hashes.push_back(scenario::scenario_hash(loaded.back()));
    if (o.layer == app::LinkLayer::kKernel && loaded.back().network.enabled) {
      try {
        (void)kernel_link_of(loaded.back().network);  // what the kernel cannot do: refused now
      } catch (const NetError& e) {
        throw std::invalid_argument(r.id + ": " + e.what());
      }
    }
  }
  for (std::size_t sc = 0; sc < o.scenarios.size(); ++sc) {
    scenario::Scenario base = scenario::load_scenario(o.scenarios[sc], o.sets);
    names.push_back(base.name);
    base.network = scenario::NetworkConfig{};  // the unimpaired run
    const json ref = sim::summarize(sim::Simulator(base).run());
    const json& av = ref.value("avoidance", json::array());
    if (!av.empty()) ref_decision[sc] = av.front().value("start_s", -1.0);
  }
  prepare(o);
  // Runs already done (same parameters, same resolved scenario) are read back.
  std::vector<json> results(runs.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path f = fs::path(o.out) / "runs" / names[runs[i].scenario] / (runs[i].id + ".json");
    std::error_code ec;
    if (fs::exists(f, ec)) {
      try {
        const json j = sim::read_json(f);
        if (j.value("scenario_hash", std::string()) == hashes[i] &&
            j.value("engine", std::string()) == o.engine &&
            j.value("layer", std::string("app")) == app::to_string(o.layer)) {
          results[i] = j;
          continue;
        }
      } catch (const std::runtime_error&) {
        // unreadable: flown again
      }
    }
    todo.push_back(i);
  }
  std::fprintf(stderr, "sweep: %zu runs (%zu done before), engine %s, link layer %s, %d job%s\n",
               runs.size(), runs.size() - todo.size(), o.engine.c_str(), app::to_string(o.layer),
               o.jobs, o.jobs == 1 ? "" : "s");
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex mu;
  std::string failure;
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2) != 0;
  auto progress = [&] {
    const std::size_t d = finished.load();
    // Not a terminal (a log): a line every 5 % instead of a bar redrawn after every run.
    const std::size_t step = std::max<std::size_t>(1, todo.size() / 20);
    if (!tty && d % step != 0 && d != todo.size()) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta =
        d == 0 ? 0.0 : el / static_cast<double>(d) * static_cast<double>(todo.size() - d);
    const std::size_t width = 30;
    const std::size_t fill = todo.empty() ? width : width * d / todo.size();
    std::fprintf(stderr,
                 tty ? "\r[%s%s] %zu/%zu runs, %.0f s, ETA %.0f s "
                     : "[%s%s] %zu/%zu runs, %.0f s, ETA %.0f s\n",
                 std::string(fill, '#').c_str(), std::string(width - fill, ' ').c_str(), d,
                 todo.size(), el, eta);
  };
  auto worker = [&](int slot) {
    for (;;) {
      const std::size_t t = next.fetch_add(1);
      if (t >= todo.size()) return;
      const Run& r = runs[todo[t]];
      try {
        const scenario::Scenario& s = loaded[todo[t]];
        const fs::path dir = fs::path(o.out) / "runs" / names[r.scenario];
        fs::create_directories(dir);
        json j = o.engine == "sim" ? fly_sim(s, ref_decision[r.scenario])
                                   : fly_process(o, r, (dir / r.id).string(), o.domain_base + slot,
                                                 ref_decision[r.scenario]);
        j["scenario_hash"] = hashes[todo[t]];
        j["engine"] = o.engine;
        j["layer"] = app::to_string(o.layer);
        j["overrides"] = r.overrides;
        sim::write_file_atomically((dir / (r.id + ".json")).string(), j.dump(1) + "\n");
        results[todo[t]] = std::move(j);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(mu);
        if (failure.empty()) failure = r.id + ": " + e.what();
        next = todo.size();
      }
      ++finished;
      const std::lock_guard<std::mutex> lock(mu);
      progress();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, o.jobs); ++j) pool.emplace_back(worker, j);
  for (std::thread& t : pool) t.join();
  std::fprintf(stderr, "\n");
  if (!failure.empty()) throw std::runtime_error("sweep stopped: " + failure);
  std::vector<Point> points;
  write_tables(o, names, runs, results, points);
  int rc = app::kExitOk;
  for (std::size_t sc = 0; sc < o.scenarios.size(); ++sc) {
    write_plots(o, names[sc], sc, points);
    const std::vector<const Point*> bp = breaking_points(points, sc);
    if (bp.empty()) {
      std::printf("%s: no violation at any grid point\n", names[sc].c_str());
      continue;
    }
    rc = app::kExitViolation;
    for (const Point* p : bp) {
      std::printf("%s: breaking point %s (violations in %.0f %% of the seeds, closest %.1f m)\n",
                  names[sc].c_str(), describe(o, *p).c_str(), 100.0 * violation_rate(*p),
                  mean_of(*p, "min_obstacle_m"));
    }
  }
  std::printf("sweep folder: %s (sweep.csv, points.csv%s)\n", o.out.c_str(),
              o.plots && !o.vary.empty() ? ", *_min_separation.png, *_agreement.png" : "");
  return rc;
}

}  // namespace skein::launcher
