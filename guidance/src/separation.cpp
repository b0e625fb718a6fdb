#include "skein/guidance/separation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "skein/guidance/angles.hpp"
#include "skein/guidance/collision_cone.hpp"

namespace skein::guidance {
namespace {

bool finite_snapshot(const AgentSnapshot& a) {
  return a.state.p_W.allFinite() && std::isfinite(a.state.V) && std::isfinite(a.state.gamma) &&
         std::isfinite(a.state.psi);
}

// Time until the straight relative path of a conflict enters the circle of radius R (0 inside).
double time_to_enter(const ConeResult& c, double v_r, double radius) {
  if (c.inside || v_r < kTinySpeed) {
    return 0.0;
  }
  return std::max(0.0,
                  c.t_cpa - std::sqrt(std::max(0.0, radius * radius - c.d_miss * c.d_miss)) / v_r);
}

// The desired own horizontal velocity: the pair's relative velocity turned onto the tangent of
// side s (outward-tilted inside R_g, §3.4, at least kSeparationEscapeSpeed), `share` of that
// change taken by this agent.
Eigen::Vector3d desired_velocity(const Eigen::Vector3d& r, const Eigen::Vector3d& v_self,
                                 const Eigen::Vector3d& v_r, double r_g, Side side, double share,
                                 const AvoidanceParams& ap) {
  const Eigen::Vector2d r2 = r.head<2>();
  const Eigen::Vector2d v_r2 = v_r.head<2>();
  const double d = r2.norm();
  const double lambda = std::atan2(r2.y(), r2.x());
  double alpha = 0.0;
  double speed = v_r2.norm();
  if (d <= r_g) {
    alpha = kPi / 2.0 + std::min(kPi / 2.0, ap.c_in * (r_g - d) / r_g);
    speed = std::max(speed, kSeparationEscapeSpeed);
  } else {
    alpha = std::asin(r_g / d);
  }
  const double theta = lambda + sign(side) * alpha;
  const Eigen::Vector2d v_r_hat(speed * std::cos(theta), speed * std::sin(theta));
  const Eigen::Vector2d v = v_self.head<2>() + share * (v_r_hat - v_r2);
  return Eigen::Vector3d(v.x(), v.y(), 0.0);
}

// How far apart two agents closing at most at closing_max can be and still reach R_g within the
// horizon, with a margin far above rounding. One formula for ThreatSearch::consider's first test
// and the index's search radius, so that the radius is never below a pair's reach.
double reach_of(double r_g, double closing_max, double horizon) {
  return (r_g + closing_max * horizon * (1.0 + 1e-9)) * (1.0 + 1e-9);
}

}  // namespace

Eigen::Vector3d agent_velocity_W(const AgentSnapshot& a) {
  return a.arrived ? Eigen::Vector3d::Zero() : velocity_W(a.state);
}

Side separation_side(const AgentSnapshot& a, const AgentSnapshot& b, double tie_band) {
  if (!finite_snapshot(a) || !finite_snapshot(b)) {
    return Side::kNone;
  }
  const AgentSnapshot& lo = a.id < b.id ? a : b;
  const AgentSnapshot& hi = a.id < b.id ? b : a;
  const Eigen::Vector3d r = hi.state.p_W - lo.state.p_W;
  const Eigen::Vector3d v_r = agent_velocity_W(lo) - agent_velocity_W(hi);
  if (std::hypot(v_r.x(), v_r.y()) < kTinySpeed || std::hypot(r.x(), r.y()) < kTiny) {
    return Side::kRight;  // no direction to compare: the convention
  }
  const double sigma = wrap(std::atan2(v_r.y(), v_r.x()) - std::atan2(r.y(), r.x()));
  if (std::abs(sigma) <= tie_band) {
    return Side::kRight;
  }
  return sigma > 0.0 ? Side::kLeft : Side::kRight;
}

namespace {

// One agent's search for its most urgent conflict, fed the other agents in the order of
// `agents`, from the scan of all of them or from the index's cells (the same sequence, less the
// agents the index knows are out of reach).
class ThreatSearch {
 public:
  ThreatSearch(const AgentSnapshot& self, std::span<const AgentId> own_group,
               const SeparationParams& sp, const AvoidanceParams& ap)
      : self_(self),
        own_group_(own_group),
        sp_(sp),
        ap_(ap),
        r_g_(guidance_radius(ap, sp.radius)),
        // Group members are sorted by id (Group::members): a binary search, not a scan, per
        // other agent (a scan made this cubic in the swarm size); a scan for an unsorted list
        // all the same.
        sorted_(std::is_sorted(own_group.begin(), own_group.end())) {}

