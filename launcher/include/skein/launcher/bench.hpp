// `skein rtt` and `skein swarm-bench`: the figures of the distributed swarm on this machine.
//
// rtt: the Fast DDS round trip between two processes on Skein's own agent_state QoS (reliable,
// transient local, manual liveliness), through the same reader mailbox and thread wake-up the
// agents use: the yardstick for lockstep speed (a lockstep tick costs at least one state hop and
// one radar round trip).
// swarm-bench: rtt, then `skein run` in lockstep for 5 and for 9 agents (ticks/s, launch → first
// tick), then real time at 50 Hz (CPU, RSS and PSS per agent process); prints one table and
// writes it as JSON.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skein/app/role.hpp"

namespace skein::launcher {

struct RttOptions {
  int domain_id = 90;
  bool loopback = true;
  int samples = 2000;
  bool echo = false;     // be the echo side (started by the measuring side)
  std::string self_exe;  // the skein binary (default /proc/self/exe)
};
struct RttResult {
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  int samples = 0;
};
// The measuring side starts the echo process itself; returns the exit code, fills *result.
int run_rtt(const RttOptions& o, RttResult* result);

struct SwarmBenchOptions {
  // The scenario files' folder; empty: the project's own (default_scenarios_dir()).
  std::string scenarios_dir;
  std::string out;           // JSON report (default: bench/results/swarm-<time>.json is not
                             // written; the table is printed)
  bool force = false;        // replace an existing report file
  int domain_id = 91;        // rtt on this domain, the runs on the next ones
  double realtime_s = 20.0;  // simulated (= wall) seconds of the 50 Hz real-time run
  std::string self_exe;
  // --scale: instead of the fixed figures, real time at scale_rate_hz with each of these swarm
  // sizes (paper_preserved with formation.count=N) for realtime_s, and a cost curve per N.
  std::vector<int> scale;
  double scale_rate_hz = 20.0;
  // --raw: also the bare program of raw_bench.hpp (lockstep barrier with 5 and 16 agents,
  // all-to-all at 50 Hz with 5), and Skein's figures as a ratio of it.
  bool raw = false;
  // --raw-rounds R: each lockstep comparison R times, Skein and raw in turn; the median ratio.
  int raw_rounds = 3;
  // --plot PNG: the cost curves of --scale against N, in one image (with its PNG.dat and PNG.gp
  // beside it: `gnuplot NAME.gp` in that folder renders it again). --plot-from JSON: plot the
  // points of an earlier --scale --out file instead of measuring.
  std::string plot;
  std::string plot_from;
};
int run_swarm_bench(const SwarmBenchOptions& o);

// Writes png (its folder must exist) with png + ".dat" and png + ".gp" beside it: the cost
// curves of the --scale points (the "scale" array of a --scale --out file) against N. Throws
// std::invalid_argument naming the problem for points that are not such an array, and
// std::runtime_error when gnuplot is missing or fails.
void plot_scale(const nlohmann::json& points, const std::string& png);

// The project's scenario folder: the installed one, else the source tree's (the build knows
// both); throws std::runtime_error naming both when neither exists.
std::string default_scenarios_dir();

}  // namespace skein::launcher
