// Agent-to-agent separation (separation.hpp, docs/architecture.md "Agent-to-agent separation"):
// pairs of single-agent groups flown in closed loop through SwarmGuidance, with and without it.
#include "skein/guidance/separation.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "skein/guidance/formation.hpp"
#include "skein/guidance/swarm_guidance.hpp"

namespace skein::guidance {
namespace {

constexpr double kRsep = 15.0;  // the default R_sep [m]

struct Start {
  Eigen::Vector3d p_W;
  double psi = 0.0;
  Eigen::Vector3d goal_W;  // where this agent flies (its group's goal)
};

// A spec whose agent i (id i + 1) flies to starts[i].goal_W: the goal G is the first agent's, and
// every other agent's slot is its goal's offset from G (formation heading 0).
SwarmSpec pair_spec(const std::vector<Start>& starts, bool enabled) {
  SwarmSpec s;
  s.goal_W = starts.front().goal_W;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    s.agents.push_back(
        AgentSpec{static_cast<AgentId>(i + 1), starts[i].goal_W - s.goal_W, VehicleLimits{}});
  }
  s.params.separation.enabled = enabled;
  return s;
}

struct Flight {
  double min_distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p1_at_min = Eigen::Vector3d::Zero();  // agent 1 at the closest approach
  Eigen::Vector3d p2_at_min = Eigen::Vector3d::Zero();  // agent 2 at the closest approach
  std::vector<VehicleState> trace;                      // every agent's state, every tick
  int separating_ticks = 0;                             // agent-ticks overridden by separation
};

// Every agent its own group (a diverged swarm), flown for `seconds` at Δt = 0.01 s.
Flight fly(const SwarmGuidance& sg, const std::vector<Start>& starts, double seconds,
           bool one_group = false) {
  std::vector<AgentSnapshot> agents;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    AgentSnapshot a;
    a.id = static_cast<AgentId>(i + 1);
    a.state.p_W = starts[i].p_W;
    a.state.psi = starts[i].psi;
    a.state.V = 20.0;
    agents.push_back(a);
  }
  GroupTable table = sg.initial_groups();
  if (!one_group) {
    table = GroupTable{};
    for (const AgentSnapshot& a : agents) {
      table = sg.rejoin(table, a.id, a.id, 0.0, nullptr);
    }
  }
  const std::vector<TrackSet> tracks;
  Flight f;
  const auto ticks = static_cast<std::uint64_t>(seconds / sg.spec().dt);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const StepInput in{k, static_cast<double>(k) * sg.spec().dt, agents, tracks};
    table = sg.update_groups(table, in, nullptr);
    std::vector<AgentOutput> out;
    for (const AgentSnapshot& a : agents) {
      out.push_back(sg.command(a.id, table, in));
      f.separating_ticks += out.back().separating_from != kNoAgent ? 1 : 0;
    }
    for (std::size_t i = 0; i < agents.size(); ++i) {
      for (std::size_t j = i + 1; j < agents.size(); ++j) {
        const double d = (agents[i].state.p_W - agents[j].state.p_W).norm();
        if (d < f.min_distance) {
          f.min_distance = d;
          f.p1_at_min = agents[0].state.p_W;
          f.p2_at_min = agents[1].state.p_W;
        }
      }
    }
    for (std::size_t i = 0; i < agents.size(); ++i) {
      agents[i].state = sg.model(i).step(agents[i].state, out[i].command);
      f.trace.push_back(agents[i].state);
    }
  }
  return f;
}

// Head-on on the x axis: agent 1 from (0, 0) east, agent 2 from (600, 0) west.
std::vector<Start> head_on() {
  return {Start{Eigen::Vector3d(0, 0, 0), 0.0, Eigen::Vector3d(3000, 0, 0)},
          Start{Eigen::Vector3d(600, 0, 0), kPi, Eigen::Vector3d(-3000, 0, 0)}};
}

// Crossing at right angles: both reach (300, 0) at t = 15 s.
std::vector<Start> crossing() {
  return {Start{Eigen::Vector3d(0, 0, 0), 0.0, Eigen::Vector3d(3000, 0, 0)},
          Start{Eigen::Vector3d(300, -300, 0), kPi / 2.0, Eigen::Vector3d(300, 3000, 0)}};
}

// Nearly parallel, converging at 0.1 rad onto one point 600 m ahead (a slow closing, |v_r| 2 m/s).
std::vector<Start> converging() {
  return {Start{Eigen::Vector3d(0, 0, 0), 0.0, Eigen::Vector3d(3000, 0, 0)},
          Start{Eigen::Vector3d(0, 60.2, 0), -0.1, Eigen::Vector3d(3000, -240, 0)}};
}

