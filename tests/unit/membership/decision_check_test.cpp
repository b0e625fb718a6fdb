// The cross-check of the replicated group table against the leaders' GroupDecisions.
#include "skein/membership/decision_check.hpp"

#include <gtest/gtest.h>

namespace skein::membership {
namespace {

guidance::Group group(guidance::GroupId id, guidance::AgentId leader,
                      std::vector<guidance::AgentId> members) {
  guidance::Group g;
  g.id = id;
  g.leader = leader;
  g.members = std::move(members);
  g.epoch = 1;
  return g;
}

guidance::GroupTable table(std::vector<guidance::Group> groups) {
  guidance::GroupTable t;
  t.groups = std::move(groups);
  return t;
}

TEST(DecisionCheck, RecordReturnsOnlyChangedGroupsThisAgentLeads) {
  DecisionCheck c;
  const guidance::Group g1 = group(1, 1, {1, 2, 3});
  EXPECT_EQ(c.record(0, table({g1}), 1).size(), 1U);  // born: publish
  EXPECT_TRUE(c.record(1, table({g1}), 1).empty());   // unchanged
  guidance::Group avoid = g1;
  avoid.mode = guidance::GroupMode::kAvoid;
  avoid.side = guidance::Side::kRight;
  avoid.commanding = 3;
  avoid.obstacle = 1;
  EXPECT_EQ(c.record(2, table({avoid}), 1).size(), 1U);
  EXPECT_TRUE(c.record(3, table({avoid}), 2).empty());  // agent 2 is no leader
  // Fields outside avoidance (track, mode_since) do not count as a change.
  guidance::Group same = avoid;
  same.mode_since = 99.0;
  same.track_time = 42.0;
  EXPECT_TRUE(c.record(4, table({same}), 1).empty());
}

TEST(DecisionCheck, AgreesPendsAndFindsMismatches) {
  DecisionCheck c;
  const guidance::Group g1 = group(1, 1, {1, 2, 3});
  c.record(0, table({g1}), 2);
  c.record(1, table({g1}), 2);
  std::string why;
  EXPECT_EQ(c.check(0, key_of(g1), &why), DecisionCheck::Verdict::kAgree);
  EXPECT_EQ(c.check(1, key_of(g1), &why), DecisionCheck::Verdict::kAgree);
  EXPECT_EQ(c.check(2, key_of(g1), &why), DecisionCheck::Verdict::kPending);  // not computed yet
  guidance::Group other = g1;
  other.members = {1, 3};
  EXPECT_EQ(c.check(1, key_of(other), &why), DecisionCheck::Verdict::kMismatch);
  EXPECT_NE(why.find("{1,3}"), std::string::npos) << why;
  EXPECT_NE(why.find("{1,2,3}"), std::string::npos) << why;
  EXPECT_EQ(c.check(1, key_of(group(7, 1, {1})), &why), DecisionCheck::Verdict::kMismatch);
  EXPECT_NE(why.find("no such group"), std::string::npos) << why;
}

TEST(DecisionCheck, ComparesWithTheTableAtTheDecisionsTick) {
  DecisionCheck c;
  const guidance::Group before = group(1, 1, {1, 2, 3});
  guidance::Group after = before;
  after.epoch = 2;
  after.members = {1, 3};
  c.record(0, table({before}), 3);
  c.record(5, table({after}), 3);
  c.record(6, table({}), 3);  // the group ended
  std::string why;
  EXPECT_EQ(c.check(3, key_of(before), &why), DecisionCheck::Verdict::kAgree);
  EXPECT_EQ(c.check(5, key_of(after), &why), DecisionCheck::Verdict::kAgree);
  EXPECT_EQ(c.check(5, key_of(before), &why), DecisionCheck::Verdict::kMismatch);
  EXPECT_EQ(c.check(6, key_of(after), &why), DecisionCheck::Verdict::kMismatch);
  c.count_mismatch();
  EXPECT_EQ(c.mismatches(), 1U);
}

}  // namespace
}  // namespace skein::membership