  // Whether self can be in conflict at all (finite, alive, not arrived).
  bool active() const { return finite_snapshot(self_) && !self_.arrived && self_.alive; }

  // Self's velocity_W(), when the caller has it already (the same value).
  void set_own_velocity(const Eigen::Vector3d& v) { v_own_ = v; }

  // One other agent, agents[j]; v_other: its agent_velocity_W(), or null to compute it here.
  void consider(const AgentSnapshot& other, std::size_t j, const Eigen::Vector3d* v_other) {
    // The cheap tests first: this runs for every pair of agents and tick.
    if (other.id == self_.id || !other.alive) {
      return;
    }
    const Eigen::Vector3d r = other.state.p_W - self_.state.p_W;
    // Out of reach even at the largest closing speed |V_self| + |V_other| (|v_r| cannot exceed
    // it), with a margin far above rounding: the horizon test below would skip it too, so the
    // result is the same, without the other's velocity (sin, cos) or a square root for most
    // pairs. A non-finite other is never skipped here (NaN compares false): the test after is.
    const double closing_max =
        std::abs(self_.state.V) + (other.arrived ? 0.0 : std::abs(other.state.V));
    const double reach = reach_of(r_g_, closing_max, sp_.horizon);
    if (r.squaredNorm() > reach * reach) {
      return;
    }
    if ((!other.arrived && in_own_group(other.id)) || !finite_snapshot(other)) {
      return;
    }
    if (!v_own_) {
      v_own_ = velocity_W(self_.state);
    }
    const Eigen::Vector3d& v_self = *v_own_;
    const Eigen::Vector3d v_r = v_self - (v_other != nullptr ? *v_other : agent_velocity_W(other));
    // Beyond reach at this relative velocity, decided without a square root where the margin
    // is wide: (R_g + |v_r| h)² ≤ 2 (R_g² + |v_r|² h²), so a squared range above twice that
    // (and a little more, for rounding) fails the test below for certain.
    const double r2 = r.squaredNorm();
    const double vh2 = v_r.squaredNorm() * sp_.horizon * sp_.horizon;
    if (r2 > 2.0 * (r_g_ * r_g_ + vh2) * (1.0 + 1e-6)) {
      return;
    }
    if (r.norm() - r_g_ > v_r.norm() * sp_.horizon) {
      return;  // cannot reach R_g within the horizon: no cone needed
    }
    const ConeResult c = cone_test(r, v_r, r_g_);
    if (!c.conflict) {
      return;  // clear, or inside R_g and receding
    }
    // Never NaN (time_to_enter's max), so the smallest (t_in, j) is one agent whatever the
    // order the agents come in: the first of the smallest t_in in the order of `agents`.
    const double t_in = time_to_enter(c, v_r.norm(), r_g_);
    if (t_in > sp_.horizon ||
        (best_.other != kNoAgent && !(t_in < best_.t_in || (t_in == best_.t_in && j < best_j_)))) {
      return;
    }
    best_j_ = j;
    best_.other = other.id;
    best_.t_in = t_in;
    best_.d = c.d;
    best_.side = separation_side(self_, other, sp_.tie_band);
    // Reciprocal: the other agent, seeing the same pair, takes the other half (an arrived agent
    // does not move: this one takes all of it).
    best_.v_des_W =
        desired_velocity(r, v_self, v_r, r_g_, best_.side, other.arrived ? 1.0 : 0.5, ap_);
  }

  const SeparationThreat& best() const { return best_; }

 private:
  bool in_own_group(AgentId id) const {
    return sorted_ ? std::binary_search(own_group_.begin(), own_group_.end(), id)
                   : std::find(own_group_.begin(), own_group_.end(), id) != own_group_.end();
  }

