// A start that does not move: when a role rebuilds its participant (app::StuckDiscovery: a
// discovery whose match counts stopped moving, with the clock given, so nothing here waits), and
// who discovers by unicast (app::unicast_discovery_ids).
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "skein/app/role.hpp"

namespace skein::app {
namespace {

using std::chrono::milliseconds;

// Secure, multicast discovery, 8 participants (5 agents, radar, supervisor, watcher): a 3 s grace.
const StuckDiscovery::Setup kMulticast{.secure = true, .multicast = true, .participants = 8};
const StuckDiscovery::Setup kPlain{.secure = false, .multicast = true, .participants = 8};
const StuckDiscovery::Setup kUnicast{.secure = true, .multicast = false, .participants = 8};
// Without security, by unicast or through a Discovery Server: no rebuild at all.
const StuckDiscovery::Setup kPlainUnicast{.secure = false, .multicast = false, .participants = 8};

TEST(StuckDiscovery, GivenSecureCountsThatStopMovingThenStuckAfterTheGraceAndNotBefore) {
  StuckDiscovery s(kMulticast, "agent 3", 0);
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(s.stuck("6 of 7", false, t0));
  EXPECT_FALSE(s.stuck("6 of 7", false, t0 + milliseconds(2900)));
  EXPECT_TRUE(s.stuck("6 of 7", false, t0 + milliseconds(3100)));
  EXPECT_EQ(s.why(),
            "rebuilding its participant (1 of 3): secure discovery stuck for 3 s at 6 of 7");
}

// The one-sided match of Fast DDS 2.9.1 without security
// (docs/known-problems.md#one-sided-matches).
TEST(StuckDiscovery, GivenPlainMulticastCountsThatStopMovingThenStuckAfterTheGraceToo) {
  StuckDiscovery s(kPlain, "agent 2", 0);
  const Clock::time_point t0 = Clock::now();
  const std::string at = "5 of 5 agent-state writers, 1 of 1 radar, 6 of 7 state readers matched";
  EXPECT_FALSE(s.stuck(at, false, t0));
  EXPECT_FALSE(s.stuck(at, false, t0 + milliseconds(2900)));
  EXPECT_TRUE(s.stuck(at, false, t0 + milliseconds(3100)));
  EXPECT_EQ(s.why(), "rebuilding its participant (1 of 3): discovery stuck for 3 s at " + at);
}

TEST(StuckDiscovery, GivenCountsThatMoveThenTheGraceStartsAgain) {
  StuckDiscovery s(kMulticast, "radar", 0);
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(s.stuck("4 of 7", false, t0));
  EXPECT_FALSE(s.stuck("5 of 7", false, t0 + milliseconds(2500)));
  EXPECT_FALSE(s.stuck("5 of 7", false, t0 + milliseconds(5000)));
  EXPECT_TRUE(s.stuck("5 of 7", false, t0 + milliseconds(5600)));
}

TEST(StuckDiscovery, GivenCompleteCountsOrPlainUnicastOrNoRebuildLeftThenNeverStuck) {
  const Clock::time_point t0 = Clock::now();
  StuckDiscovery complete(kMulticast, "agent 1", 0);
  EXPECT_FALSE(complete.stuck("7 of 7", true, t0));
  EXPECT_FALSE(complete.stuck("7 of 7", true, t0 + std::chrono::seconds(60)));
  StuckDiscovery plain(kPlainUnicast, "agent 1", 0);
  EXPECT_FALSE(plain.stuck("6 of 7", false, t0));
  EXPECT_FALSE(plain.stuck("6 of 7", false, t0 + std::chrono::seconds(60)));
  EXPECT_FALSE(StuckDiscovery::may_rebuild(kPlainUnicast));
  EXPECT_TRUE(StuckDiscovery::may_rebuild(kPlain));
  EXPECT_TRUE(StuckDiscovery::may_rebuild(kUnicast));  // forced by the test hook
  StuckDiscovery last(kMulticast, "agent 1", StuckDiscovery::kMaxRebuilds);
  EXPECT_FALSE(last.stuck("6 of 7", false, t0));
  EXPECT_FALSE(last.stuck("6 of 7", false, t0 + std::chrono::seconds(60)));
  StuckDiscovery second(kMulticast, "agent 1", StuckDiscovery::kMaxRebuilds - 1);
  EXPECT_FALSE(second.stuck("6 of 7", false, t0));
  EXPECT_TRUE(second.stuck("6 of 7", false, t0 + std::chrono::seconds(4)));
  EXPECT_EQ(second.why().rfind("rebuilding its participant (3 of 3)", 0), 0U) << second.why();
}

TEST(StuckDiscovery, GivenUnicastDiscoveryOrALargeSwarmThenNoRebuildOrALongerGrace) {
  const Clock::time_point t0 = Clock::now();
  StuckDiscovery unicast(kUnicast, "agent 1", 0);  // it does not race: never on its own
  EXPECT_FALSE(unicast.stuck("1 of 16", false, t0));
  EXPECT_FALSE(unicast.stuck("1 of 16", false, t0 + std::chrono::seconds(60)));
  // 19 participants (16 agents): 3 s + 0.5 s for each of the 11 beyond 8.
  StuckDiscovery large({.secure = true, .multicast = true, .participants = 19}, "agent 1", 0);
  EXPECT_DOUBLE_EQ(large.stuck_s(), 8.5);
  EXPECT_DOUBLE_EQ(StuckDiscovery::grace_s({.participants = 19}), 8.5);
  EXPECT_DOUBLE_EQ(StuckDiscovery::grace_s(kPlain), 3.0);
  EXPECT_FALSE(large.stuck("1 of 16", false, t0));
  EXPECT_FALSE(large.stuck("1 of 16", false, t0 + milliseconds(8400)));
  EXPECT_TRUE(large.stuck("1 of 16", false, t0 + milliseconds(8600)));
  EXPECT_NE(large.why().find("stuck for 8.5 s"), std::string::npos) << large.why();
}

TEST(StuckDiscovery, GivenTheTestHookThenOnlyTheNamedProcessRebuildsOnce) {
  setenv("SKEIN_TEST_REBUILD", "agent 2,supervisor", 1);
  const Clock::time_point t0 = Clock::now();
  StuckDiscovery named(kUnicast, "agent 2", 0);  // when complete, or after 1 s
  EXPECT_FALSE(named.stuck("6 of 7", false, t0));
  EXPECT_TRUE(named.stuck("6 of 7", false, t0 + milliseconds(1100)));
  EXPECT_NE(named.why().find("forced by SKEIN_TEST_REBUILD"), std::string::npos) << named.why();
  StuckDiscovery early(kMulticast, "supervisor", 0);
  EXPECT_TRUE(early.stuck("7 of 7", true, t0));
  StuckDiscovery again(kMulticast, "agent 2", 1);  // the rebuilt participant: not forced again
  EXPECT_FALSE(again.stuck("7 of 7", true, t0 + std::chrono::seconds(60)));
  StuckDiscovery other(kMulticast, "agent 21", 0);  // names match whole
  EXPECT_FALSE(other.stuck("7 of 7", true, t0 + std::chrono::seconds(60)));
  StuckDiscovery plain(kPlain, "supervisor", 0);  // without security, by multicast: forced too
  EXPECT_TRUE(plain.stuck("7 of 7", true, t0));
  StuckDiscovery unicast(kPlainUnicast, "supervisor", 0);  // where no rebuild can be: never
  EXPECT_FALSE(unicast.stuck("7 of 7", true, t0 + std::chrono::seconds(60)));
  unsetenv("SKEIN_TEST_REBUILD");
}

// When a start looks for gone agents (docs/network.md#gone): without security at once, ahead of
// a rebuild and whatever the other counts do, at most every 200 ms; with security only once
// the counts stood for the grace and no rebuild is due.
TEST(GoneLook, GivenPlainDiscoveryThenItLooksAheadOfARebuildEvery200Ms) {
  GoneLook look(kPlain);
  const Clock::time_point t0 = Clock::now();
  EXPECT_TRUE(look.due(/*rebuild_due=*/true, /*settled=*/false, t0));
  EXPECT_FALSE(look.due(false, false, t0 + milliseconds(150)));
  EXPECT_TRUE(look.due(false, false, t0 + milliseconds(250)));
  EXPECT_FALSE(look.due(true, true, t0 + milliseconds(400)));
  EXPECT_TRUE(look.due(true, true, t0 + milliseconds(460)));
}

// Two leases, or the stuck grace of a large swarm (66 participants: 64 agents).
TEST(GoneLook, GivenTheSwarmSizeThenGoneAfterTwoLeasesOrTheStuckGrace) {
  EXPECT_DOUBLE_EQ(gone_s(kPlain), kGoneS);
  EXPECT_DOUBLE_EQ(gone_s({.multicast = true, .participants = 19}), 8.5);
  EXPECT_DOUBLE_EQ(gone_s({.multicast = true, .participants = 66}), 32.0);
  EXPECT_EQ(gone_reason(8.5),
            "their participants are gone (left, or their leases expired, 8.5 s ago or more)");
}

TEST(GoneLook, GivenSecureDiscoveryThenARebuildAndTheGraceComeFirst) {
  GoneLook look(kMulticast);
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(look.due(/*rebuild_due=*/false, /*settled=*/false, t0));
  EXPECT_FALSE(look.due(true, true, t0 + milliseconds(300)));
  EXPECT_TRUE(look.due(false, true, t0 + milliseconds(600)));
  EXPECT_FALSE(look.due(false, true, t0 + milliseconds(700)));
  EXPECT_TRUE(look.due(false, true, t0 + milliseconds(900)));
}

}  // namespace
}  // namespace skein::app

