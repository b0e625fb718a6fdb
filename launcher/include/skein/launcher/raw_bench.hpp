// `skein swarm-bench --raw`: the yardstick of "close to the limit". A bare program with the
// swarm's topology, QoS and sample sizes and no guidance: N agent processes, a radar relay and a
// sink (the supervisor's place), each on the participant id, profile and endpoints its Skein
// role has, through the same transport adapters (mailbox, wake signal). No receive gate, no
// guidance, no membership, no record: what remains is Fast DDS and the process layout.
//
//   barrier (lockstep): every agent writes its state of tick k, the relay answers with one frame
//     of tick k once it has every agent's, and an agent goes on to k + 1 when it has every
//     agent's state and the frame of k: ticks/s.
//   rate (real time): every agent writes a state every period and drains what came, the relay
//     writes a frame per tick it completes; CPU per agent and the age of the states received.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace skein::launcher {

struct RawPeerOptions {
  std::string role;  // "agent", "radar" (the relay) or "supervisor" (the sink)
  int id = 0;        // agent id, 1..agents
  int agents = 5;
  int ticks = 500;       // barrier: ticks to run; rate: ticks of rate_hz
  double rate_hz = 0.0;  // 0: barrier, else a fixed rate
  int domain_id = 94;
  std::string out_dir;  // an agent writes its figures to out_dir/<id>.json when done
  double timeout_s = 60.0;
};

// One raw peer (a hidden subcommand the measuring side starts); returns its exit code.
int run_raw_peer(const RawPeerOptions& o);

// Runs agents + 2 raw processes on domain_id until every agent finished `ticks`; returns
// {"agents", "mode", "ticks_per_s" (barrier: the slowest agent's), "agent_cpu_us_per_tick",
// "state_age_ms_p99" (rate), "cpu_s_all" (every process's CPU seconds), "cpu_s" (per role:
// "supervisor", "radar", "agents"), "failed"}.
nlohmann::json run_raw(const std::string& self_exe, int agents, int ticks, double rate_hz,
                       int domain_id, double timeout_s);

}  // namespace skein::launcher
