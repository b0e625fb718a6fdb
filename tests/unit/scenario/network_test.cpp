// The link model: the network: section as the loader reads it, and the model's draws.
#include "skein/scenario/network.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::load_error;
using testing::minimal_yaml;
using testing::yaml;

Scenario with_network(const char* text, const std::vector<std::string>& sets = {}) {
  return load_scenario_text(minimal_yaml() + yaml(text), "net.yaml", sets);
}

NetworkConfig config(const Link& l, std::uint64_t seed = 1) {
  NetworkConfig c;
  c.enabled = true;
  c.seed = seed;
  c.streams.fill(l);
  return c;
}

// The share of lost samples over many ticks of one link.
double loss_rate(LinkModel& m, std::uint64_t ticks, double distance = std::nan("")) {
  std::uint64_t lost = 0;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    lost += m.fate(Stream::kAgentState, 1, 2, k, distance).lost ? 1U : 0U;
  }
  return static_cast<double>(lost) / static_cast<double>(ticks);
}

TEST(NetworkSection, AbsentMeansOffAndLeavesTheCanonicalFormAsBefore) {
  const Scenario s = load_scenario_text(minimal_yaml(), "a.yaml");
  EXPECT_FALSE(s.network.enabled);
  EXPECT_EQ(to_yaml(s).find("network"), std::string::npos);
}

TEST(NetworkSection, StreamsInheritTheSectionsLinkAndPairsTheirStreams) {
  const Scenario s = with_network(R"(
network:
  seed: 3
  delay_s: 0.05
  loss: 0.1
  radar_track:
    loss: 0
  pairs:
    - from: 2
      to: 3
      stream: agent_state
      jitter_s: 0.02
    - from: radar
      to: 1
      delay_s: 1
)");
  const NetworkConfig& n = s.network;
  ASSERT_TRUE(n.enabled);
  EXPECT_EQ(n.seed, 3U);
  EXPECT_DOUBLE_EQ(n.link(Stream::kAgentState, 1, 2).delay_s, 0.05);
  EXPECT_DOUBLE_EQ(n.link(Stream::kAgentState, 1, 2).loss, 0.1);
  EXPECT_DOUBLE_EQ(n.link(Stream::kRadarTrack, kRadarSender, 2).loss, 0.0);
  EXPECT_DOUBLE_EQ(n.link(Stream::kRadarTrack, kRadarSender, 2).delay_s, 0.05);
  const Link& pair = n.link(Stream::kAgentState, 2, 3);
  EXPECT_DOUBLE_EQ(pair.jitter_s, 0.02);
  EXPECT_DOUBLE_EQ(pair.loss, 0.1);                              // from its stream
  EXPECT_DOUBLE_EQ(n.link(Stream::kEvent, 2, 3).jitter_s, 0.0);  // other streams: not the pair
  EXPECT_DOUBLE_EQ(n.link(Stream::kRadarTrack, kRadarSender, 1).delay_s, 1.0);
  // The canonical form reads back to the same scenario.
  EXPECT_EQ(scenario_hash(load_scenario_text(to_yaml(s), "c.yaml")), scenario_hash(s));
}

TEST(NetworkSection, LinkOptionIsNetworkOverrides) {
  EXPECT_EQ(link_overrides("delay_s=0.05,agent_state.loss=0.1"),
            (std::vector<std::string>{"network.delay_s=0.05", "network.agent_state.loss=0.1"}));
  EXPECT_THROW(link_overrides("delay_s"), std::invalid_argument);
  EXPECT_THROW(link_overrides("delay_s=0.05,"), std::invalid_argument);
  EXPECT_THROW(link_overrides("=1"), std::invalid_argument);
  const Scenario s = load_scenario_text(minimal_yaml(), "a.yaml", link_overrides("loss=0.25"));
  EXPECT_TRUE(s.network.enabled);
  EXPECT_DOUBLE_EQ(s.network.link(Stream::kEvent, 4, 1).loss, 0.25);
}

TEST(NetworkSection, BadValuesNameFileLineAndKey) {
  const ScenarioError loss = load_error(minimal_yaml() + yaml(R"(
network:
  loss: 1.5
)"));
  EXPECT_EQ(loss.line(), 4);
  EXPECT_EQ(loss.key(), "network.loss");
  const ScenarioError range = load_error(minimal_yaml() + yaml(R"(
network:
  agent_state:
    range_d0_m: 500
    range_dmax_m: 400
)"));
  EXPECT_EQ(range.key(), "network.agent_state");
  EXPECT_NE(std::string(range.what()).find("range_d0_m (500) must be below range_dmax_m (400)"),
            std::string::npos)
      << range.what();
  const ScenarioError from = load_error(minimal_yaml() + yaml(R"(
network:
  pairs:
    - from: 9
      to: 1
)"));
  EXPECT_EQ(from.key(), "network.pairs[0].from");
  EXPECT_EQ(from.line(), 5);
  EXPECT_NE(std::string(from.what()).find("use an agent id 1..5 or radar"), std::string::npos)
      << from.what();
  const ScenarioError shape = load_error(minimal_yaml() + yaml(R"(
network:
  jitter: gaussian
)"));
  EXPECT_EQ(shape.key(), "network.jitter");
}

TEST(LinkModel, NoImpairmentDeliversAtOnce) {
  LinkModel m(config(Link{}));
  const Fate f = m.fate(Stream::kAgentState, 1, 2, 10);
  EXPECT_FALSE(f.lost);
  EXPECT_EQ(f.delay_s, 0.0);
}

TEST(LinkModel, DrawsDependOnTheirKeyAloneNotOnTheOrderOfQuestions) {
  Link l;
  l.loss = 0.3;
  l.jitter_s = 0.05;
  l.ge_p = 0.05;
  l.ge_r = 0.2;
  l.ge_loss_bad = 0.9;
  LinkModel forward(config(l, 5));
  LinkModel backward(config(l, 5));
  std::vector<Fate> a;
  std::vector<Fate> b(200);
  for (std::uint64_t k = 0; k < 200; ++k) a.push_back(forward.fate(Stream::kAgentState, 3, 1, k));
  for (std::uint64_t k = 200; k-- > 0;) b[k] = backward.fate(Stream::kAgentState, 3, 1, k);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].lost, b[k].lost) << "tick " << k;
    EXPECT_EQ(a[k].delay_s, b[k].delay_s) << "tick " << k;
  }
  // Another seed, receiver or stream draws differently.
  LinkModel other(config(l, 6));
  int differ = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    differ += other.fate(Stream::kAgentState, 3, 1, k).lost != a[k].lost ? 1 : 0;
    differ += forward.fate(Stream::kAgentState, 3, 2, k).lost != a[k].lost ? 1 : 0;
  }
  EXPECT_GT(differ, 40);
}

