// The supervisor's timing report: percentiles, per-agent counts, pace and launch → first tick.
#include "skein/supervisor/timing_report.hpp"

#include <random>

#include <gtest/gtest.h>

namespace skein::supervisor {
namespace {

TEST(Percentiles, NearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) {
    v.push_back(i);
  }
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.p50, 50.0);
  EXPECT_EQ(p.p99, 99.0);
  EXPECT_EQ(p.max, 100.0);
  EXPECT_EQ(p.count, 100U);
  EXPECT_EQ(percentiles({}).count, 0U);
  EXPECT_EQ(percentiles({7.0}).p99, 7.0);
}

// The counts give the percentiles of the values themselves, whatever their order and repeats.
TEST(MicrosCounts, GivenAnyValuesThenThePercentilesOfTheSortedValues) {
  std::mt19937_64 rng(14);
  for (const int range : {1, 3, 50, 100000}) {
    for (const std::size_t n : {1U, 2U, 99U, 100U, 101U, 5000U}) {
      std::uniform_int_distribution<std::int64_t> us(-2, range);
      MicrosCounts halves[2];
      std::vector<double> ms;
      for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t v = us(rng);
        halves[i % 2].add(v);
        ms.push_back(static_cast<double>(v) / 1e3);
      }
      MicrosCounts all;
      all.merge(halves[0]);
      all.merge(halves[1]);
      const Percentiles want = percentiles(ms);
      const Percentiles got = all.percentiles();
      SCOPED_TRACE("range " + std::to_string(range) + ", " + std::to_string(n) + " values");
      EXPECT_EQ(got.p50, want.p50);
      EXPECT_EQ(got.p99, want.p99);
      EXPECT_EQ(got.max, want.max);
      EXPECT_EQ(got.count, n);
    }
  }
  EXPECT_EQ(MicrosCounts{}.percentiles().count, 0U);
}

// A long run holds one entry per distinct age, not one per sample (the supervisor's memory grew
// by about 0.8 KB per agent-tick with 16 agents before).
TEST(MicrosCounts, GivenManyTicksOfFewDistinctAgesThenFewEntries) {
  MicrosCounts c;
  for (int i = 0; i < 1'000'000; ++i) {
    c.add(1000 + i % 7);
  }
  EXPECT_EQ(c.count(), 1'000'000U);
  EXPECT_EQ(c.distinct(), 7U);
  EXPECT_EQ(c.percentiles().max, 1.006);
}

membership::PeerState sample(guidance::AgentId id, std::uint64_t tick, std::int64_t publish_ns,
                             std::vector<std::uint32_t> ages) {
  membership::PeerState s;
  s.id = id;
  s.tick = tick;
  s.publish_ns = publish_ns;
  s.timing.state_age_us = std::move(ages);
  return s;
}

TEST(TimingReport, AgesMissedDeadlinesAndPace) {
  TimingReport r(TimingSetup{"realtime", 0.02, 5.0, 1'000'000'000});
  // Two agents, ticks 1..101, one sample every 4 ms after the first tick at t = 1.5 s.
  for (std::uint64_t k = 1; k <= 101; ++k) {
    for (guidance::AgentId id : {1U, 2U}) {
      membership::PeerState s =
          sample(id, k, 1'500'000'000 + static_cast<std::int64_t>(k - 1) * 4'000'000,
                 {static_cast<std::uint32_t>(1000 * id)});
      s.timing.track_age_us = 500;
      s.timing.deadline_missed = id == 2 && k == 50;
      s.timing.stale_states = k == 7 ? 1 : 0;
      s.timing.decision_mismatches = id == 1 && k > 60 ? 2 : 0;
      r.add(s);
    }
  }
  r.add(sample(1, 5, 0, {999999}));  // a repeat: ignored
  r.add(sample(1, 0, 0, {999999}));  // the initial state: no step behind it
  r.count_group_decision();
  const nlohmann::json j = r.report();
  EXPECT_EQ(j["mode"], "realtime");
  EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 50.0);
  EXPECT_EQ(j["agent_ticks"], 202);
  EXPECT_EQ(j["state_age_ms"]["samples"], 202);
  EXPECT_DOUBLE_EQ(j["state_age_ms"]["p50"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["state_age_ms"]["max"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["track_age_ms"]["p99"].get<double>(), 0.5);
  EXPECT_EQ(j["missed_deadlines"], 1);
  EXPECT_EQ(j["stale_states"], 2);
  EXPECT_EQ(j["decision_mismatches"], 2);
  EXPECT_EQ(j["group_decisions"], 1);
  EXPECT_NEAR(j["launch_to_first_tick_s"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["wall_s"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(j["ticks_per_s"].get<double>(), 250.0, 1e-9);
  ASSERT_EQ(j["agents"].size(), 2U);
  EXPECT_EQ(j["agents"][1]["missed_deadlines"], 1);
}

TEST(TimingReport, LockstepWithoutLaunchTime) {
  TimingReport r(TimingSetup{"lockstep", 0.01, 1.0, 0});
  r.add(sample(1, 1, 10, {}));
  const nlohmann::json j = r.report();
  EXPECT_TRUE(j["speedup"].is_null());
  EXPECT_TRUE(j["launch_to_first_tick_s"].is_null());
  EXPECT_TRUE(j["ticks_per_s"].is_null());  // one tick: no pace
}

}  // namespace
}  // namespace skein::supervisor
