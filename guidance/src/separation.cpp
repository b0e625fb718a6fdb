#include "skein/guidance/separation.hpp"

#include <algorithm>
#include <cmath>

#include "skein/guidance/angles.hpp"
#include "skein/guidance/collision_cone.hpp"

namespace skein::guidance {
namespace {

bool finite_snapshot(const AgentSnapshot& a) {
  return a.state.p_W.allFinite() && std::isfinite(a.state.V) && std::isfinite(a.state.gamma) &&
         std::isfinite(a.state.psi);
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
                                   std::span<const AgentId> ignore, const SeparationParams& sp,
                                   const AvoidanceParams& ap) {
  SeparationThreat best;
  if (!finite_snapshot(self) || self.arrived || !self.alive) {
    return best;
  }
  const double r_g = guidance_radius(ap, sp.radius);
  const Eigen::Vector3d v_self = velocity_W(self.state);
  for (const AgentSnapshot& other : agents) {
    if (other.id == self.id || !other.alive || !finite_snapshot(other) ||
        std::find(ignore.begin(), ignore.end(), other.id) != ignore.end()) {
      continue;
    }
    const Eigen::Vector3d v_other = agent_velocity_W(other);
    const ConeResult c = analyze_cone(other.state.p_W - self.state.p_W, v_self - v_other, r_g);
    if (!c.conflict || c.t_cpa > sp.horizon ||
        (best.other != kNoAgent && !(c.t_cpa < best.t_cpa))) {
      continue;
    }
    best.other = other.id;
    best.t_cpa = c.t_cpa;
    best.d_miss = c.d_miss;
    best.side = separation_side(self, other, sp.tie_band);
    DgInput in;
    in.p_W = self.state.p_W;
    in.v_ref_W = v_self;
    in.p_obs_W = other.state.p_W;
    in.v_obs_W = v_other;
    in.safety_radius = sp.radius;
    in.side = best.side;
    best.dg = dg_horizontal(in, ap);
  }
  return best;
}

}  // namespace skein::guidance
