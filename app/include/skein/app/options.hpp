// The options every distributed role shares (agent, radar, supervisor, run, faults, inject):
// how they are parsed, and how the launcher passes them on to the processes it starts. Both
// directions live here, so that a new option cannot be parsed and then forgotten on the way to
// a child. Each option also reads an environment variable (SKEIN_DOMAIN, ...) when it is not
// given on the command line: that is how a container is configured (docker/entrypoint.sh).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace skein::app {

enum class TimeMode { kLockstep, kRealtime };
const char* to_string(TimeMode m);

// Where the scenario's link model acts: the receive gate and the agent's own view in lockstep
// (kApp), every datagram an agent's participant receives (kDds: datagram_shim.hpp), or each
// agent host's kernel (kKernel: skein run --hosts; the processes ignore the model).
enum class LinkLayer { kApp, kDds, kKernel };
const char* to_string(LinkLayer l);
// "app", "dds" or "kernel"; else CLI::ValidationError naming `option`.
LinkLayer link_layer_from(const std::string& option, const std::string& text);

// --discovery simple|server[=IP:PORT]|static[=FILE] (transport/discovery.hpp,
// transport/static_edp.hpp, docs/distributed.md#discovery---discovery).
struct Discovery {
  bool server = false;  // false: simple discovery (the default)
  std::string address;  // server: the server's "IP:PORT"; empty: `skein run` starts one itself
  // Static endpoint discovery from the XML file `static_file`; empty: `skein run` writes it.
  bool static_edp = false;
  std::string static_file;
  bool operator==(const Discovery&) const = default;
};
// "simple", "server", "server=10.0.0.1:11811", "static", "static=/tmp/x/static_edp.xml"
std::string to_string(const Discovery& d);
// "simple", "server", "server=IP:PORT" (the address checked), "static" or "static=FILE"; else
// CLI::ValidationError naming `option`.
Discovery discovery_from(const std::string& option, const std::string& text);

struct CommonOptions {
  std::string scenario_path;
  std::vector<std::string> sets;  // --set overrides
  TimeMode mode = TimeMode::kLockstep;
  double rate_hz = 0.0;          // > 0: step at this rate (sets time.dt_s = 1/rate for everyone)
  double speedup = 1.0;          // real time: wall clock runs this many times faster than sim time
  std::int64_t start_at_ns = 0;  // real time: tick 0 at this CLOCK_REALTIME instant; 0: agreed
  int domain_id = 0;
  bool loopback = false;  // the loopback-only participant profile (tests)
  bool shm = false;       // shared memory as well as UDP (the *_shm profiles)
  LinkLayer link_layer = LinkLayer::kApp;
  Discovery discovery;  // how participants find each other (default simple)
  // Heartbeat period of the writers that write every tick [s]; unset: per_tick_heartbeat_s()'s
  // default for the time mode (role.hpp).
  std::optional<double> heartbeat_s;
  double startup_timeout_s = 30.0;  // discovery wait before tick 0
  double stall_timeout_s = 20.0;    // a lockstep tick that waits longer is an error
  // DDS Security (docs/security.md): the PKI folder (skein pki init); empty: off.
  std::string secure_dir;
  // The identity of the PKI this process speaks as; empty: its role's (agent-<id>, radar,
  // supervisor; the launcher's watcher). Only skein inject sets it (--identity).
  std::string identity;
};

// Adds the shared options to a subcommand; the scenario is positional for run and faults,
// --scenario for the roles.
void add_common_options(CLI::App& c, CommonOptions& o, bool scenario_positional);
// Appends the overrides of a --link value to sets; throws CLI::ValidationError naming --link.
void add_link(std::vector<std::string>& sets, const std::string& value);
// The arguments that make add_common_options parse o again (--scenario form), for a child.
std::vector<std::string> to_args(const CommonOptions& o);

}  // namespace skein::app
