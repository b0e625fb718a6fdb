// `skein run SCENARIO.yaml …`: starts the supervisor, the radar and N agents as separate
// processes on their own DDS domain, waits for them, stops everything cleanly (SIGINT/SIGTERM
// forwarded, no orphans, the shared-memory files of our killed processes removed) and returns
// the supervisor's verdict.
#pragma once

#include <string>
#include <vector>

#include "skein/app/role.hpp"
#include "skein/launcher/net_hosts.hpp"

namespace skein::launcher {

struct RunOptions {
  app::CommonOptions common;
  std::string out;
  bool force = false;
  bool plots = true;
  bool quiet = false;  // the supervisor prints no live status, events or summary
  std::string faults;  // a fault plan ("kill:4@30s,stop:1@25s+5s"), added to faults.plan
  std::string start_order = "default";  // default | agents-first | reverse | random
  int start_gap_ms = 0;                 // pause between two starts (makes the order matter)
  bool start_gap_given = false;         // --start-gap-ms given (else: kSecureStartGapMs, see there)
  // --secure without a folder: a PKI made for this run in a scratch folder, removed at the end.
  bool secure_throwaway = false;
  std::string self_exe;    // the skein binary (default /proc/self/exe)
  std::string hosts;       // "" (this machine's namespace), per-process or per-role (net_hosts.hpp)
  KernelLink kernel_link;  // --hosts: tbf and random loss on every host
};

// With DDS Security and discovery by multicast (not --loopback, where the swarm discovers by
// unicast: app::unicast_discovery_ids), the processes start this far apart unless
// --start-gap-ms says otherwise: Fast DDS 2.9.1 then leaves some endpoint pairs of participants
// whose handshakes overlap unmatched for good (docs/known-problems.md#secure-discovery-stalls).
inline constexpr int kSecureStartGapMs = 300;

int run_swarm(const RunOptions& o);

}  // namespace skein::launcher
