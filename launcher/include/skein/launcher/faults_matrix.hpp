// `skein faults SCENARIO.yaml`: the fault matrix. For every agent, killed at three moments
// (before, during and after the first avoidance manoeuvre, found by flying the scenario once in
// the reference simulator), flies the scenario as separate processes with that fault and prints
// one row per case: detection latency (SIGKILL → each survivor's agent_lost event, wall clock),
// reconfiguration (simulated time from the kill to the group's member_lost / leader_changed),
// the minimum separations, and the outcome (survivors at the goal, no violation, a new leader when
// the leader died), and the false losses: agent_lost reports of another agent than the one killed,
// radar_silent reports (the radar was never killed). Ends with detection latency p50/p99 and the
// false losses over the matrix. Writes faults.csv. --cpu-load N keeps N busy-looping processes
// running meanwhile, to test that a loaded machine gives no false loss.
#pragma once

#include <string>
#include <vector>

#include "skein/app/role.hpp"

namespace skein::launcher {

struct FaultsMatrixOptions {
  app::CommonOptions common;  // scenario, --set, domain (the first of ten it cycles through)
  std::string out;            // folder for faults.csv and the case run folders (kept with --keep)
  bool keep = false;          // keep every case's run folder
  bool force = false;         // replace a faults folder Skein wrote
  std::vector<std::string> agents;   // restrict to these agent ids (default all)
  std::vector<std::string> moments;  // restrict to before|during|after (default all three)
  int cpu_load = 0;                  // busy-looping processes kept running through the matrix
  std::string self_exe;
};

// 0 when every case passed, 3 when a case failed its outcome check, 2 bad input, 1 failure.
int run_faults_matrix(const FaultsMatrixOptions& o);

}  // namespace skein::launcher
