// skein discovery-bench: how long N processes with an agent's endpoints take to discover each
// other on one host, and what they cost once idle (docs/distributed.md#discovery-against-n).
#pragma once

#include <string>
#include <vector>

namespace skein::launcher {

struct DiscoveryBenchOptions {
  std::vector<int> agents{5, 32};  // swarm sizes, one run each
  bool server = false;             // through a Discovery Server in this process (else simple)
  bool auto_ids = false;           // Fast DDS's automatic participant ids (the ceiling's cause)
  bool static_edp = false;  // STATIC endpoint discovery from a generated file (static_edp.hpp)
  int domain_id = 93;
  double timeout_s = 120.0;  // per swarm size: longest wait for every probe to discover all
  double idle_s = 5.0;       // then the probes' CPU over this long, discovered and idle
  std::string out;           // also write the figures to this JSON file
  bool force = false;
  std::string self_exe;
  // A probe (started by the measuring side): agent `probe` of `probe_agents`, writes the
  // steady-clock time it had discovered every probe into probe_dir/<probe>, then waits to be
  // stopped. 0: measure.
  int probe = 0;
  int probe_agents = 0;
  std::string probe_dir;
  std::string probe_server;  // IP:PORT of the server; empty: simple discovery
  std::string probe_static;  // the static endpoint discovery file; empty: simple
};

// The exit code: 0 when every probe of every size discovered every other within the timeout.
int run_discovery_bench(const DiscoveryBenchOptions& o);

}  // namespace skein::launcher
