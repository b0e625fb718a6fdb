// sim::to_record: the one conversion of a guidance event into the events.csv row that both the
// simulator and the distributed agents publish.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "skein/sim/run_record.hpp"

namespace skein::sim {
namespace {

TEST(EventRecord, GuidanceEventBecomesTheEventsCsvRow) {
  guidance::GuidanceEvent e;
  e.type = guidance::EventType::kAvoidStart;
  e.t = 12.4;
  e.group = 1;
  e.leader = 1;
  e.members = {1, 2, 3};
  e.side = guidance::Side::kLeft;
  e.plane = guidance::AvoidPlane::kHorizontal;
  e.commanding = 3;
  e.obstacle = 2;
  e.omega_c = 0.2;
  e.omega_lim = std::numeric_limits<double>::infinity();
  e.detail = "preserved";
  const EventRecord r = to_record(e, 1240);
  EXPECT_EQ(r.type, "avoid_start");
  EXPECT_EQ(r.plane, "horizontal");
  EXPECT_TRUE(std::isnan(r.omega_lim));  // no limit: an empty cell, never "inf"
  EXPECT_EQ(r.detail, "preserved obstacle=2");
  EXPECT_EQ(r.tick, 1240U);
  EXPECT_EQ(r.members, (std::vector<guidance::AgentId>{1, 2, 3}));
  EXPECT_EQ(r.commanding, 3U);

  e.type = guidance::EventType::kSplit;
  EXPECT_EQ(to_record(e, 1).plane, "");  // plane only for avoid/limit events
  e.obstacle = guidance::kNoObstacle;
  e.detail.clear();
  EXPECT_EQ(to_record(e, 1).detail, "");
}

}  // namespace
}  // namespace skein::sim
