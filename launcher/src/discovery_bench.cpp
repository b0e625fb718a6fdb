#include "skein/launcher/discovery_bench.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "scratch_dir.hpp"

#include "skein/app/exit_codes.hpp"
#include "skein/app/role.hpp"
#include "skein/launcher/processes.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/transport/discovery.hpp"
#include "skein/transport/static_edp.hpp"

namespace skein::launcher {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// Now plus s seconds.
Clock::time_point after(double s) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

app::CommonOptions probe_common(const DiscoveryBenchOptions& o) {
  app::CommonOptions c;
  c.domain_id = o.domain_id;
  c.loopback = true;
  if (!o.probe_server.empty()) {
    c.discovery.server = true;
    c.discovery.address = o.probe_server;
  }
  return c;
}

// A probe's endpoints, as run_probe makes them (for the static endpoint discovery file).
std::vector<transport::StaticEndpoint> probe_endpoints() {
  using transport::TopicId;
  return {{TopicId::kAgentState, true},
          {TopicId::kAgentState, false},
          {TopicId::kGroupDecision, true},
          {TopicId::kGroupDecision, false},
          {TopicId::kEvent, true}};
}

// The static endpoint discovery file of probes 1..n (agents 1..n of the port plan).
std::string probes_static_xml(int n, int domain) {
  std::vector<transport::StaticParticipant> ps;
  for (int k = 1; k <= n; ++k) {
    const auto id = static_cast<std::uint32_t>(k);
    ps.push_back({.role = "agent",
                  .id = id,
                  .participant_id = *app::swarm_participant_id("agent", id),
                  .endpoints = probe_endpoints()});
  }
  transport::StaticEdpOptions so;
  so.domain_id = domain;
  so.profile = std::string(transport::kLoopbackProfile);
  return transport::static_edp_xml(ps, so);
}

const char* discovery_name(const DiscoveryBenchOptions& o) {
  return o.server ? "server" : o.static_edp ? "static" : "simple";
}

// One probe: an agent's participant (its fixed id, or Fast DDS's automatic one) with an agent's
// endpoints on agent_state, group_decision and event (probe_endpoints), and no data.
int run_probe(const DiscoveryBenchOptions& o) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the measuring side
  if (getppid() == 1) {
    return app::kExitInternal;
  }
  const auto n = static_cast<std::size_t>(o.probe_agents);
  const auto id = static_cast<std::uint32_t>(o.probe);
  try {
    transport::Participant part = [&] {
      if (o.probe_static.empty()) {
        return app::make_participant(probe_common(o), o.auto_ids ? "probe" : "agent", id);
      }
      transport::ParticipantOptions po;
      po.domain_id = o.domain_id;
      po.profile = std::string(transport::kLoopbackProfile);
      po.role = "agent";
      po.id = id;
      po.participant_id = app::swarm_participant_id("agent", id);
      po.static_edp_file = o.probe_static;
      po.unicast_discovery_ids = o.probe_agents + 2;
      return transport::Participant(po);
    }();
    auto state_w = part.make_writer<msg::AgentState>({.max_instances = 1});
    auto state_r =
        part.make_reader<msg::AgentState>({.max_instances = n + app::kUnknownInstanceHeadroom});
    auto decision_w = part.make_writer<msg::GroupDecision>({.max_instances = app::kGroupInstances});
    auto decision_r = part.make_reader<msg::GroupDecision>({.max_instances = app::kGroupInstances});
    auto event_w = part.make_writer<msg::Event>({});
    const Clock::time_point deadline = after(o.timeout_s);
    while (state_w.matched() < o.probe_agents || state_r.matched() < o.probe_agents) {
      if (Clock::now() > deadline) {
        std::fprintf(stderr, "probe %u: %d of %d state readers, %d of %d writers after %.0f s\n",
                     id, state_w.matched(), o.probe_agents, state_r.matched(), o.probe_agents,
                     o.timeout_s);
        return app::kExitInternal;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const std::filesystem::path file = std::filesystem::path(o.probe_dir) / std::to_string(id);
    {
      std::ofstream tmp(file.string() + ".tmp");
      tmp << steady_ns() << "\n";
    }
    std::filesystem::rename(file.string() + ".tmp", file);
    // Stay, so that the others keep matching us, until the measuring side stops us.
    for (;;) {
      pause();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "probe %u: %s\n", id, e.what());
    return app::kExitInternal;
  }
}

// user + system CPU of a running process so far [s]; 0 when it is gone.
double cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) {
    return 0.0;
  }
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double ticks = 0.0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14 || i == 15) {  // utime, stime
      ticks += std::stod(field);
    }
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double total_cpu_s(const ProcessGroup& pg) {
  double sum = 0.0;
  for (const Child& c : pg.children()) {
    if (c.running) {
      sum += cpu_s(c.pid);
    }
  }
  return sum;
}

