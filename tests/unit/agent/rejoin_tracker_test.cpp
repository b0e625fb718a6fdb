// RejoinTracker: "the swarm moved on without me", the rule that was reached only by process tests.
#include <gtest/gtest.h>

#include "skein/agent/agent_core.hpp"

namespace skein::agent {
namespace {

TEST(RejoinTracker, LeftBehindWhenALivePeerIsTwoTicksAhead) {
  RejoinTracker r(3);
  r.on_sample(1, 11, false);
  EXPECT_FALSE(r.left_behind(10));  // one tick ahead: lockstep allows it
  r.on_sample(2, 12, false);
  EXPECT_TRUE(r.left_behind(10));
  EXPECT_EQ(r.newest_peer_tick(), 12U);
  EXPECT_FALSE(r.left_behind(11));
}

TEST(RejoinTracker, OnePeerFarAheadOfTheOthersIsNotTheSwarmMovingOn) {
  // A forged or lying sample of tick k+2 (issue 15): it made every agent ask to rejoin.
  RejoinTracker r(5);
  r.on_sample(1, 10, false);
  r.on_sample(2, 10, false);
  r.on_sample(3, 12, false);
  r.on_sample(4, 10, false);
  EXPECT_FALSE(r.left_behind(9)) << "one of four peers ahead";
  r.on_sample(1, 12, false);
  EXPECT_TRUE(r.left_behind(9)) << "half of the peers ahead";
}

TEST(RejoinTracker, OwnSamplesAndLostPeersDoNotCount) {
  RejoinTracker r(3);
  r.on_sample(3, 50, false);  // its own sample
  // A lost agent that was let back publishes its first sample at its rejoin tick, ahead of
  // everyone: that is not the swarm moving on.
  r.on_sample(4, 50, true);
  EXPECT_FALSE(r.left_behind(10));
  EXPECT_EQ(r.newest_peer_tick(), 0U);
}

TEST(RejoinTracker, NotLeftBehindAgainWhileAsking) {
  RejoinTracker r(3);
  r.on_sample(1, 40, false);
  ASSERT_TRUE(r.left_behind(10));
  r.ask();
  EXPECT_TRUE(r.rejoining());
  EXPECT_FALSE(r.left_behind(10));
}

TEST(RejoinTracker, TakesOnlyTheAnswerToItsOwnRequestForAFutureTick) {
  RejoinTracker r(3);
  PeerState answer;
  answer.id = 1;
  answer.rejoin_agent = 3;
  answer.rejoin_tick = 45;
  r.on_released(answer, 10);
  EXPECT_FALSE(r.take_answer()) << "not asking: an announcement about it is not an answer";
  r.ask();
  PeerState other = answer;
  other.rejoin_agent = 4;
  r.on_released(other, 10);
  EXPECT_FALSE(r.take_answer());
  PeerState past = answer;
  past.rejoin_tick = 10;
  r.on_released(past, 10);
  EXPECT_FALSE(r.take_answer()) << "a rejoin tick already reached cannot be applied";
  r.on_released(answer, 10);
  const std::optional<PeerState> got = r.take_answer();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->rejoin_tick, 45U);
  EXPECT_FALSE(r.rejoining());
  EXPECT_FALSE(r.take_answer());
}

}  // namespace
}  // namespace skein::agent
