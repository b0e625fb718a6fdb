// ResumePlan: where a resumed supervisor's record goes on (was reached only by a process test).
#include "skein/supervisor/resume.hpp"

#include <gtest/gtest.h>

#include "skein/scenario/scenario.hpp"

namespace skein::supervisor {
namespace {

scenario::Scenario paper() {
  return scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/paper_split.yaml", {});
}

std::vector<guidance::AgentId> ids_of(const scenario::Scenario& s) {
  std::vector<guidance::AgentId> ids;
  for (const guidance::AgentSpec& a : s.agents) {
    ids.push_back(a.id);
  }
  return ids;
}

TEST(ResumePlan, NotResumingDecidesNothing) {
  const scenario::Scenario s = paper();
  const RecordAssembler as(s);
  ResumePlan plan(false);
  plan.on_sample(1, 40, 0.0);
  EXPECT_FALSE(plan.pending());
  EXPECT_FALSE(plan.decide(as, ids_of(s), 0.1));
}

TEST(ResumePlan, GoesOnAtTheLargestFirstTickOnceEveryAgentIsHeard) {
  const scenario::Scenario s = paper();
  const RecordAssembler as(s);
  const std::vector<guidance::AgentId> ids = ids_of(s);
  ResumePlan plan(true);
  EXPECT_FALSE(plan.decide(as, ids, 0.0)) << "nothing heard yet";
  for (std::size_t i = 0; i + 1 < ids.size(); ++i) {
    plan.on_sample(ids[i], 100 + i, 0.1);
  }
  EXPECT_FALSE(plan.decide(as, ids, 0.5)) << "one agent not heard yet, within the listen time";
  plan.on_sample(ids.back(), 90, 0.6);
  plan.on_sample(ids.front(), 200, 0.7);  // only the first sample of an agent counts
  const std::optional<ResumePlan::Decision> d = plan.decide(as, ids, 0.7);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->from, 100 + ids.size() - 2);
  EXPECT_TRUE(d->unheard.empty());
  EXPECT_FALSE(plan.pending());
  EXPECT_FALSE(plan.decide(as, ids, 0.8)) << "decided once";
}

TEST(ResumePlan, AnAgentNotHeardWithinTheListenTimeIsUnheard) {
  const scenario::Scenario s = paper();
  const RecordAssembler as(s);
  const std::vector<guidance::AgentId> ids = ids_of(s);
  ResumePlan plan(true, 2.0);
  plan.on_sample(ids.front(), 70, 10.0);
  EXPECT_FALSE(plan.decide(as, ids, 11.9));
  const std::optional<ResumePlan::Decision> d = plan.decide(as, ids, 12.1);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->from, 70U);
  EXPECT_EQ(d->unheard.size(), ids.size() - 1);
}

}  // namespace
}  // namespace skein::supervisor