TEST(LinkModel, BernoulliLossHasItsRate) {
  Link l;
  l.loss = 0.1;
  LinkModel m(config(l));
  // 20000 draws: σ of the rate is 0.0021.
  EXPECT_NEAR(loss_rate(m, 20000), 0.1, 0.01);
}

TEST(LinkModel, JitterStaysInItsBounds) {
  Link u;
  u.delay_s = 0.05;
  u.jitter_s = 0.02;
  LinkModel uniform(config(u));
  Link n = u;
  n.delay_s = 0.01;
  n.jitter_shape = JitterShape::kNormal;
  LinkModel normal(config(n));
  double lo = 1e9;
  double hi = -1e9;
  int truncated = 0;
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const double d = uniform.fate(Stream::kAgentState, 1, 2, k).delay_s;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    const double dn = normal.fate(Stream::kAgentState, 1, 2, k).delay_s;
    EXPECT_GE(dn, 0.0);
    truncated += dn == 0.0 ? 1 : 0;
  }
  EXPECT_GE(lo, 0.05);
  EXPECT_LT(lo, 0.0505);
  EXPECT_LE(hi, 0.07);
  EXPECT_GT(hi, 0.0695);
  // N(0.01, 0.02²) is below 0 with probability Φ(−0.5) = 0.31.
  EXPECT_NEAR(truncated / 5000.0, 0.31, 0.03);
}

TEST(LinkModel, GilbertElliottLosesInBurstsAtTheStationaryRate) {
  Link l;
  l.ge_p = 0.02;
  l.ge_r = 0.2;
  l.ge_loss_bad = 1.0;
  l.ge_loss_good = 0.0;
  LinkModel m(config(l));
  const std::uint64_t ticks = 100000;
  std::uint64_t lost = 0;
  std::uint64_t bursts = 0;
  bool previous = false;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const bool now = m.fate(Stream::kAgentState, 1, 2, k).lost;
    lost += now ? 1U : 0U;
    bursts += now && !previous ? 1U : 0U;
    previous = now;
  }
  // Stationary share of the bad state p / (p + r) = 0.0909; mean burst 1 / r = 5 ticks.
  EXPECT_NEAR(static_cast<double>(lost) / ticks, 0.0909, 0.015);
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(bursts), 5.0, 0.6);
}

TEST(LinkModel, RangeLossFollowsTheDocumentedCurve) {
  Link l;
  l.range_d0_m = 100.0;
  l.range_dmax_m = 300.0;
  LinkModel m(config(l));
  EXPECT_EQ(loss_rate(m, 2000, 99.0), 0.0);
  EXPECT_EQ(loss_rate(m, 2000, 301.0), 1.0);
  EXPECT_NEAR(loss_rate(m, 20000, 200.0), 0.5, 0.02);       // smoothstep(0.5)
  EXPECT_NEAR(loss_rate(m, 20000, 150.0), 0.15625, 0.015);  // smoothstep(0.25)
  EXPECT_EQ(loss_rate(m, 2000), 0.0);                       // distance unknown: no range loss
}

TEST(LinkModel, DuplicatesAndReorderingShortenTheDelay) {
  Link l;
  l.delay_s = 0.1;
  l.jitter_s = 0.1;
  l.duplicate = 0.5;
  l.reorder = 0.2;
  LinkModel m(config(l));
  int duplicated = 0;
  int immediate = 0;
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const Fate f = m.fate(Stream::kAgentState, 1, 2, k);
    if (f.duplicate_delay_s >= 0.0) {
      ++duplicated;
      EXPECT_LE(f.delay_s, f.duplicate_delay_s);
    }
    immediate += f.delay_s == 0.0 ? 1 : 0;
  }
  EXPECT_NEAR(duplicated / 5000.0, 0.5, 0.03);
  EXPECT_NEAR(immediate / 5000.0, 0.2, 0.02);
}

TEST(LinkModel, DelayInTicksIsNotFooledByRounding) {
  EXPECT_EQ(LinkModel::delay_ticks(0.05, 0.01), 5U);
  EXPECT_EQ(LinkModel::delay_ticks(0.051, 0.01), 6U);
  EXPECT_EQ(LinkModel::delay_ticks(0.0, 0.01), 0U);
  EXPECT_EQ(LinkModel::delay_ticks(0.001, 0.01), 1U);
}

}  // namespace
}  // namespace skein::scenario
