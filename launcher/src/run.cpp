#include "skein/launcher/run.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "json_files.hpp"
#include "scratch_dir.hpp"

#include "skein/app/exit_codes.hpp"
#include "skein/launcher/fault_injector.hpp"
#include "skein/launcher/net_hosts.hpp"
#include "skein/launcher/processes.hpp"
#include "skein/security/pki.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/supervisor/supervisor_app.hpp"
#include "skein/transport/discovery.hpp"

namespace skein::launcher {
namespace {

struct Planned {
  std::string name;
  std::vector<std::string> argv;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

using Clock = std::chrono::steady_clock;

// How long a user's Discovery Server (--discovery server=ADDR) has to answer the launcher's probe.
constexpr std::chrono::milliseconds kServerProbeTimeout{5000};

// The kernel's counters of every impaired host (--host-rate-kbit, --host-loss, --link-layer
// kernel), printed and added to the run folder as network.json, before the hosts go. The
// delivery ratio is over the agents' hosts: datagrams that passed the loss rule / those that
// reached it, and what each host's tbf sent / offered.
void report_kernel_counters(const NetHosts& net, const std::string& out) {
  std::vector<HostCounters> counts;
  try {
    counts = net.counters();
  } catch (const NetError& e) {
    std::fprintf(stderr, "skein run: the kernel's counters: %s\n", e.what());
    return;
  }
  if (counts.empty()) {
    return;
  }
  nlohmann::json hosts = nlohmann::json::array();
  std::uint64_t received = 0, dropped = 0, sent = 0, tbf_dropped = 0;
  for (const HostCounters& c : counts) {
    hosts.push_back({{"host", c.host},
                     {"received", c.received},
                     {"loss_dropped", c.loss_dropped},
                     {"tbf_sent", c.tbf_sent},
                     {"tbf_dropped", c.tbf_dropped}});
    std::printf(
        "skein run: host %s: %llu datagrams in, %llu dropped by the loss rule; tbf sent "
        "%llu, dropped %llu\n",
        c.host.c_str(), static_cast<unsigned long long>(c.received),
        static_cast<unsigned long long>(c.loss_dropped),
        static_cast<unsigned long long>(c.tbf_sent),
        static_cast<unsigned long long>(c.tbf_dropped));
    if (c.host.rfind("agent", 0) == 0) {
      received += c.received;
      dropped += c.loss_dropped;
      sent += c.tbf_sent;
      tbf_dropped += c.tbf_dropped;
    }
  }
  nlohmann::json j = {{"hosts", hosts}};
  const auto ratio = [](std::uint64_t kept, std::uint64_t of) {
    return of == 0 ? nlohmann::json()
                   : nlohmann::json(static_cast<double>(kept) / static_cast<double>(of));
  };
  j["agent_receive_delivery"] = ratio(received - dropped, received);
  j["agent_tbf_delivery"] = ratio(sent, sent + tbf_dropped);
  const auto percent = [](const nlohmann::json& r) {
    if (!r.is_number()) {
      return std::string("-");
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * r.get<double>());
    return std::string(buf);
  };
  std::printf(
      "skein run: delivery on the agents' hosts: %s of %llu datagrams received kept, %s "
      "of %llu offered sent by tbf\n",
      percent(j["agent_receive_delivery"]).c_str(), static_cast<unsigned long long>(received),
      percent(j["agent_tbf_delivery"]).c_str(),
      static_cast<unsigned long long>(sent + tbf_dropped));
  add_json_to_run_folder(out, "network.json", j);
}

// Prints every process's CPU time and peak RSS and, when the run folder exists, writes them to
// its processes.json (atomically: a temporary file renamed into place).
void report_resources(const ProcessGroup& pg, const std::string& out) {
  nlohmann::json procs = nlohmann::json::array();
  int width = 12;
  for (const Child& c : pg.children()) {
    width = std::max(width, static_cast<int>(c.name.size()));
  }
  std::printf("%-*s %6s %8s %8s %8s %11s %11s\n", width, "process", "exit", "wall s", "CPU s",
              "CPU %", "max RSS MB", "max PSS MB");
  for (const Child& c : pg.children()) {
    const double wall = std::chrono::duration<double>(c.ended - c.started).count();
    const double rss_mb = static_cast<double>(c.max_rss_kb) / 1024.0;
    const int code = c.running ? -1 : ProcessGroup::exit_code(c);
    const double pss_mb = static_cast<double>(c.max_pss_kb) / 1024.0;
    std::printf("%-*s %6d %8.2f %8.2f %8.1f %11.1f %11.1f\n", width, c.name.c_str(), code, wall,
                c.cpu_s, wall > 0.0 ? 100.0 * c.cpu_s / wall : 0.0, rss_mb, pss_mb);
    procs.push_back({{"name", c.name},
                     {"pid", c.pid},
                     {"exit_code", code},
                     {"wall_s", wall},
                     {"cpu_s", c.cpu_s},
                     {"cpu_percent", wall > 0.0 ? 100.0 * c.cpu_s / wall : 0.0},
                     {"max_rss_mb", rss_mb},
                     {"max_pss_mb", pss_mb}});
  }
  std::fflush(stdout);
  add_json_to_run_folder(out, "processes.json", procs);
}

// Stops every process, the supervisor last and with time to write the run folder (plots
// included) from what it logged. An interrupt is passed on to the supervisor as SIGINT, so that
// its record says it was interrupted.
void stop_swarm(ProcessGroup& pg, bool interrupted = false) {
  if (interrupted) {
    for (const Child& c : pg.children()) {
      if (c.running && c.name.rfind("supervisor", 0) == 0) {
        pg.signal(c.name, SIGINT);
      }
    }
  }
  pg.stop_all(std::chrono::seconds(3), "supervisor", std::chrono::seconds(60));
}

// How long the other processes may take to end once the supervisor has written the run folder:
// each only waits for its last samples to be acknowledged (seconds at most). A process still
// running then is stuck on its way out; with DDS Security, Fast DDS 2.9.1 can deadlock there
// (docs/known-problems.md#secure-exit-deadlock). The run folder is complete, so the run keeps its
// exit status; the process table shows the signal.
constexpr auto kExitGrace = std::chrono::seconds(15);

void stop_stragglers(ProcessGroup& pg) {
  for (const Child& c : pg.children()) {
    if (c.running) {
      std::fprintf(stderr,
                   "skein run: %s still running %lld s after the supervisor wrote the run "
                   "folder: stopping it\n",
                   c.name.c_str(),
                   static_cast<long long>(
                       std::chrono::duration_cast<std::chrono::seconds>(kExitGrace).count()));
    }
  }
  pg.stop_all(std::chrono::seconds(3));
}

}  // namespace

int run_swarm(const RunOptions& opts) {
  RunOptions o = opts;
  if (!o.faults.empty()) {
    // --faults becomes part of the scenario (faults.plan), so every process and the hash agree.
    std::string list;
    for (const scenario::Fault& f :
         scenario::parse_fault_plan(o.faults, std::numeric_limits<int>::max())) {
      list += (list.empty() ? "[\"" : ", \"");
      list += f.text;
      list += '"';
    }
    list += ']';
    std::string set = "faults.plan=";
    set += list;
    o.common.sets.push_back(set);
  }
  const app::LoadedScenario ls = app::load(o.common);  // bad input: throws before anything starts
  // --secure: the PKI (given, or one for this run), checked for every process before any starts.
  std::optional<ScratchDir> throwaway_pki;
  if (o.secure_throwaway) {
    throwaway_pki.emplace("skein-pki");
    const std::filesystem::path dir = throwaway_pki->path() / "pki";
    std::uint32_t agents = 1;
    for (const guidance::AgentSpec& a : ls.s.agents) {
      agents = std::max(agents, a.id);
    }
    security::init_pki(dir, {.agents = agents});
    o.common.secure_dir = dir.string();
  }
  if (!o.common.secure_dir.empty()) {
    app::check_secure_options(o.common);  // throws std::invalid_argument
    for (const std::string& id : security::swarm_identities(app::agent_ids(ls.s))) {
      security::verify(security::files_of(o.common.secure_dir, id));  // throws, naming the file
    }
    if (!o.start_gap_given && app::unicast_discovery_ids(o.common, ls.s, "agent") == 0) {
      o.start_gap_ms = kSecureStartGapMs;
    }
  }
  // The supervisor's own check, made here before any process starts (and its parents created).
  supervisor::prepare_output(o.out, o.force, false, o.common.scenario_path);
  const std::string exe = o.self_exe.empty() ? self_exe_path() : o.self_exe;
  // The processes in their start order; their command lines are made once the network and the
  // discovery server are known (below).
  std::vector<std::string> names{"supervisor", "radar"};
  for (const guidance::AgentSpec& a : ls.s.agents) {
    names.push_back("agent " + std::to_string(a.id));
  }
  if (o.start_order == "agents-first") {
    std::rotate(names.begin(), names.begin() + 2, names.end());
  } else if (o.start_order == "reverse") {
    std::reverse(names.begin(), names.end());
  } else if (o.start_order == "random") {
    std::mt19937 rng(std::random_device{}());
    std::shuffle(names.begin(), names.end(), rng);
  } else if (o.start_order != "default") {
    std::fprintf(stderr, "error: --start-order %s: one of default, agents-first, reverse, random\n",
                 o.start_order.c_str());
    return app::kExitBadInput;
  }
  if (!o.common.discovery.server) {
    transport::check_no_ros_discovery_server();  // every process would refuse it: say so once
  }
  // --discovery server: the launcher's own server (plain `server`), or the user's (server=ADDR).
  const bool own_server = o.common.discovery.server && o.common.discovery.address.empty();
  // The launcher's own participants (the fault injector's, the discovery server) with --hosts
  // live on a host of their own.
  const bool launcher_host = !ls.s.faults.plan.empty() || own_server;
  app::check_static_options(o.common, !o.hosts.empty());  // throws std::invalid_argument
  if (o.common.discovery.server && !own_server && !o.hosts.empty()) {
    std::fprintf(stderr,
                 "error: --discovery server=%s with --hosts: the hosts' bridge reaches nothing "
                 "outside its test subnet; use --discovery server (the launcher then runs the "
                 "server on a host of its own)\n",
                 o.common.discovery.address.c_str());
    return app::kExitBadInput;
  }

  // --hosts: every process on a host of its own (or one per role), the launcher's own
  // participant (the fault injector's) too; the network goes when the run does, also after
  // Ctrl-C (the loop below stops the swarm, then this object is destroyed).
  std::optional<NetHosts> net;
  std::optional<HostLayout> layout;
  if (o.hosts.empty() && o.common.link_layer == app::LinkLayer::kKernel) {
    std::fprintf(stderr,
                 "error: --link-layer kernel acts on the hosts of --hosts: add --hosts "
                 "per-process\n");
    return app::kExitBadInput;
  }
  if (o.hosts.empty() && o.kernel_link.any()) {
    std::fprintf(stderr,
                 "error: --host-rate-kbit and --host-loss act on the hosts of --hosts: "
                 "add --hosts per-process or per-role\n");
    return app::kExitBadInput;
  }
  if (!o.hosts.empty()) {
    layout = parse_host_layout(o.hosts);
    if (!layout) {
      std::fprintf(stderr, "error: --hosts %s: one of per-process, per-role\n", o.hosts.c_str());
      return app::kExitBadInput;
    }
    if (o.common.loopback || o.common.shm) {
      std::fprintf(stderr,
                   "error: --hosts puts the processes on hosts of their own, reached "
                   "over the network: leave out %s\n",
                   o.common.loopback ? "--loopback" : "--shm");
      return app::kExitBadInput;
    }
    std::vector<std::string> hosts;
    for (const std::string& name : names) {
      const std::string h = host_of(name, *layout);
      if (std::find(hosts.begin(), hosts.end(), h) == hosts.end()) {
        hosts.push_back(h);
      }
    }
    if (launcher_host) {
      hosts.emplace_back("launcher");
    }
    // --link-layer kernel: the link's loss on each agent's host (the link model, like the
    // application's, impairs what agents receive); --host-* on every host.
    std::vector<KernelLink> links;
    try {
      if (o.common.link_layer == app::LinkLayer::kKernel) {
        if (*layout != HostLayout::kPerProcess) {
          throw NetError(
              "--link-layer kernel needs --hosts per-process: agents that share a "
              "host talk to each other inside it, past its interface");
        }
        const KernelLink agents = kernel_link_of(ls.s.network);
        for (const std::string& h : hosts) {
          KernelLink k = o.kernel_link;
          if (h.rfind("agent-", 0) == 0) {
            k.loss = 1.0 - (1.0 - k.loss) * (1.0 - agents.loss);
          }
          links.push_back(k);
        }
      }
      net.emplace(o.common.domain_id, hosts, o.kernel_link, links);
    } catch (const NetError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return app::kExitBadInput;
    }
    std::printf("skein run: %zu hosts in network namespaces on bridge %s, subnet 10.77.%d.0/23",
                hosts.size(), bridge_name(o.common.domain_id).c_str(), 2 * o.common.domain_id);
    if (o.kernel_link.rate_kbit > 0.0) {
      std::printf("; tbf %g kbit/s per host", o.kernel_link.rate_kbit);
    }
    if (o.kernel_link.loss > 0.0) {
      std::printf("; %g %% random loss on receive", 100.0 * o.kernel_link.loss);
    }
    if (o.common.link_layer == app::LinkLayer::kKernel) {
      std::printf("; the link's %g %% loss in every agent host's kernel",
                  100.0 * ls.s.network.defaults.loss);
    }
    std::printf("\n");
  }
  std::optional<transport::ServerAddress> server_at;
  if (own_server) {
    server_at = transport::ServerAddress{net ? net->address("launcher") : "127.0.0.1",
                                         transport::default_server_port(o.common.domain_id)};
    o.common.discovery.address = server_at->text();
  } else if (o.common.discovery.server) {
    // The user's server: it must answer before anything starts.
    const transport::ServerAddress at = transport::parse_server_address(o.common.discovery.address);
    if (!transport::discovery_server_answers(o.common.domain_id, app::participant_profile(o.common),
                                             at, kServerProbeTimeout)) {
      std::fprintf(stderr,
                   "error: --discovery server=%s: no Discovery Server answered there within %lld "
                   "s (is `fast-discovery-server -i 0 -l %s -p %u` running and reachable from "
                   "here?)\n",
                   at.text().c_str(), static_cast<long long>(kServerProbeTimeout.count() / 1000),
                   at.ip.c_str(), static_cast<unsigned>(at.port));
      return app::kExitBadInput;
    }
  }
  // --discovery static: the file describing every process of the swarm, written before any
  // starts, kept until the run ends (a restarted process reads it again).
  std::optional<ScratchDir> static_dir;
  if (o.common.discovery.static_edp && o.common.discovery.static_file.empty()) {
    static_dir.emplace("skein-static-edp");
    const std::filesystem::path file = static_dir->path() / "static_edp.xml";
    sim::write_file_atomically(file.string(),
                               app::swarm_static_xml(o.common, ls, !ls.s.faults.plan.empty()));
    o.common.discovery.static_file = file.string();
  }
  const std::vector<std::string> common = app::to_args(o.common);
  auto with = [&](std::vector<std::string> head) {
    head.insert(head.begin(), exe);
    head.insert(head.end(), common.begin(), common.end());
    return head;
  };
  // From here on: the launch whose first tick launch_to_first_tick_s measures.
  const std::int64_t launched_at = app::realtime_ns();
  Planned sup{"supervisor", with({"supervisor", "--out", o.out, "--launched-at-ns",
                                  std::to_string(launched_at)})};
  if (o.force) {
    sup.argv.emplace_back("--force");
  }
  if (!o.plots) {
    sup.argv.emplace_back("--no-plots");
  }
  if (o.quiet) {
    sup.argv.emplace_back("--quiet");
  }
  std::vector<Planned> plan;
  for (const std::string& name : names) {
    if (name == "supervisor") {
      plan.push_back(sup);
    } else if (name == "radar") {
      plan.push_back(Planned{name, with({"radar"})});
    } else {
      plan.push_back(Planned{name, with({"agent", "--id", name.substr(6)})});
    }
  }
  const std::set<std::string> shm_before = shm_files();
  int rc = 0;
  {
    ProcessGroup pg;
    if (net) {
      pg.set_netns([&net, &layout](const std::string& name) {
        return net->netns_path(host_of(name, *layout));
      });
    }
    if (net && launcher_host) {
      net->enter("launcher");  // its participants talk to the swarm from a host of its own
    }
    // After pg: its threads inherit the blocked SIGINT/SIGTERM, so Ctrl-C reaches pg.
    std::optional<transport::DiscoveryServer> server;
    if (server_at) {
      try {
        server.emplace(o.common.domain_id, app::participant_profile(o.common), *server_at);
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return app::kExitBadInput;
      }
    }
    if (o.common.discovery.static_edp) {
      std::printf("skein run: static endpoint discovery from %s\n",
                  o.common.discovery.static_file.c_str());
    }
    if (o.common.discovery.server) {
      std::printf("skein run: discovery through the Discovery Server at %s (%s)\n",
                  o.common.discovery.address.c_str(),
                  server ? (net ? "the launcher's, on host launcher" : "the launcher's") : "yours");
    }
    std::unique_ptr<FaultInjector> faults;
    if (!ls.s.faults.plan.empty()) {
      faults = std::make_unique<FaultInjector>(o.common, ls);  // throws for what it cannot do
      std::vector<std::string> again = sup.argv;
      again.emplace_back("--resume");
      faults->restartable("supervisor", std::move(again));
      for (const Planned& p : plan) {
        if (p.name.rfind("agent ", 0) == 0) {
          std::vector<std::string> argv = p.argv;
          argv.emplace_back("--rejoin");
          faults->restartable(p.name, std::move(argv));
        }
      }
    }
    std::printf(
        "skein run: %s (hash %s), %zu agents, %s at %g Hz%s, domain %d%s\n", ls.s.name.c_str(),
        ls.hash_text.c_str(), ls.s.agents.size(), app::to_string(o.common.mode), 1.0 / ls.s.dt,
        o.common.mode == app::TimeMode::kRealtime ? (" x" + fmt("%g", o.common.speedup)).c_str()
                                                  : "",
        o.common.domain_id,
        o.common.secure_dir.empty()
            ? ""
            : (", DDS Security (" +
               (throwaway_pki ? std::string("a PKI made for this run") : o.common.secure_dir) +
               ", starts " + std::to_string(o.start_gap_ms) + " ms apart)")
                  .c_str());
    std::fflush(stdout);
    for (const Planned& p : plan) {
      pg.spawn(p.name, p.argv);
      if (o.start_gap_ms > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(o.start_gap_ms));
      }
    }
    bool interrupted = false;
    auto last_memory_sample = Clock::now();
    std::optional<Clock::time_point> record_written;  // when the supervisor ended well
    while (!pg.all_done()) {
      if (record_written && Clock::now() - *record_written > kExitGrace) {
        stop_stragglers(pg);
        break;
      }
      const std::string ended =
          pg.wait_any(std::chrono::milliseconds(faults ? 5 : 500), &interrupted);
      if (faults) {
        faults->poll(pg);
      }
      if (Clock::now() - last_memory_sample > std::chrono::milliseconds(500)) {
        pg.sample_memory();
        last_memory_sample = Clock::now();
      }
      if (interrupted) {
        std::fprintf(stderr,
                     "skein run: interrupted: stopping every process (the supervisor last: it "
                     "writes the run folder with what it logged)\n");
        stop_swarm(pg, true);
        rc = 130;
        break;
      }
      if (ended.empty()) {
        continue;
      }
      const Child* c = pg.find(ended);
      const int code = ProcessGroup::exit_code(*c);
      if (faults && faults->affected(ended)) {
        std::printf("skein run: %s ended (exit %d) after its fault\n", ended.c_str(), code);
        std::fflush(stdout);
        continue;
      }
      if (ended == "supervisor" || ended == FaultInjector::restarted_name("supervisor")) {
        rc = code;
        if (code != 0 && code != 3) {
          std::fprintf(stderr, "skein run: the supervisor failed (exit %d): stopping the swarm\n",
                       code);
          stop_swarm(pg);
        } else {
          record_written = Clock::now();
        }
      } else if (code != 0) {
        std::fprintf(stderr, "skein run: %s failed (exit %d): stopping the swarm\n", ended.c_str(),
                     code);
        stop_swarm(pg);
        rc = 1;
      }
    }
    report_resources(pg, o.out);
    if (server) {
      std::printf("skein run: the Discovery Server at %s served %d participants\n",
                  server->address().text().c_str(), server->clients());
    }
    if (net) {
      report_kernel_counters(*net, o.out);
    }
    if (faults) {
      faults->print_report();
      add_json_to_run_folder(o.out, "faults.json", faults->report());
    }
  }
  const int removed = remove_stale_shm(shm_before);
  if (removed > 0) {
    std::printf("skein run: removed %d stale shared-memory files of this run's processes\n",
                removed);
  }
  return rc;
}

}  // namespace skein::launcher
