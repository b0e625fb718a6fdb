#include "skein/sim/plots.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "test_record.hpp"

#include "skein/sim/run_folder.hpp"

namespace skein::sim {
namespace {

namespace fs = std::filesystem;
using testing::fresh_path;
using testing::make_record;

bool is_png(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

std::size_t data_rows(const fs::path& p) {
  std::ifstream f(p);
  std::size_t n = 0;
  for (std::string l; std::getline(f, l);) {
    if (!l.empty() && l[0] != '#') ++n;
  }
  return n;
}

TEST(Plots, PlanarRunGivesTrajectoryAndDistance) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = fresh_path("plots_planar");
  write_run_folder(dir, make_record(), "name: synthetic\n");
  const fs::path d(dir);
  EXPECT_TRUE(is_png(d / "trajectory.png"));
  EXPECT_TRUE(is_png(d / "distance.png"));
  EXPECT_FALSE(fs::exists(d / "altitude.png"));
  for (const char* f : {"plot_trajectory.gp", "plot_distance.gp", "trajectory.dat", "distance.dat",
                        "obstacles.dat", "guard_circles.dat", "obstacle_tracks.dat", "goal.dat",
                        "avoid_start.dat", "avoid_end.dat", "splits.dat"}) {
    EXPECT_TRUE(fs::exists(d / f)) << f;
  }
  EXPECT_EQ(data_rows(d / "avoid_start.dat"), 3u);
  EXPECT_EQ(data_rows(d / "splits.dat"), 2u);
  EXPECT_EQ(data_rows(d / "obstacles.dat"), 2u);
  std::ifstream gp(d / "plot_trajectory.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("set size ratio -1"), std::string::npos);
  EXPECT_NE(script.find("'UAV 3'"), std::string::npos);
  EXPECT_NE(script.find("synthetic\\nsplit into 2 groups"), std::string::npos) << script;
}

TEST(Plots, ThreeDimensionalRunAddsAltitude) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = fresh_path("plots_3d");
  fs::create_directories(dir);
  render_plots(dir, make_record(/*three_d=*/true));
  EXPECT_TRUE(is_png(fs::path(dir) / "trajectory.png"));
  EXPECT_TRUE(is_png(fs::path(dir) / "distance.png"));
  EXPECT_TRUE(is_png(fs::path(dir) / "altitude.png"));
}

TEST(Plots, LongRunsAreDecimated) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  // One agent, 9000 ticks: at most about 2000 points in the data files.
  RunRecord rec;
  rec.scenario = testing::make_scenario();
  rec.scenario.agents.resize(1);
  for (std::uint64_t tick = 0; tick < 9000; ++tick) {
    AgentTickRecord r;
    r.tick = tick;
    r.t = 0.01 * static_cast<double>(tick);
    r.id = 1;
    r.state.p_W = Eigen::Vector3d(20.0 * r.t, 10.0, 0.0);
    rec.states.push_back(r);
    guidance::AgentSnapshot a;
    a.id = 1;
    a.state = r.state;
    rec.separations.push_back(measure_separations(tick, r.t, {a}, rec.scenario.obstacles));
  }
  rec.end_time = 90.0;
  rec.ticks = 9000;
  const std::string dir = fresh_path("plots_long");
  fs::create_directories(dir);
  render_plots(dir, rec);
  EXPECT_LE(data_rows(fs::path(dir) / "trajectory.dat"), 2002u);
  EXPECT_GE(data_rows(fs::path(dir) / "trajectory.dat"), 1500u);
  EXPECT_LE(data_rows(fs::path(dir) / "distance.dat"), 2003u);
  EXPECT_TRUE(is_png(fs::path(dir) / "distance.png"));
}

TEST(Plots, GnuplotFailureIsReportedWithItsOutput) {
  // A stand-in gnuplot on PATH that complains and fails.
  const std::string bin = fresh_path("fake_gnuplot_bin");
  fs::create_directories(bin);
  {
    std::ofstream f(fs::path(bin) / "gnuplot");
    f << "#!/bin/sh\necho \"line 7: undefined variable: frobnicate\" >&2\nexit 3\n";
  }
  fs::permissions(fs::path(bin) / "gnuplot", fs::perms::owner_all);
  const char* old = std::getenv("PATH");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("PATH", (bin + ":" + saved).c_str(), 1);
  const std::string dir = fresh_path("plots_fake");
  fs::create_directories(dir);
  std::string message;
  try {
    render_plots(dir, make_record());
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_NE(message.find("frobnicate"), std::string::npos) << message;
  EXPECT_NE(message.find("exit status 3"), std::string::npos) << message;
  EXPECT_NE(message.find("plot_trajectory.gp"), std::string::npos) << message;
}

TEST(Plots, NoGnuplotOnPath) {
  const char* old = std::getenv("PATH");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("PATH", "/nonexistent-skein-test", 1);
  const bool available = gnuplot_available();
  std::string message;
  try {
    run_gnuplot_script(fresh_path("no_gnuplot_script"), "x.gp");
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(available);
  EXPECT_NE(message.find("gnuplot not found: install the Debian package gnuplot-nox"),
            std::string::npos)
      << message;
}

TEST(Plots, RunGnuplotScriptInFolder) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = fresh_path("own_script");
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / "mine.gp")
      << "set terminal pngcairo size 200,100\nset output 'mine.png'\nplot x\n";
  run_gnuplot_script(dir, "mine.gp");
  EXPECT_TRUE(is_png(fs::path(dir) / "mine.png"));
  std::ofstream(fs::path(dir) / "bad.gp") << "plot frobnicate(x)\n";
  try {
    run_gnuplot_script(dir, "bad.gp");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("frobnicate"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace skein::sim
