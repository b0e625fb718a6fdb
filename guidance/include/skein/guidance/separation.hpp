// Agent-to-agent separation (beyond the paper, which has no inter-agent avoidance; the law, its
// activation and the side rule: docs/architecture.md, "Agent-to-agent separation").
//
// Another agent is a moving obstacle of protective radius R_sep. The collision cone of
// GUIDANCE.md §3 with the guidance radius R_g = (1 + ε_g) R_sep finds the conflicts; the most
// urgent one is resolved reciprocally: the pair's relative velocity is turned onto the tangent of
// the agreed side (§3.3, with the inside-circle tilt of §3.4), and each agent takes half of that
// change of relative velocity in its own velocity (all of it against an agent that has arrived
// and holds still). Everything is a pure function of the agents' snapshot, so the reference
// simulator and every distributed agent compute the same.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"

namespace skein::guidance {

// Inside R_g the desired relative velocity has at least this speed, pointing outward [m/s].
inline constexpr double kSeparationEscapeSpeed = 2.0;

// The side both agents of a pair steer to, the same for either agent of the pair: σ, the angle of
// the relative velocity from the line of sight, is computed in the frame of the lower id (r = p_hi
// − p_lo, v_r = v_lo − v_hi), whose value is the same seen from either agent. |σ| ≤ tie_band:
// right (head-on, both turn right, as ships do); otherwise the closest tangent (σ > 0: left).
// Both agents then turn their relative velocity the same way, so their changes add up instead of
// cancelling. Planar (x, y); kNone when a state is not finite.
Side separation_side(const AgentSnapshot& a, const AgentSnapshot& b, double tie_band);

// The most urgent conflict of one agent with another, and what this agent does about it.
struct SeparationThreat {
  AgentId other = kNoAgent;  // kNoAgent: no conflict within the horizon
  double t_in = 0.0;         // time until the straight relative path enters R_g; 0 inside [s]
  double d = 0.0;            // range [m]
  Side side = Side::kNone;   // separation_side() of the pair
  Eigen::Vector3d v_des_W = Eigen::Vector3d::Zero();  // desired own velocity (horizontal) [m/s]
};

// Velocity of an agent as the others see it: zero once it has arrived (it holds its position).
Eigen::Vector3d agent_velocity_W(const AgentSnapshot& a);

// The conflict of self with the smallest t_in among the alive, finite agents of `agents` (itself
// left out, and the members of `own_group` that have not arrived: slot keeping holds those
// apart): a conflict of the collision cone of radius R_g (3D), closing, with t_in ≤ horizon.
// Ties go to the first in `agents` (spec order: the lowest id). No threat when self is not
// finite, not alive or has arrived. Never throws, never allocates.
SeparationThreat separation_threat(const AgentSnapshot& self, std::span<const AgentSnapshot> agents,
                                   std::span<const AgentId> own_group, const SeparationParams& sp,
                                   const AvoidanceParams& ap);

// A grid over the agents' horizontal positions and their velocities, built once per tick over
// the whole swarm, so that each agent's separation_threat looks only at the agents in the cells
// around it instead of at all N (N² pairs a tick in the reference simulator). Exact: the cells
// searched for an agent cover the largest reach of separation_threat's first test from it (R_g
// plus its speed and the largest other speed, times the horizon), so every agent that passes
// that test is among them; each velocity is the one agent_velocity_W() gives; and the most urgent
// conflict is the one of smallest (t_in, index in `agents`), whatever the order the cells give
// the agents in. So the threat is the one the scan of all agents finds, bit for bit. Agents that
// are not alive or not finite are in no cell (the scan skips them too).
class SeparationIndex {
 public:
  // Over `agents` (kept by reference: they must outlive the index and not change while it is
  // used). Allocates; rebuilding reuses the storage.
  void build(std::span<const AgentSnapshot> agents, const SeparationParams& sp,
             const AvoidanceParams& ap);
  // Built over these agents (the same span).
  bool covers(std::span<const AgentSnapshot> agents) const {
    return agents.data() == agents_.data() && agents.size() == agents_.size();
  }
  bool any_arrived() const { return any_arrived_; }

