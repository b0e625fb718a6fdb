// The shared options: what the launcher passes to a child parses back to the same options, and a
// container's environment sets them.
#include "skein/app/options.hpp"

#include <algorithm>
#include <cstdlib>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "skein/app/role.hpp"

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
  EXPECT_EQ(a.discovery, b.discovery);
  EXPECT_EQ(a.heartbeat_s, b.heartbeat_s);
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
  o.discovery = {
      .server = true, .address = "10.77.118.9:7405", .static_edp = false, .static_file = {}};
  o.heartbeat_s = 0.3;
  expect_same(parse(to_args(o)), o);
  CommonOptions defaults;
  defaults.scenario_path = "a.yaml";
  expect_same(parse(to_args(defaults)), defaults);
}

// The per-tick writers' heartbeat follows the time mode, and in lockstep the swarm's size, unless
// --heartbeat-s says otherwise; the swarm's roles have fixed participant ids (the port plan),
// others Fast DDS's automatic one.
TEST(Role, HeartbeatPerTimeModeAndSizeAndParticipantIdsPerRole) {
  CommonOptions o;
  EXPECT_EQ(per_tick_heartbeat_s(o, 5), std::nullopt);  // lockstep: the profiles' 100 ms
  EXPECT_EQ(per_tick_heartbeat_s(o, 16), std::nullopt);
  EXPECT_DOUBLE_EQ(per_tick_heartbeat_s(o, 48).value_or(0.0), 0.3);  // 100 ms per 16 agents
  EXPECT_DOUBLE_EQ(per_tick_heartbeat_s(o, 64).value_or(0.0), 0.4);
  EXPECT_DOUBLE_EQ(per_tick_heartbeat_s(o, 256).value_or(0.0), kLockstepHeartbeatMaxS);
  o.mode = TimeMode::kRealtime;
  EXPECT_EQ(per_tick_heartbeat_s(o, 5), kRealtimeHeartbeatS);
  EXPECT_EQ(per_tick_heartbeat_s(o, 64), kRealtimeHeartbeatS);
  o.heartbeat_s = 0.05;
  EXPECT_EQ(per_tick_heartbeat_s(o, 64), 0.05);
  o.mode = TimeMode::kLockstep;
  EXPECT_EQ(per_tick_heartbeat_s(o, 64), 0.05);
  EXPECT_THROW(parse({"--scenario", "a.yaml", "--heartbeat-s", "0"}), CLI::ValidationError);

  EXPECT_EQ(swarm_participant_id("supervisor", 0), 0);
  EXPECT_EQ(swarm_participant_id("radar", 0), 1);
  EXPECT_EQ(swarm_participant_id("agent", 1), 2);
  EXPECT_EQ(swarm_participant_id("agent", 256), 257);
  EXPECT_EQ(swarm_participant_id("launcher", 0), std::nullopt);
  EXPECT_EQ(swarm_participant_id("inject", 0), std::nullopt);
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

TEST(CommonOptions, GivenDiscoveryValuesWhenParsedThenSimpleServerOrItsAddress) {
  EXPECT_EQ(parse({"--scenario", "a.yaml"}).discovery, Discovery{});  // simple is the default
  EXPECT_EQ(parse({"--scenario", "a.yaml", "--discovery", "simple"}).discovery, Discovery{});
  EXPECT_EQ(parse({"--scenario", "a.yaml", "--discovery", "server"}).discovery,
            (Discovery{.server = true, .address = {}, .static_edp = false, .static_file = {}}));
  EXPECT_EQ(
      parse({"--scenario", "a.yaml", "--discovery", "server=127.0.0.1:11811"}).discovery,
      (Discovery{
          .server = true, .address = "127.0.0.1:11811", .static_edp = false, .static_file = {}}));
  EXPECT_EQ(to_string(Discovery{}), "simple");
  EXPECT_EQ(
      to_string(Discovery{.server = true, .address = {}, .static_edp = false, .static_file = {}}),
      "server");
  EXPECT_EQ(
      to_string(parse({"--scenario", "a.yaml", "--discovery", "server=10.0.0.1:7405"}).discovery),
      "server=10.0.0.1:7405");
  // Static endpoint discovery: plain (skein run writes the file) or with the file, both ways.
  const Discovery plain = parse({"--scenario", "a.yaml", "--discovery", "static"}).discovery;
  EXPECT_TRUE(plain.static_edp);
  EXPECT_FALSE(plain.server);
  EXPECT_EQ(plain.static_file, "");
  EXPECT_EQ(to_string(plain), "static");
  const Discovery file =
      parse({"--scenario", "a.yaml", "--discovery", "static=/tmp/x/static_edp.xml"}).discovery;
  EXPECT_TRUE(file.static_edp);
  EXPECT_EQ(file.static_file, "/tmp/x/static_edp.xml");
  EXPECT_EQ(to_string(file), "static=/tmp/x/static_edp.xml");
}

TEST(CommonOptions, GivenABadDiscoveryValueWhenParsedThenRefusedNamingIt) {
  const auto error_of = [](const std::string& v) -> std::string {
    try {
      parse({"--scenario", "a.yaml", "--discovery", v});
    } catch (const CLI::ParseError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(
      error_of("multicast")
          .find("multicast is not one of simple, server, server=IP:PORT, static, static=FILE"),
      std::string::npos)
      << error_of("multicast");
  EXPECT_NE(error_of("static=").find("static= needs a file"), std::string::npos)
      << error_of("static=");
  EXPECT_NE(error_of("server=").find("no port"), std::string::npos) << error_of("server=");
  EXPECT_NE(error_of("server=host:11811").find("'host' is not an IPv4 address"), std::string::npos);
  EXPECT_NE(error_of("server=1.2.3.4:99999").find("port '99999'"), std::string::npos);
  EXPECT_NE(error_of("server=1.2.3.4:99999").find("--discovery"), std::string::npos);
}

TEST(CommonOptions, GivenSkeinDiscoveryInTheEnvironmentThenItIsUsedUnlessTheCommandLineSaysOther) {
  setenv("SKEIN_DISCOVERY", "server=10.1.2.3:7405", 1);
  const CommonOptions from_env = parse({"--scenario", "a.yaml"});
  const CommonOptions from_cli = parse({"--scenario", "a.yaml", "--discovery", "simple"});
  unsetenv("SKEIN_DISCOVERY");
  EXPECT_EQ(
      from_env.discovery,
      (Discovery{
          .server = true, .address = "10.1.2.3:7405", .static_edp = false, .static_file = {}}));
  EXPECT_EQ(from_cli.discovery, Discovery{});
  // A child always gets its discovery explicitly, so that its environment cannot change it.
  const std::vector<std::string> args = to_args(from_cli);
  const auto it = std::find(args.begin(), args.end(), "--discovery");
  ASSERT_NE(it, args.end());
  EXPECT_EQ(*(it + 1), "simple");
}

}  // namespace
}  // namespace skein::app
