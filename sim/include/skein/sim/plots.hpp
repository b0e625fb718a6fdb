// Plots of a run like the paper's Figs. 6–9, rendered by gnuplot (pngcairo).
#pragma once

#include <string>

#include "skein/sim/run_record.hpp"

namespace skein::sim {

// True when an executable gnuplot is on PATH.
bool gnuplot_available();

// Writes into the existing folder dir the data files (*.dat) and scripts (plot_trajectory.gp,
// plot_distance.gp, and plot_altitude.gp for a run with altitude changes), then runs gnuplot on
// them, giving trajectory.png, distance.png (and altitude.png). The scripts and data are kept:
// `cd dir && gnuplot plot_trajectory.gp` re-renders. Throws std::runtime_error when gnuplot is
// not installed or fails (with its error output).
void render_plots(const std::string& dir, const RunRecord& rec);

// Runs gnuplot on script (a file name relative to dir) with dir as the working directory, for
// other plots (e.g. the Monte-Carlo summary). Throws std::runtime_error like render_plots().
void run_gnuplot_script(const std::string& dir, const std::string& script);

}  // namespace skein::sim
