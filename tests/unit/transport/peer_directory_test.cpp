// transport::PeerDirectory: which participants a process discovered, by GUID, over its
// participants' rebuilds, and since when one that was there is gone (the rule that a discovery
// stops waiting for a dead agent: app::all_gone).
#include "skein/transport/peer_directory.hpp"

#include <chrono>
#include <map>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace skein::transport {
namespace {

using namespace std::chrono_literals;
using Clock = PeerDirectory::Clock;

// GUID -> seconds gone at `now` (-1: there).
std::map<std::string, double> state_at(const PeerDirectory& d, Clock::time_point now) {
  std::map<std::string, double> out;
  for (const PeerDirectory::Entry& e : d.entries()) {
    out[e.guid] = e.gone ? std::chrono::duration<double>(now - *e.gone).count() : -1.0;
  }
  return out;
}

TEST(PeerDirectory, GivenAParticipantThatLeftThenItIsGoneSinceThenUntilDiscoveredAgain) {
  PeerDirectory d;
  const Clock::time_point t0 = Clock::now();
  const PeerDirectory::Observer me = d.join();
  EXPECT_TRUE(d.entries().empty()) << "nothing discovered: nothing known";
  d.discovered(me, "g3");
  d.discovered(me, "g2");
  EXPECT_EQ(state_at(d, t0), (std::map<std::string, double>{{"g2", -1.0}, {"g3", -1.0}}));
  d.removed(me, "g3", t0);
  d.removed(me, "g-unknown", t0);  // never discovered: nothing
  EXPECT_EQ(state_at(d, t0 + 5s), (std::map<std::string, double>{{"g2", -1.0}, {"g3", 5.0}}));
  d.removed(me, "g3", t0 + 3s);  // a second report keeps the first time
  EXPECT_DOUBLE_EQ(state_at(d, t0 + 5s).at("g3"), 5.0);
  d.discovered(me, "g3");  // there again
  EXPECT_DOUBLE_EQ(state_at(d, t0 + 6s).at("g3"), -1.0);
}

// This process rebuilt its participant: what only the closed one had discovered is gone from
// the close on (a dead peer is never discovered again), unless the new participant discovers it
// again (a live peer, within about a second), or another participant of this process has it.
TEST(PeerDirectory, GivenAClosedParticipantThenWhatOnlyItSawIsGoneUntilSeenAgain) {
  PeerDirectory d;
  const Clock::time_point t0 = Clock::now();
  const PeerDirectory::Observer first = d.join();
  const PeerDirectory::Observer other = d.join();
  d.discovered(first, "g2");
  d.discovered(first, "g3");
  d.discovered(first, "gr");
  d.discovered(other, "gr");
  d.closed(first, t0);
  const PeerDirectory::Observer rebuilt = d.join();
  EXPECT_NE(rebuilt, first);
  d.discovered(rebuilt, "g2");
  EXPECT_EQ(state_at(d, t0 + 10s),
            (std::map<std::string, double>{{"g2", -1.0}, {"g3", 10.0}, {"gr", -1.0}}))
      << "g2 seen again by the rebuilt one; gr there for the other participant";
  d.removed(first, "g2", t0 + 11s);  // a late report of the closed one: nothing
  EXPECT_DOUBLE_EQ(state_at(d, t0 + 12s).at("g2"), -1.0);
  d.removed(other, "gr", t0 + 12s);
  EXPECT_DOUBLE_EQ(state_at(d, t0 + 13s).at("gr"), 1.0);
}

}  // namespace
}  // namespace skein::transport
