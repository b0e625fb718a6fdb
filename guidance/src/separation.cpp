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

SeparationThreat separation_threat(const AgentSnapshot& self, std::span<const AgentSnapshot> agents,
                                   std::span<const AgentId> own_group, const SeparationParams& sp,
                                   const AvoidanceParams& ap) {
  SeparationThreat best;
  if (!finite_snapshot(self) || self.arrived || !self.alive) {
    return best;
  }
  const double r_g = guidance_radius(ap, sp.radius);
  std::optional<Eigen::Vector3d> v_own;  // computed for the first candidate only
  // Group members are sorted by id (Group::members): a binary search, not a scan, per other
  // agent (a scan made this cubic in the swarm size); a scan for an unsorted list all the same.
  const bool sorted = std::is_sorted(own_group.begin(), own_group.end());
  const auto in_own_group = [&](AgentId id) {
    return sorted ? std::binary_search(own_group.begin(), own_group.end(), id)
                  : std::find(own_group.begin(), own_group.end(), id) != own_group.end();
  };
  for (const AgentSnapshot& other : agents) {
    // The cheap tests first: this runs for every pair of agents and tick.
    if (other.id == self.id || !other.alive) {
      continue;
    }
    const Eigen::Vector3d r = other.state.p_W - self.state.p_W;
    // Out of reach even at the largest closing speed |V_self| + |V_other| (|v_r| cannot exceed
    // it), with a margin far above rounding: the horizon test below would skip it too, so the
    // result is the same, without the other's velocity (sin, cos) or a square root for most
    // pairs. A non-finite other is never skipped here (NaN compares false): the test after is.
    const double closing_max =
        std::abs(self.state.V) + (other.arrived ? 0.0 : std::abs(other.state.V));
    const double reach = (r_g + closing_max * sp.horizon * (1.0 + 1e-9)) * (1.0 + 1e-9);
    if (r.squaredNorm() > reach * reach) {
      continue;
    }
    if ((!other.arrived && in_own_group(other.id)) || !finite_snapshot(other)) {
      continue;
    }
    if (!v_own) {
      v_own = velocity_W(self.state);
    }
    const Eigen::Vector3d& v_self = *v_own;
    const Eigen::Vector3d v_r = v_self - agent_velocity_W(other);
    if (r.norm() - r_g > v_r.norm() * sp.horizon) {
      continue;  // cannot reach R_g within the horizon: no cone needed
    }
    const ConeResult c = analyze_cone(r, v_r, r_g);
    if (!c.conflict) {
      continue;  // clear, or inside R_g and receding
    }
    const double t_in = time_to_enter(c, v_r.norm(), r_g);
    if (t_in > sp.horizon || (best.other != kNoAgent && !(t_in < best.t_in))) {
      continue;
    }
    best.other = other.id;
    best.t_in = t_in;
    best.d = c.d;
    best.side = separation_side(self, other, sp.tie_band);
    // Reciprocal: the other agent, seeing the same pair, takes the other half (an arrived agent
    // does not move: this one takes all of it).
    best.v_des_W = desired_velocity(r, v_self, v_r, r_g, best.side, other.arrived ? 1.0 : 0.5, ap);
  }
  return best;
}

}  // namespace skein::guidance
