#include "skein/app/options.hpp"

#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

#include <CLI/CLI.hpp>

#include "skein/scenario/network.hpp"
#include "skein/transport/discovery.hpp"

namespace skein::app {

namespace {

std::string exact(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

void add_link(std::vector<std::string>& sets, const std::string& value) {
  try {
    for (std::string& o : scenario::link_overrides(value)) {
      sets.push_back(std::move(o));
    }
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--link", e.what());
  }
}

const char* to_string(TimeMode m) { return m == TimeMode::kRealtime ? "realtime" : "lockstep"; }

const char* to_string(LinkLayer l) {
  return l == LinkLayer::kDds ? "dds" : l == LinkLayer::kKernel ? "kernel" : "app";
}

LinkLayer link_layer_from(const std::string& option, const std::string& text) {
  for (const LinkLayer l : {LinkLayer::kApp, LinkLayer::kDds, LinkLayer::kKernel}) {
    if (text == to_string(l)) {
      return l;
    }
  }
  throw CLI::ValidationError(option, text + " is not one of app, dds, kernel");
}

std::string to_string(const Discovery& d) {
  if (d.static_edp) {
    return d.static_file.empty() ? "static" : "static=" + d.static_file;
  }
  if (!d.server) {
    return "simple";
  }
  return d.address.empty() ? "server" : "server=" + d.address;
}

Discovery discovery_from(const std::string& option, const std::string& text) {
  if (text == "simple") {
    return {};
  }
  if (text == "server") {
    Discovery d;
    d.server = true;
    return d;
  }
  if (text == "static") {
    Discovery d;
    d.static_edp = true;
    return d;
  }
  if (const std::string file_prefix = "static="; text.rfind(file_prefix, 0) == 0) {
    if (text.size() == file_prefix.size()) {
      throw CLI::ValidationError(option,
                                 "static= needs a file (or plain static: skein run "
                                 "writes one)");
    }
    Discovery d;
    d.static_edp = true;
    d.static_file = text.substr(file_prefix.size());
    return d;
  }
  const std::string prefix = "server=";
  if (text.rfind(prefix, 0) != 0) {
    throw CLI::ValidationError(
        option, text + " is not one of simple, server, server=IP:PORT, static, static=FILE");
  }
  try {
    Discovery d;
    d.server = true;
    d.address = transport::parse_server_address(text.substr(prefix.size())).text();
    return d;
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(option, e.what());
  }
}

void add_common_options(CLI::App& c, CommonOptions& o, bool scenario_positional) {
  (scenario_positional ? c.add_option("scenario", o.scenario_path, "Scenario YAML file")
                       : c.add_option("--scenario", o.scenario_path, "Scenario YAML file"))
      ->required()
      ->envname("SKEIN_SCENARIO");
  c.add_option("--set", o.sets,
               "Override a scenario key (every process must get the same); SKEIN_SET: several, "
               "separated by ';'")
      ->delimiter(';')
      ->envname("SKEIN_SET");
  c.add_option_function<std::string>(
      "--link", [&o](const std::string& v) { add_link(o.sets, v); },
      "Link model, as network.* overrides: --link delay_s=0.05,jitter_s=0.02,loss=0.1,seed=3 "
      "(docs/network.md)");
  c.add_option("--domain", o.domain_id, "DDS domain id, 0..101")
      ->check(CLI::Validator(
          [](const std::string& v) -> std::string {
            const bool ok = !v.empty() && v.size() <= 3 &&
                            v.find_first_not_of("0123456789") == std::string::npos &&
                            std::stoi(v) <= 101;
            return ok ? ""
                      : "DDS domain " + v + " is not an integer in 0..101 (--domain, SKEIN_DOMAIN)";
          },
          "0..101"))
      ->envname("SKEIN_DOMAIN");
  c.add_flag("--loopback", o.loopback, "Loopback-only transport profile (tests)")
      ->envname("SKEIN_LOOPBACK");
  c.add_flag("--shm", o.shm,
             "Shared memory as well as UDP: faster on one host, but a SIGKILLed process stalls "
             "its peers' writes (runs without faults only)");
  c.add_option_function<std::string>(
       "--link-layer",
       [&o](const std::string& v) { o.link_layer = link_layer_from("--link-layer", v); },
       "Where the link model acts: app (the receive gate; lockstep: each agent's view), "
       "dds (every datagram an agent's participant receives, DDS's own traffic too) or "
       "kernel (skein run --hosts per-process: its loss in each agent host's kernel)")
      ->envname("SKEIN_LINK_LAYER");
  c.add_option_function<std::string>(
       "--discovery",
       [&o](const std::string& v) { o.discovery = discovery_from("--discovery", v); },
       "simple (multicast, the default), or server=IP:PORT: every participant a Fast DDS "
       "Discovery Server client of the server there; plain server: skein run starts the "
       "server itself; static: STATIC endpoint discovery from a file skein run writes (with "
       "--loopback, without --secure)")
      ->envname("SKEIN_DISCOVERY");
  c.add_option("--startup-timeout", o.startup_timeout_s, "Discovery wait before tick 0 [s] (> 0)");
  c.add_option("--heartbeat-s", o.heartbeat_s,
               "Heartbeat period of the writers that write every tick [s] (default: in lockstep "
               "0.1, and 0.1 per 16 agents beyond 16, at most 1; 0.25 in real time; "
               "docs/distributed.md#heartbeats-per-time-mode)")
      ->check(CLI::Range(0.01, 10.0))
      ->envname("SKEIN_HEARTBEAT_S");
  c.add_option("--stall-timeout", o.stall_timeout_s,
               "Longest wait for one lockstep tick [s] (> 0)");
  c.add_option("--mode", o.mode,
               "Time mode: lockstep (deterministic, equals skein sim) or realtime (own clock, "
               "newest data)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, TimeMode>{{"lockstep", TimeMode::kLockstep},
                                          {"realtime", TimeMode::kRealtime}},
          CLI::ignore_case))
      ->envname("SKEIN_MODE");
  c.add_option("--rate", o.rate_hz,
               "Step rate [Hz]: sets time.dt_s = 1/rate for every process (default: the "
               "scenario's dt)")
      ->check(CLI::Range(10.0, 1000.0))
      ->envname("SKEIN_RATE");
  c.add_option("--speedup", o.speedup,
               "Real time: wall clock this many times faster than simulated time")
      ->check(CLI::Range(0.01, 1000.0))
      ->envname("SKEIN_SPEEDUP");
  c.add_option("--secure", o.secure_dir,
               "DDS Security with the PKI in this folder (skein pki init; docs/security.md): "
               "authenticated, encrypted, each process only what its permissions allow")
      ->envname("SKEIN_SECURE");
  c.add_option("--start-at-ns", o.start_at_ns,
               "Real time: tick 0 at this CLOCK_REALTIME instant [ns since the Unix epoch] "
               "(default: agreed by the agents at start)");
}

std::vector<std::string> to_args(const CommonOptions& o) {
  std::vector<std::string> a{"--scenario", o.scenario_path, "--domain",
                             std::to_string(o.domain_id)};
  if (o.loopback) {
    a.emplace_back("--loopback");
  }
  if (o.shm) {
    a.emplace_back("--shm");
  }
  if (o.link_layer != LinkLayer::kApp) {
    a.insert(a.end(), {"--link-layer", to_string(o.link_layer)});
  }
  // Always explicit: a child must not take SKEIN_DISCOVERY from the environment instead.
  a.insert(a.end(), {"--discovery", to_string(o.discovery)});
  a.insert(a.end(), {"--startup-timeout", exact(o.startup_timeout_s), "--stall-timeout",
                     exact(o.stall_timeout_s), "--mode", to_string(o.mode)});
  if (o.rate_hz > 0.0) {
    a.insert(a.end(), {"--rate", exact(o.rate_hz)});
  }
  if (o.heartbeat_s) {
    a.insert(a.end(), {"--heartbeat-s", exact(*o.heartbeat_s)});
  }
  if (o.mode == TimeMode::kRealtime) {
    a.insert(a.end(), {"--speedup", exact(o.speedup)});
    if (o.start_at_ns > 0) {
      a.insert(a.end(), {"--start-at-ns", std::to_string(o.start_at_ns)});
    }
  }
  if (!o.secure_dir.empty()) {
    a.insert(a.end(), {"--secure", o.secure_dir});
  }
  for (const std::string& s : o.sets) {
    a.insert(a.end(), {"--set", s});
  }
  return a;
}

}  // namespace skein::app
