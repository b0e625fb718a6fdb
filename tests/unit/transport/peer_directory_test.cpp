// transport::PeerDirectory: which participants a process discovered, over its participants'
// rebuilds, and since when one that was there is gone (the rule that a discovery stops waiting
// for a dead agent: app::all_gone).
#include "skein/transport/peer_directory.hpp"

#include <chrono>

#include <gtest/gtest.h>

namespace skein::transport {
namespace {

using namespace std::chrono_literals;
using Clock = PeerDirectory::Clock;

TEST(PeerDirectory, GivenAParticipantThatLeftThenItIsGoneSinceThenUntilDiscoveredAgain) {
  PeerDirectory d;
  const Clock::time_point t0 = Clock::now();
  const PeerDirectory::Observer me = d.join();
  EXPECT_FALSE(d.gone_s("skein/agent/3", t0).has_value()) << "never discovered: not gone";
  d.discovered(me, "skein/agent/3", "g3");
  d.discovered(me, "skein/agent/2", "g2");
  EXPECT_FALSE(d.gone_s("skein/agent/3", t0).has_value());
  d.removed(me, "g3", t0);
  d.removed(me, "g-unknown", t0);  // never discovered: nothing
  EXPECT_DOUBLE_EQ(d.gone_s("skein/agent/3", t0 + 5s).value(), 5.0);
  EXPECT_FALSE(d.gone_s("skein/agent/2", t0 + 5s).has_value());
  d.removed(me, "g3", t0 + 3s);  // a second report keeps the first time
  EXPECT_DOUBLE_EQ(d.gone_s("skein/agent/3", t0 + 5s).value(), 5.0);
  d.discovered(me, "skein/agent/3", "g3b");  // restarted: there again
  EXPECT_FALSE(d.gone_s("skein/agent/3", t0 + 6s).has_value());
}

// A rebuilt agent's new participant discovered before its old one's going away is read: the
// name stays there.
TEST(PeerDirectory, GivenTwoParticipantsOfOneNameThenItIsGoneOnlyWhenBothAre) {
  PeerDirectory d;
  const Clock::time_point t0 = Clock::now();
  const PeerDirectory::Observer me = d.join();
  d.discovered(me, "skein/agent/4", "old");
  d.discovered(me, "skein/agent/4", "new");
  d.removed(me, "old", t0);
  EXPECT_FALSE(d.gone_s("skein/agent/4", t0 + 9s).has_value());
  d.removed(me, "new", t0 + 1s);
  EXPECT_DOUBLE_EQ(d.gone_s("skein/agent/4", t0 + 9s).value(), 8.0);
}

// This process rebuilt its participant: what only the closed one had discovered is gone from
// the close on (a dead peer is never discovered again), unless the new participant discovers it
// again (a live peer, within about a second), or another participant of this process has it.
TEST(PeerDirectory, GivenAClosedParticipantThenWhatOnlyItSawIsGoneUntilSeenAgain) {
  PeerDirectory d;
  const Clock::time_point t0 = Clock::now();
  const PeerDirectory::Observer first = d.join();
  const PeerDirectory::Observer other = d.join();
  d.discovered(first, "skein/agent/2", "g2");
  d.discovered(first, "skein/agent/3", "g3");
  d.discovered(first, "skein/radar/0", "gr");
  d.discovered(other, "skein/radar/0", "gr");
  d.closed(first, t0);
  const PeerDirectory::Observer rebuilt = d.join();
  EXPECT_NE(rebuilt, first);
  d.discovered(rebuilt, "skein/agent/2", "g2");
  EXPECT_FALSE(d.gone_s("skein/agent/2", t0 + 10s).has_value());
  EXPECT_DOUBLE_EQ(d.gone_s("skein/agent/3", t0 + 10s).value(), 10.0);
  EXPECT_FALSE(d.gone_s("skein/radar/0", t0 + 10s).has_value()) << "the other participant has it";
  d.removed(first, "g2", t0 + 11s);  // a late report of the closed one: nothing
  EXPECT_FALSE(d.gone_s("skein/agent/2", t0 + 12s).has_value());
}

}  // namespace
}  // namespace skein::transport
