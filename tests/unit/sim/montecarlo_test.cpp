// Monte-Carlo encounters: no violation inside the envelope (a small sample here; the figures in
// docs/benchmarks.md come from `skein montecarlo --runs 10000`).
#include "skein/sim/montecarlo.hpp"

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace skein::sim::test {
namespace {

TEST(MonteCarlo, NoViolationInsideTheEnvelope) {
  const scenario::Scenario base = load("paper_preserved");
  MonteCarloConfig cfg;
  cfg.seed = 2026;
  cfg.dt = 0.02;
  std::vector<EncounterResult> results;
  for (int i = 0; i < 150; ++i) {
    results.push_back(fly_encounter(base, cfg, i));
  }
  const MonteCarloSummary m = summarize(results);
  EXPECT_EQ(m.in_envelope, 150);
  EXPECT_EQ(m.violations_in_envelope, 0);
  EXPECT_GT(m.avoided, 30);  // the draws do produce conflicts
  EXPECT_GT(m.splits, 0);    // and some need a split
  EXPECT_GE(m.min_margin_in_envelope, 1.0);
}

TEST(MonteCarlo, DrawsAreDeterministic) {
  const scenario::Scenario base = load("paper_preserved");
  MonteCarloConfig cfg;
  cfg.dt = 0.02;
  const EncounterResult a = fly_encounter(base, cfg, 7);
  const EncounterResult b = fly_encounter(base, cfg, 7);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.min_distance, b.min_distance);
  EXPECT_NE(a.offset, fly_encounter(base, cfg, 8).offset);
}

}  // namespace
}  // namespace skein::sim::test