  // Calls f(j) for the index j into `agents` of every agent in the cells within `radius` [m] of
  // agent i (horizontally; i itself included), in no particular order. Whether it was a cell
  // search: false when agent i is in no cell or the grid could not be built (no finite width),
  // and then f was not called.
  template <class F>
  bool for_each_near(std::size_t i, double radius, F&& f) const;

  // agent_velocity_W() of agents[j], for an agent in a cell (alive and finite; zero otherwise).
  const Eigen::Vector3d& velocity(std::size_t j) const { return velocity_[j]; }
  bool in_cell(std::size_t j) const { return j < in_cell_.size() && in_cell_[j] != 0; }
  double max_speed() const { return v_max_; }  // the largest |V| of an agent in a cell [m/s]

 private:
  std::span<const AgentSnapshot> agents_;
  std::vector<Eigen::Vector3d> velocity_;  // agent_velocity_W() of each agent (zero if not finite)
  std::vector<std::uint8_t> in_cell_;      // 1: alive and finite, in a cell
  std::vector<std::uint32_t> cell_start_;  // cells' ranges in members_, row by row (cells + 1)
  std::vector<std::uint32_t> members_;     // agent indices, by cell
  std::vector<std::uint32_t> fill_;        // build()'s scratch
  double x0_ = 0.0, y0_ = 0.0, cell_ = 0.0, v_max_ = 0.0;
  std::int64_t nx_ = 0, ny_ = 0;
  bool any_arrived_ = false;
  bool usable_ = false;
};

template <class F>
bool SeparationIndex::for_each_near(std::size_t i, double radius, F&& f) const {
  if (!usable_ || i >= in_cell_.size() || in_cell_[i] == 0 || !(radius >= 0.0)) {
    return false;
  }
  // The cells that the square of half-side radius around agent i touches (the radius widened far
  // above the rounding of the cell arithmetic), clamped to the grid: a row's cells are
  // consecutive in members_, so each row is one range.
  const double r = radius * (1.0 + 1e-6) + 1e-6;
  const double x = agents_[i].state.p_W.x() - x0_;
  const double y = agents_[i].state.p_W.y() - y0_;
  const auto lo = [&](double v, std::int64_t n) {
    return std::clamp<double>(std::floor((v - r) / cell_), 0.0, static_cast<double>(n - 1));
  };
  const auto hi = [&](double v, std::int64_t n) {
    return std::clamp<double>(std::floor((v + r) / cell_), 0.0, static_cast<double>(n - 1));
  };
  const auto x_lo = static_cast<std::int64_t>(lo(x, nx_));
  const auto x_hi = static_cast<std::int64_t>(hi(x, nx_));
  const auto y_lo = static_cast<std::int64_t>(lo(y, ny_));
  const auto y_hi = static_cast<std::int64_t>(hi(y, ny_));
  for (std::int64_t row = y_lo; row <= y_hi; ++row) {
    const auto first = static_cast<std::size_t>(row * nx_ + x_lo);
    const auto last = static_cast<std::size_t>(row * nx_ + x_hi) + 1;
    for (std::uint32_t q = cell_start_[first]; q < cell_start_[last]; ++q) {
      f(static_cast<std::size_t>(members_[q]));
    }
  }
  return true;
}

// separation_threat() with the index built over `agents` this tick (self is agents[self_index]):
// the same result, from the agents near self only. Falls back to the scan of all agents when the
// index does not cover `agents`. Never throws, never allocates.
SeparationThreat separation_threat(std::size_t self_index, std::span<const AgentSnapshot> agents,
                                   const SeparationIndex& index, std::span<const AgentId> own_group,
                                   const SeparationParams& sp, const AvoidanceParams& ap);

}  // namespace skein::guidance
