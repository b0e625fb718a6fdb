// SeparationIndex (separation.hpp): the grid of the agents near each one gives the threat the scan
// of all agents gives, bit for bit, on random swarms that hold every case the scan handles
// (arrived, lost and non-finite agents, own-group members, agents far apart, one spot), and the
// simulator flies the same with and without it.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "skein/guidance/separation.hpp"

namespace skein::guidance {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same(const SeparationThreat& scan, const SeparationThreat& grid, std::size_t i) {
  EXPECT_EQ(scan.other, grid.other) << "agent index " << i;
  EXPECT_EQ(scan.side, grid.side) << "agent index " << i;
  EXPECT_TRUE(same_bits(scan.t_in, grid.t_in)) << "agent index " << i;
  EXPECT_TRUE(same_bits(scan.d, grid.d)) << "agent index " << i;
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(same_bits(scan.v_des_W[c], grid.v_des_W[c])) << "agent index " << i << " c " << c;
  }
}

// n agents in a square of side `extent` (m), speeds up to v_max, with a share of arrived, lost and
// non-finite ones.
std::vector<AgentSnapshot> random_swarm(std::mt19937_64& rng, std::size_t n, double extent,
                                        double v_max) {
  std::uniform_real_distribution<double> pos(0.0, extent);
  std::uniform_real_distribution<double> speed(0.0, v_max);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  std::uniform_real_distribution<double> alt(-20.0, 20.0);
  std::uniform_int_distribution<int> kind(0, 19);
  std::vector<AgentSnapshot> agents(n);
  for (std::size_t i = 0; i < n; ++i) {
    AgentSnapshot& a = agents[i];
    a.id = static_cast<AgentId>(i + 1);
    a.state.p_W = Eigen::Vector3d(pos(rng), pos(rng), alt(rng));
    a.state.V = speed(rng);
    a.state.psi = angle(rng);
    a.state.gamma = 0.1 * angle(rng);
    switch (kind(rng)) {
      case 0:
        a.arrived = true;
        break;
      case 1:
        a.alive = false;
        break;
      case 2:
        a.state.p_W.x() = kNaN;
        break;
      case 3:
        a.state.psi = kNaN;
        break;
      case 4:
        a.state.V = std::numeric_limits<double>::infinity();
        break;
      default:
        break;
    }
  }
  return agents;
}

// Every agent's threat, from the scan and from the index, for groups of `group` consecutive ids.
void check_swarm(const std::vector<AgentSnapshot>& agents, std::size_t group,
                 const SeparationParams& sp, int* threats) {
  const AvoidanceParams ap;
  SeparationIndex index;
  index.build(agents, sp, ap);
  ASSERT_TRUE(index.covers(agents));
  for (std::size_t i = 0; i < agents.size(); ++i) {
    std::vector<AgentId> own;
    const std::size_t first = i / group * group;
    for (std::size_t j = first; j < std::min(agents.size(), first + group); ++j) {
      own.push_back(agents[j].id);
    }
    const SeparationThreat scan = separation_threat(agents[i], agents, own, sp, ap);
    const SeparationThreat grid = separation_threat(i, agents, index, own, sp, ap);
    expect_same(scan, grid, i);
    *threats += scan.other != kNoAgent ? 1 : 0;
  }
}

TEST(SeparationIndex, GivesTheThreatOfTheScanBitForBit) {
  std::mt19937_64 rng(14);
  int threats = 0;
  SeparationParams sp;
  for (int round = 0; round < 40; ++round) {
    // Dense (many conflicts), spread over many cells, and sparse beyond the cell limit.
    const double extent = round % 3 == 0 ? 300.0 : (round % 3 == 1 ? 3000.0 : 300000.0);
    const std::vector<AgentSnapshot> agents = random_swarm(rng, 200, extent, 30.0);
    check_swarm(agents, round % 2 == 0 ? 8 : 1, sp, &threats);
  }
  EXPECT_GT(threats, 500);  // the comparison is about real conflicts, not empty results
}

TEST(SeparationIndex, SameResultWithOtherParametersAndDegenerateSwarms) {
  std::mt19937_64 rng(7);
  int threats = 0;
  SeparationParams sp;
  sp.horizon = 0.0;  // the reach is R_g alone
  check_swarm(random_swarm(rng, 150, 200.0, 25.0), 1, sp, &threats);
  sp.horizon = 30.0;
  sp.radius = 2.0;
  check_swarm(random_swarm(rng, 150, 2000.0, 25.0), 4, sp, &threats);
  // Every agent at one spot, and all stopped.
  std::vector<AgentSnapshot> spot = random_swarm(rng, 40, 0.0, 0.0);
  check_swarm(spot, 1, SeparationParams{}, &threats);
  // One agent, and none.
  check_swarm(random_swarm(rng, 1, 100.0, 20.0), 1, SeparationParams{}, &threats);
  SeparationIndex empty;
  const std::vector<AgentSnapshot> none;
  empty.build(none, SeparationParams{}, AvoidanceParams{});
  EXPECT_EQ(separation_threat(0, none, empty, {}, SeparationParams{}, AvoidanceParams{}).other,
            kNoAgent);
  EXPECT_GT(threats, 50);
}

TEST(SeparationIndex, FallsBackToTheScanForAgentsItWasNotBuiltOver) {
  std::mt19937_64 rng(3);
  const std::vector<AgentSnapshot> built = random_swarm(rng, 100, 300.0, 20.0);
  const std::vector<AgentSnapshot> other = random_swarm(rng, 100, 300.0, 20.0);
  SeparationIndex index;
  index.build(built, SeparationParams{}, AvoidanceParams{});
  EXPECT_FALSE(index.covers(other));
  int threats = 0;
  for (std::size_t i = 0; i < other.size(); ++i) {
    const SeparationThreat scan =
        separation_threat(other[i], other, {}, SeparationParams{}, AvoidanceParams{});
    expect_same(scan, separation_threat(i, other, index, {}, SeparationParams{}, AvoidanceParams{}),
                i);
    threats += scan.other != kNoAgent ? 1 : 0;
  }
  EXPECT_GT(threats, 10);
}

}  // namespace
}  // namespace skein::guidance