TEST(Separation, HeadOnPairCollidesWithoutIt) {
  const SwarmGuidance sg(pair_spec(head_on(), false));
  const Flight f = fly(sg, head_on(), 25.0);
  EXPECT_LT(f.min_distance, 1.0);
  EXPECT_EQ(f.separating_ticks, 0);
}

TEST(Separation, HeadOnPairKeepsRsepAndBothPassOnTheRight) {
  const SwarmGuidance sg(pair_spec(head_on(), true));
  const Flight f = fly(sg, head_on(), 25.0);
  // R_g = 16.5 m is what the cone aims for; R_sep = 15 m is what must hold.
  EXPECT_GE(f.min_distance, kRsep);
  EXPECT_GT(f.separating_ticks, 0);
  // Both turned right: agent 1 (eastbound) passes south of agent 2 (westbound).
  EXPECT_LT(f.p1_at_min.y(), f.p2_at_min.y());
}

TEST(Separation, CrossingPairKeepsRsep) {
  const SwarmGuidance off(pair_spec(crossing(), false));
  EXPECT_LT(fly(off, crossing(), 30.0).min_distance, 1.0);
  const SwarmGuidance on(pair_spec(crossing(), true));
  EXPECT_GE(fly(on, crossing(), 30.0).min_distance, kRsep);
}

TEST(Separation, SlowlyConvergingPairKeepsRsep) {
  // The case where turning both velocities the same way (the DG rate law with β ≈ 1) cannot
  // help: the pair must diverge, each taking half of the change of relative velocity.
  const SwarmGuidance off(pair_spec(converging(), false));
  EXPECT_LT(fly(off, converging(), 40.0).min_distance, kRsep / 2.0);
  const SwarmGuidance on(pair_spec(converging(), true));
  EXPECT_GE(fly(on, converging(), 40.0).min_distance, kRsep);
}

TEST(Separation, ParkedAgentIsPassedAlone) {
  // Agent 2 has arrived and holds still in agent 1's path: agent 1 takes the whole change.
  const std::vector<Start> s = {Start{Eigen::Vector3d(0, 0, 0), 0.0, Eigen::Vector3d(3000, 0, 0)},
                                Start{Eigen::Vector3d(300, 0, 0), 0.0, Eigen::Vector3d(300, 0, 0)}};
  const SwarmGuidance sg(pair_spec(s, true));
  std::vector<AgentSnapshot> agents(2);
  agents[0].id = 1;
  agents[0].state.V = 20.0;
  agents[1].id = 2;
  agents[1].state.p_W = s[1].p_W;
  agents[1].state.V = 20.0;
  agents[1].arrived = true;
  GroupTable table = sg.rejoin(sg.rejoin(GroupTable{}, 1, 1, 0.0, nullptr), 2, 2, 0.0, nullptr);
  double min_d = std::numeric_limits<double>::infinity();
  const std::vector<TrackSet> tracks;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    const StepInput in{k, static_cast<double>(k) * 0.01, agents, tracks};
    table = sg.update_groups(table, in, nullptr);
    agents[0].state = sg.model(0).step(agents[0].state, sg.command(1, table, in).command);
    min_d = std::min(min_d, (agents[0].state.p_W - agents[1].state.p_W).norm());
  }
  EXPECT_GE(min_d, kRsep);
}

TEST(Separation, HoldingFormationIsUntouched) {
  // The paper's V in one group, flying straight and holding its slots: the commands are the same,
  // bit for bit, with separation on and off.
  SwarmSpec spec;
  const std::vector<Eigen::Vector3d> slots = v_formation_slots(5, 45.0 * kDegToRad, 30.0);
  std::vector<Start> starts;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d slot = slots[static_cast<std::size_t>(i)];
    starts.push_back(Start{slot, 0.0, Eigen::Vector3d(3000, 0, 0) + slot});
  }
  const SwarmGuidance on(pair_spec(starts, true));
  const SwarmGuidance off(pair_spec(starts, false));
  const Flight a = fly(on, starts, 20.0, true);
  const Flight b = fly(off, starts, 20.0, true);
  EXPECT_EQ(a.separating_ticks, 0);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].p_W, b.trace[i].p_W) << "state " << i;
    ASSERT_EQ(a.trace[i].psi, b.trace[i].psi) << "state " << i;
  }
}

TEST(Separation, ParallelGroupsAreUntouched) {
  // Two groups flying side by side 30 m apart: no conflict, no override.
  const std::vector<Start> s = {
      Start{Eigen::Vector3d(0, 0, 0), 0.0, Eigen::Vector3d(3000, 0, 0)},
      Start{Eigen::Vector3d(0, 30, 0), 0.0, Eigen::Vector3d(3000, 30, 0)}};
  const SwarmGuidance sg(pair_spec(s, true));
  const Flight f = fly(sg, s, 20.0);
  EXPECT_EQ(f.separating_ticks, 0);
  EXPECT_NEAR(f.min_distance, 30.0, 1e-6);
}