  const AgentSnapshot& self_;
  std::span<const AgentId> own_group_;
  const SeparationParams& sp_;
  const AvoidanceParams& ap_;
  double r_g_;
  bool sorted_;
  std::optional<Eigen::Vector3d> v_own_;  // computed for the first candidate only
  SeparationThreat best_;
  std::size_t best_j_ = 0;  // index in `agents` of best_.other
};

// The largest number of grid cells per agent: a wider grid (agents far apart, small reach)
// takes wider cells instead, which only adds candidates.
constexpr double kCellsPerAgent = 4.0;

}  // namespace

SeparationThreat separation_threat(const AgentSnapshot& self, std::span<const AgentSnapshot> agents,
                                   std::span<const AgentId> own_group, const SeparationParams& sp,
                                   const AvoidanceParams& ap) {
  ThreatSearch search(self, own_group, sp, ap);
  if (!search.active()) {
    return search.best();
  }
  for (std::size_t j = 0; j < agents.size(); ++j) {
    search.consider(agents[j], j, nullptr);
  }
  return search.best();
}

SeparationThreat separation_threat(std::size_t self_index, std::span<const AgentSnapshot> agents,
                                   const SeparationIndex& index, std::span<const AgentId> own_group,
                                   const SeparationParams& sp, const AvoidanceParams& ap) {
  if (self_index >= agents.size()) {
    return SeparationThreat{};
  }
  if (!index.covers(agents)) {
    return separation_threat(agents[self_index], agents, own_group, sp, ap);
  }
  const AgentSnapshot& self = agents[self_index];
  ThreatSearch search(self, own_group, sp, ap);
  if (!search.active()) {
    return search.best();
  }
  search.set_own_velocity(index.velocity(self_index));  // agent_velocity_W: self has not arrived
  // The largest reach of ThreatSearch::consider's first test from self: its closing speed is at
  // most |V_self| + the largest |V| in the index.
  const double radius = reach_of(guidance_radius(ap, sp.radius),
                                 std::abs(self.state.V) + index.max_speed(), sp.horizon);
  const bool searched = index.for_each_near(self_index, radius, [&](std::size_t j) {
    search.consider(agents[j], j, &index.velocity(j));
  });
  if (!searched) {
    for (std::size_t j = 0; j < agents.size(); ++j) {
      search.consider(agents[j], j, &index.velocity(j));
    }
  }
  return search.best();
}

void SeparationIndex::build(std::span<const AgentSnapshot> agents, const SeparationParams& sp,
                            const AvoidanceParams& ap) {
  agents_ = agents;
  const std::size_t n = agents.size();
  velocity_.assign(n, Eigen::Vector3d::Zero());
  in_cell_.assign(n, 0);
  any_arrived_ = false;
  usable_ = false;
  v_max_ = 0.0;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    const AgentSnapshot& a = agents[i];
    any_arrived_ = any_arrived_ || a.arrived;
    if (!a.alive || !finite_snapshot(a)) {
      continue;  // skipped by every search: in no cell, its velocity never read
    }
    in_cell_[i] = 1;
    velocity_[i] = agent_velocity_W(a);
    v_max_ = std::max(v_max_, std::abs(a.state.V));
    const double x = a.state.p_W.x();
    const double y = a.state.p_W.y();
    x_min = any ? std::min(x_min, x) : x;
    x_max = any ? std::max(x_max, x) : x;
    y_min = any ? std::min(y_min, y) : y;
    y_max = any ? std::max(y_max, y) : y;
    any = true;
  }
  // Cells half as wide as a typical search radius (R_g + 2 V_max × horizon): a search then looks
  // at about 5 × 5 of them. The width only decides how many agents a search looks at, never
  // which it finds.
  const double width = x_max - x_min;
  const double height = y_max - y_min;
  double cell = 0.5 * (guidance_radius(ap, sp.radius) + 2.0 * v_max_ * sp.horizon);
  if (!any || !std::isfinite(cell) || !std::isfinite(width) || !std::isfinite(height)) {
    return;  // no agent to find, or no usable width: the searches scan everyone
  }
  // At most kCellsPerAgent cells per agent: agents spread far apart take wider cells.
  const double max_cells = kCellsPerAgent * static_cast<double>(n) + 16.0;
  cell = std::max({cell, width / max_cells, height / max_cells, 1e-3});
  while ((width / cell + 1.0) * (height / cell + 1.0) > max_cells) {
    cell *= 1.5;
  }
  cell_ = cell;
  x0_ = x_min;
  y0_ = y_min;
  nx_ = static_cast<std::int64_t>(width / cell) + 1;
  ny_ = static_cast<std::int64_t>(height / cell) + 1;
  const auto cells = static_cast<std::size_t>(nx_ * ny_);
  const auto cell_of = [&](const AgentSnapshot& a) {
    const auto cx = std::min(nx_ - 1, static_cast<std::int64_t>((a.state.p_W.x() - x0_) / cell));
    const auto cy = std::min(ny_ - 1, static_cast<std::int64_t>((a.state.p_W.y() - y0_) / cell));
    return static_cast<std::size_t>(cy * nx_ + cx);
  };
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (in_cell_[i] != 0) {
      ++cell_start_[cell_of(agents[i]) + 1];
    }
  }
  for (std::size_t c = 0; c < cells; ++c) {
    cell_start_[c + 1] += cell_start_[c];
  }
  members_.assign(cell_start_[cells], 0);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (in_cell_[i] != 0) {
      members_[fill_[cell_of(agents[i])]++] = static_cast<std::uint32_t>(i);
    }
  }
  usable_ = true;
}

}  // namespace skein::guidance
