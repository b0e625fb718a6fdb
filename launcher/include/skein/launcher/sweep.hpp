// skein sweep: a grid of network impairments (or any scenario keys) × seeds, flown in one of the
// engines, with one row per run (sweep.csv), one per grid point (points.csv), plots, and the
// breaking point: the smallest impairments that produced a violation (docs/network.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "skein/app/options.hpp"

namespace skein::launcher {

struct SweepOptions {
  std::vector<std::string> scenarios;  // scenario files
  // --vary KEY=V1,V2,…: the grid's axes, in order (the first is the plots' x axis, the second
  // their lines).
  std::vector<std::pair<std::string, std::vector<std::string>>> vary;
  int seeds = 1;               // network.seed = 1..seeds at every grid point
  std::string engine = "sim";  // sim | lockstep | realtime
  // Process engines: where the link model acts (--link-layer of skein run): app, dds, or kernel
  // (every process on a host of its own, the link's loss in the agents' kernels; root).
  app::LinkLayer layer = app::LinkLayer::kApp;
  int jobs = 1;                   // runs at once
  std::string out;                // the sweep folder
  std::vector<std::string> sets;  // --set/--link overrides applied to every run
  bool plots = true;
  std::string skein_exe;  // this program, for the process engines
  int domain_base = 60;   // process engines: job j uses DDS domain domain_base + j
};

// Parses "KEY=V1,V2,…" (throws std::invalid_argument naming the text).
std::pair<std::string, std::vector<std::string>> parse_vary(const std::string& text);

// Runs the sweep; returns the exit code (app/exit_codes.hpp): 0, or 3 when a run had a violation.
// Bad input (a key or value a scenario refuses, a folder that is not a sweep folder) throws
// before any run: std::invalid_argument or scenario::ScenarioError.
int run_sweep(const SweepOptions& o);

}  // namespace skein::launcher