TEST(Separation, SameGroupIsLeftToSlotKeepingUnlessAsked) {
  // Two members of one group on a collision course (a formation that is not holding): the
  // separation acts only with same_group.
  SwarmSpec spec = pair_spec(head_on(), true);
  std::vector<AgentSnapshot> agents(2);
  agents[0].id = 1;
  agents[0].state.V = 20.0;
  agents[1].id = 2;
  agents[1].state.p_W = Eigen::Vector3d(100, 0, 0);
  agents[1].state.psi = kPi;
  agents[1].state.V = 20.0;
  const std::vector<TrackSet> tracks;
  const StepInput in{0, 0.0, agents, tracks};
  const SwarmGuidance apart(spec);
  EXPECT_EQ(apart.command(1, apart.initial_groups(), in).separating_from, kNoAgent);
  EXPECT_EQ(apart.command(2, apart.initial_groups(), in).separating_from, kNoAgent);
  spec.params.separation.same_group = true;
  const SwarmGuidance together(spec);
  EXPECT_EQ(together.command(1, together.initial_groups(), in).separating_from, 2U);
  EXPECT_EQ(together.command(2, together.initial_groups(), in).separating_from, 1U);
}

TEST(Separation, DeterministicRun) {
  const SwarmGuidance sg(pair_spec(crossing(), true));
  const Flight a = fly(sg, crossing(), 30.0);
  const Flight b = fly(sg, crossing(), 30.0);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].p_W, b.trace[i].p_W) << "state " << i;
  }
}

TEST(Separation, SideIsTheSameForBothAgentsOfAPair) {
  // No mirrored choice: whichever agent asks, the pair gets one side, bit for bit.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-300.0, 300.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> speed(15.0, 25.0);
  for (int n = 0; n < 2000; ++n) {
    AgentSnapshot a;
    a.id = 3;
    a.state.p_W = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
    a.state.psi = ang(rng);
    a.state.V = speed(rng);
    AgentSnapshot b;
    b.id = 8;
    b.state.p_W = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
    b.state.psi = ang(rng);
    b.state.V = speed(rng);
    ASSERT_EQ(separation_side(a, b, 0.1), separation_side(b, a, 0.1)) << n;
  }
}

TEST(Separation, TieBandTurnsHeadOnPairsRight) {
  AgentSnapshot a;
  a.id = 1;
  a.state.V = 20.0;
  AgentSnapshot b;
  b.id = 2;
  b.state.p_W = Eigen::Vector3d(400, 0, 0);
  b.state.psi = kPi;
  b.state.V = 20.0;
  EXPECT_EQ(separation_side(a, b, 0.1), Side::kRight);
  // σ ≈ +0.05 rad (inside the band): still right; ≈ +0.25 rad (outside): the closest, left.
  b.state.p_W = Eigen::Vector3d(400, -20, 0);
  EXPECT_EQ(separation_side(a, b, 0.1), Side::kRight);
  b.state.p_W = Eigen::Vector3d(400, -100, 0);
  EXPECT_EQ(separation_side(a, b, 0.1), Side::kLeft);
  EXPECT_EQ(separation_side(a, b, 0.0), Side::kLeft);
}

TEST(Separation, NonFiniteAgentsAreIgnoredAndCommandsStayFinite) {
  const SwarmGuidance sg(pair_spec(head_on(), true));
  std::vector<AgentSnapshot> agents(2);
  agents[0].id = 1;
  agents[0].state.V = 20.0;
  agents[1].id = 2;
  agents[1].state.p_W = Eigen::Vector3d(50, std::nan(""), 0);
  agents[1].state.psi = kPi;
  agents[1].state.V = 20.0;
  const GroupTable table =
      sg.rejoin(sg.rejoin(GroupTable{}, 1, 1, 0.0, nullptr), 2, 2, 0.0, nullptr);
  const std::vector<TrackSet> tracks;
  const StepInput in{0, 0.0, agents, tracks};
  const AgentOutput o = sg.command(1, table, in);
  EXPECT_EQ(o.separating_from, kNoAgent);
  EXPECT_TRUE(std::isfinite(o.command.psi_c) && std::isfinite(o.command.V_c));
  const AgentOutput nan_self = sg.command(2, table, in);
  EXPECT_EQ(nan_self.separating_from, kNoAgent);
  EXPECT_TRUE(std::isfinite(nan_self.command.psi_c) && std::isfinite(nan_self.command.V_c));
  EXPECT_EQ(separation_side(agents[0], agents[1], 0.1), Side::kNone);
  SeparationParams sp;
  EXPECT_EQ(separation_threat(agents[1], agents, {}, sp, AvoidanceParams{}).other, kNoAgent);
}

}  // namespace
}  // namespace skein::guidance