namespace skein::app {
namespace {

scenario::Scenario agents(std::initializer_list<guidance::AgentId> ids) {
  scenario::Scenario s;
  for (const guidance::AgentId id : ids) {
    guidance::AgentSpec a;
    a.id = id;
    s.agents.push_back(a);
  }
  return s;
}

TEST(UnicastDiscovery, GivenSecureLoopbackThenTheSwarmsIdsAndTheHeadroomElseTheProfilesDiscovery) {
  CommonOptions o;
  o.loopback = true;
  o.secure_dir = "/pki";
  // Agent k has participant id 1 + k: ids 0..6 for agents 1..5, the watcher 7, and 8 more for
  // automatic ids.
  EXPECT_EQ(watcher_participant_id(agents({1, 2, 3, 4, 5})), 7);
  EXPECT_EQ(unicast_discovery_ids(o, agents({1, 2, 3, 4, 5}), "agent"), 8 + kAutomaticIdHeadroom);
  EXPECT_EQ(watcher_participant_id(agents({2, 9})), 11);
  EXPECT_EQ(unicast_discovery_ids(o, agents({2, 9}), "supervisor"), 12 + kAutomaticIdHeadroom);
  CommonOptions network = o;  // between hosts: multicast discovery, as the profile has it
  network.loopback = false;
  EXPECT_EQ(unicast_discovery_ids(network, agents({1, 2}), "agent"), 0);
  CommonOptions server = o;
  server.discovery.server = true;
  EXPECT_EQ(unicast_discovery_ids(server, agents({1, 2}), "agent"), 0);
  CommonOptions plain = o;  // without security only skein inject announces itself by unicast
  plain.secure_dir.clear();
  EXPECT_EQ(unicast_discovery_ids(plain, agents({1, 2}), "agent"), 0);
  EXPECT_EQ(unicast_discovery_ids(plain, agents({1, 2}), "inject"), 5 + kAutomaticIdHeadroom);
}

TEST(StuckDiscovery, GivenTheOptionsThenMulticastUnlessUnicastOrAServer) {
  CommonOptions o;
  o.loopback = true;
  EXPECT_TRUE(StuckDiscovery::setup_of(o, agents({1, 2, 3}), false).multicast);
  EXPECT_EQ(StuckDiscovery::setup_of(o, agents({1, 2, 3}), false).participants, 6U);
  CommonOptions server = o;
  server.discovery.server = true;
  EXPECT_FALSE(StuckDiscovery::setup_of(server, agents({1, 2, 3}), false).multicast);
  CommonOptions secure = o;  // --secure --loopback: by unicast
  secure.secure_dir = "/pki";
  EXPECT_FALSE(StuckDiscovery::setup_of(secure, agents({1, 2, 3}), true).multicast);
  CommonOptions fixed = o;  // --discovery static: by unicast
  fixed.discovery.static_edp = true;
  EXPECT_FALSE(StuckDiscovery::setup_of(fixed, agents({1, 2, 3}), false).multicast);
}

}  // namespace
}  // namespace skein::app