nlohmann::json measure(const DiscoveryBenchOptions& o, int n, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::string self = o.self_exe.empty() ? self_exe_path() : o.self_exe;
  ProcessGroup pg;
  std::optional<transport::DiscoveryServer> server;
  std::string server_text;
  if (o.server) {
    const transport::ServerAddress at{"127.0.0.1", transport::default_server_port(o.domain_id)};
    server.emplace(o.domain_id, std::string(transport::kLoopbackProfile), at);
    server_text = at.text();
  }
  const std::filesystem::path static_file = dir / "static_edp.xml";
  if (o.static_edp) {  // written before the clock starts: a swarm's launcher knows it in advance
    sim::write_file_atomically(static_file.string(), probes_static_xml(n, o.domain_id));
  }
  const std::int64_t t0 = steady_ns();
  for (int k = 1; k <= n; ++k) {
    std::vector<std::string> argv{self,
                                  "discovery-bench",
                                  "--probe",
                                  std::to_string(k),
                                  "--probe-agents",
                                  std::to_string(n),
                                  "--probe-dir",
                                  dir.string(),
                                  "--domain",
                                  std::to_string(o.domain_id),
                                  "--timeout",
                                  std::to_string(o.timeout_s)};
    if (!server_text.empty()) {
      argv.insert(argv.end(), {"--probe-server", server_text});
    }
    if (o.auto_ids) {
      argv.emplace_back("--auto-ids");
    }
    if (o.static_edp) {
      argv.insert(argv.end(), {"--probe-static", static_file.string()});
    }
    pg.spawn("probe " + std::to_string(k), argv);
  }
  std::string failed;
  // Waits up to 100 ms for a probe to end (a failure: a probe only ends when stopped).
  const auto watch = [&pg, &failed] {
    bool interrupted = false;
    const std::string ended = pg.wait_any(std::chrono::milliseconds(100), &interrupted);
    if (interrupted) {
      throw std::runtime_error("interrupted");
    }
    if (!ended.empty()) {
      failed = ended + " exited " + std::to_string(ProcessGroup::exit_code(*pg.find(ended)));
    }
  };
  std::vector<std::optional<std::int64_t>> done_at(static_cast<std::size_t>(n));  // per probe
  int discovered = 0;
  const Clock::time_point deadline = after(o.timeout_s + 10.0);
  while (discovered < n && failed.empty() && Clock::now() < deadline) {
    watch();
    for (int k = 1; k <= n; ++k) {
      std::optional<std::int64_t>& t = done_at[static_cast<std::size_t>(k - 1)];
      std::int64_t ns = 0;
      if (!t && std::ifstream(dir / std::to_string(k)) >> ns) {
        t = ns;
        ++discovered;
      }
    }
  }
  std::optional<double> all_s;
  if (discovered == n) {
    std::int64_t last = t0;
    for (const std::optional<std::int64_t>& t : done_at) {
      last = std::max(last, *t);
    }
    all_s = static_cast<double>(last - t0) * 1e-9;
  }
  std::optional<double> idle_cores;
  if (all_s) {
    const double c0 = total_cpu_s(pg);
    const Clock::time_point i0 = Clock::now();
    const Clock::time_point until = after(o.idle_s);
    while (Clock::now() < until && failed.empty()) {
      watch();
    }
    idle_cores = (total_cpu_s(pg) - c0) / std::chrono::duration<double>(Clock::now() - i0).count();
  }
  pg.sample_memory();
  double pss_kb = 0.0;
  for (const Child& c : pg.children()) {
    pss_kb = std::max(pss_kb, static_cast<double>(c.max_pss_kb));
  }
  pg.stop_all(std::chrono::seconds(2));
  if (failed.empty() && discovered < n) {
    failed = "timed out";
  }
  nlohmann::json j = {{"agents", n},
                      {"discovery", discovery_name(o)},
                      {"participant_ids", o.auto_ids ? "automatic" : "fixed"},
                      {"discovered", discovered},
                      {"all_discovered_s", all_s ? nlohmann::json(*all_s) : nlohmann::json()},
                      {"idle_cores", idle_cores ? nlohmann::json(*idle_cores) : nlohmann::json()},
                      {"probe_max_pss_mb", pss_kb / 1024.0},
                      {"failed", failed}};
  return j;
}

}  // namespace

int run_discovery_bench(const DiscoveryBenchOptions& o) {
  if (o.probe > 0) {
    return run_probe(o);
  }
  if (!o.out.empty()) {
    sim::prepare_output_file(o.out, o.force);
  }
  const ScratchDir scratch("skein-discovery-bench");
  const std::filesystem::path& work = scratch.path();
  nlohmann::json points = nlohmann::json::array();
  bool all_ok = true;
  for (const int n : o.agents) {
    const nlohmann::json p = measure(o, n, work / ("n" + std::to_string(n)));
    all_ok = all_ok && p.at("failed").get<std::string>().empty();
    std::printf("discovery-bench: %3d agents (%s discovery, %s participant ids): ", n,
                discovery_name(o), o.auto_ids ? "automatic" : "fixed");
    if (p.at("all_discovered_s").is_null()) {
      std::printf("%d of %d discovered every probe (%s)\n", p.at("discovered").get<int>(), n,
                  p.at("failed").get<std::string>().c_str());
    } else {
      std::printf("all discovered after %.2f s; idle %.3f cores; probe PSS %.1f MB%s%s\n",
                  p.at("all_discovered_s").get<double>(), p.at("idle_cores").get<double>(),
                  p.at("probe_max_pss_mb").get<double>(),
                  p.at("failed").get<std::string>().empty() ? "" : "; then ",
                  p.at("failed").get<std::string>().c_str());
    }
    std::fflush(stdout);
    points.push_back(p);
  }
  if (!o.out.empty()) {
    sim::write_file_atomically(o.out, nlohmann::json{{"discovery", points}}.dump(2) + "\n");
  }
  return all_ok ? app::kExitOk : app::kExitInternal;
}

}  // namespace skein::launcher
