// The shared options: what the launcher passes to a child parses back to the same options, and a
// container's environment sets them.
#include "skein/app/options.hpp"

#include <cstdlib>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

namespace skein::app {
namespace {

CommonOptions parse(const std::vector<std::string>& args) {
  CLI::App app;
  CommonOptions o;
  add_common_options(app, o, false);
  std::vector<std::string> argv(args.rbegin(), args.rend());  // CLI11 takes them reversed
  app.parse(argv);
  return o;
}

void expect_same(const CommonOptions& a, const CommonOptions& b) {
  EXPECT_EQ(a.scenario_path, b.scenario_path);
  EXPECT_EQ(a.sets, b.sets);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.speedup, b.speedup);
  EXPECT_EQ(a.start_at_ns, b.start_at_ns);
  EXPECT_EQ(a.domain_id, b.domain_id);
  EXPECT_EQ(a.loopback, b.loopback);
  EXPECT_EQ(a.shm, b.shm);
  EXPECT_EQ(a.startup_timeout_s, b.startup_timeout_s);
  EXPECT_EQ(a.stall_timeout_s, b.stall_timeout_s);
}

TEST(CommonOptions, ToArgsParsesBackToTheSameOptions) {
  CommonOptions o;
  o.scenario_path = "scenarios/paper_split.yaml";
  o.sets = {"time.duration_s=60", "goal.position_m=[1500,0,0]"};
  o.mode = TimeMode::kRealtime;
  o.rate_hz = 1.0 / 0.03;  // not a short decimal: must survive exactly
  o.speedup = 2.5;
  o.start_at_ns = 1'700'000'000'123'456'789;
  o.domain_id = 42;
  o.loopback = true;
  o.shm = true;
  o.startup_timeout_s = 12.25;
  o.stall_timeout_s = 0.1;
  expect_same(parse(to_args(o)), o);
  CommonOptions defaults;
  defaults.scenario_path = "a.yaml";
  expect_same(parse(to_args(defaults)), defaults);
}

TEST(CommonOptions, TheEnvironmentConfiguresAContainer) {
  setenv("SKEIN_SCENARIO", "/opt/s.yaml", 1);
  setenv("SKEIN_DOMAIN", "7", 1);
  setenv("SKEIN_MODE", "realtime", 1);
  setenv("SKEIN_SET", "time.duration_s=60;obstacles.0.radius_m=35", 1);
  setenv("SKEIN_LOOPBACK", "1", 1);
  const CommonOptions o = parse({"--domain", "9"});  // the command line wins
  for (const char* v :
       {"SKEIN_SCENARIO", "SKEIN_DOMAIN", "SKEIN_MODE", "SKEIN_SET", "SKEIN_LOOPBACK"}) {
    unsetenv(v);
  }
  EXPECT_EQ(o.scenario_path, "/opt/s.yaml");
  EXPECT_EQ(o.domain_id, 9);
  EXPECT_EQ(o.mode, TimeMode::kRealtime);
  EXPECT_EQ(o.sets, (std::vector<std::string>{"time.duration_s=60", "obstacles.0.radius_m=35"}));
  EXPECT_TRUE(o.loopback);
}

}  // namespace
}  // namespace skein::app
