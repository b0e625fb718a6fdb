#include "skein/obstacle_sensor/frame_assembler.hpp"

#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace skein::obstacle_sensor {
namespace {

guidance::TrackSet tracks(guidance::AgentId id) {
  guidance::TrackSet set;
  set.agent_id = id;
  guidance::ObstacleTrack t;
  t.obstacle_id = 1;
  t.range = 100.0 * id;
  set.tracks.push_back(t);
  return set;
}

std::vector<guidance::AgentId> ids_of(const Frame& f) {
  std::vector<guidance::AgentId> out;
  for (const guidance::TrackSet& s : f.agents) {
    out.push_back(s.agent_id);
  }
  return out;
}

struct Swarm {
  std::set<guidance::AgentId> gone;  // lost or finished
  FrameAssembler::WaitedFor waited_for() {
    return [this](guidance::AgentId id) { return gone.count(id) == 0; };
  }
};

TEST(FrameAssembler, GivenLockstepThenATickGoesOutOnceEveryAgentIsInOneFrameInIdOrder) {
  Swarm sw;
  FrameAssembler fa({1, 2, 3}, /*barrier=*/true);
  fa.add(0, 0.0, tracks(3));
  fa.add(0, 0.0, tracks(1));
  EXPECT_TRUE(fa.take_ready(sw.waited_for()).empty());
  EXPECT_EQ(fa.missing_in_oldest(sw.waited_for()), 1U);
  fa.add(0, 0.0, tracks(2));
  const std::vector<Frame> out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].tick, 0U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(out[0].agents[2].tracks[0].range, 300.0);
  EXPECT_EQ(fa.gathering(), 0U);
  EXPECT_EQ(fa.missing_in_oldest(sw.waited_for()), 0U);
}

TEST(FrameAssembler, GivenALostAgentThenItsFrameGoesOutWithoutIt) {
  Swarm sw;
  FrameAssembler fa({1, 2, 3}, true);
  fa.add(5, 0.05, tracks(1));
  fa.add(5, 0.05, tracks(2));
  EXPECT_TRUE(fa.take_ready(sw.waited_for()).empty());
  sw.gone.insert(3);
  const std::vector<Frame> out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1, 2}));
}

TEST(FrameAssembler, GivenAStragglerAfterItsFrameWentOutThenItGetsAFrameOfItsOwn) {
  Swarm sw;
  FrameAssembler fa({1, 2, 3}, true);
  fa.add(7, 0.07, tracks(1));
  fa.add(7, 0.07, tracks(2));
  sw.gone.insert(3);  // declared lost, but it was only slow
  ASSERT_EQ(fa.take_ready(sw.waited_for()).size(), 1U);
  fa.add(7, 0.07, tracks(3));
  const std::vector<Frame> out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].tick, 7U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{3}));
}

TEST(FrameAssembler, GivenFramesThenTheyGoOutInTickOrderAndAnAgentPastATickIsNotWaitedFor) {
  Swarm sw;
  FrameAssembler fa({1, 2}, true);
  fa.add(1, 0.01, tracks(1));
  fa.add(2, 0.02, tracks(1));
  fa.add(2, 0.02, tracks(2));  // 2's state of tick 1 was overwritten: it is past tick 1
  const std::vector<Frame> out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].tick, 1U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1}));
  EXPECT_EQ(out[1].tick, 2U);
  EXPECT_EQ(ids_of(out[1]), (std::vector<guidance::AgentId>{1, 2}));
}

TEST(FrameAssembler, GivenAnAgentThatRejoinsAtALaterTickThenEarlierFramesDoNotWaitForIt) {
  Swarm sw;
  FrameAssembler fa({1, 2, 3}, true);
  fa.rejoins_at(3, 12);
  fa.add(12, 0.12, tracks(3));  // the rejoined agent's first state, ahead of the others
  fa.add(10, 0.10, tracks(1));
  fa.add(10, 0.10, tracks(2));
  std::vector<Frame> out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].tick, 10U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1, 2}));
  fa.add(11, 0.11, tracks(1));
  fa.add(11, 0.11, tracks(2));
  fa.add(12, 0.12, tracks(1));
  out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 1U);  // tick 12 still waits for agent 2
  EXPECT_EQ(out[0].tick, 11U);
  EXPECT_EQ(fa.missing_in_oldest(sw.waited_for()), 1U);
  fa.add(12, 0.12, tracks(2));
  out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1, 2, 3}));
}

TEST(FrameAssembler, GivenRealTimeThenWhatCameGoesOutAtOnceOneFramePerTick) {
  Swarm sw;
  FrameAssembler fa({1, 2, 3}, /*barrier=*/false);
  fa.add(3, 0.03, tracks(2));
  fa.add(4, 0.04, tracks(1));
  fa.add(3, 0.03, tracks(1));
  const std::vector<Frame> out = fa.take_ready(sw.waited_for());
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].tick, 3U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1, 2}));
  EXPECT_EQ(out[1].tick, 4U);
  // A late state of tick 3: a frame of its own.
  fa.add(3, 0.03, tracks(3));
  const std::vector<Frame> late = fa.take_ready(sw.waited_for());
  ASSERT_EQ(late.size(), 1U);
  EXPECT_EQ(ids_of(late[0]), (std::vector<guidance::AgentId>{3}));
}

TEST(FrameAssembler, GivenTheRunIsOverThenTakeAllFlushesWhatIsGathering) {
  Swarm sw;
  FrameAssembler fa({1, 2}, true);
  fa.add(9, 0.09, tracks(1));
  EXPECT_TRUE(fa.take_ready(sw.waited_for()).empty());
  const std::vector<Frame> out = fa.take_all();
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(ids_of(out[0]), (std::vector<guidance::AgentId>{1}));
  EXPECT_EQ(fa.gathering(), 0U);
}

TEST(FrameAssembler, GivenAFrameLargerThanASampleThenItIsSplitInOrderKeepingItsTick) {
  Frame f;
  f.tick = 4;
  f.t = 0.04;
  for (guidance::AgentId id = 1; id <= 5; ++id) {
    f.agents.push_back(tracks(id));
  }
  const std::vector<Frame> parts = split_frame(f, 2);
  ASSERT_EQ(parts.size(), 3U);
  EXPECT_EQ(ids_of(parts[0]), (std::vector<guidance::AgentId>{1, 2}));
  EXPECT_EQ(ids_of(parts[1]), (std::vector<guidance::AgentId>{3, 4}));
  EXPECT_EQ(ids_of(parts[2]), (std::vector<guidance::AgentId>{5}));
  for (const Frame& p : parts) {
    EXPECT_EQ(p.tick, 4U);
    EXPECT_DOUBLE_EQ(p.t, 0.04);
  }
  EXPECT_EQ(split_frame(f, 5).size(), 1U);
  EXPECT_EQ(split_frame(f, 0).size(), 5U);
}

}  // namespace
}  // namespace skein::obstacle_sensor
