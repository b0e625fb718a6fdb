#include "skein/guidance/types.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "skein/guidance/group.hpp"
#include "skein/guidance/swarm_guidance.hpp"

namespace skein::guidance {

Eigen::Vector3d velocity_W(const VehicleState& x) {
  const double c = std::cos(x.gamma);
  return Eigen::Vector3d(x.V * c * std::cos(x.psi), x.V * c * std::sin(x.psi),
                         x.V * std::sin(x.gamma));
}

namespace {

// The name of an enumerator from its enum's table of names (the enumerators are 0, 1, 2, ... in
// table order, which each table's static_assert holds to its last enumerator); "unknown" for a
// value beyond it (a byte off the wire).
template <class Enum, std::size_t N>
const char* name_of(Enum e, const std::array<const char*, N>& names) {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "unknown";
}

}  // namespace

const char* to_string(GroupMode m) {
  static constexpr std::array kNames{"cruise", "avoid", "arrived"};
  static_assert(static_cast<std::size_t>(GroupMode::kArrived) + 1 == kNames.size());
  return name_of(m, kNames);
}

const char* to_string(AvoidPlane p) {
  return p == AvoidPlane::kVertical ? "vertical" : "horizontal";
}

const char* to_string(EventType e) {
  static constexpr std::array kNames{"avoid_start",    "avoid_end",      "split",
                                     "limit_clip",     "arrived",        "member_lost",
                                     "leader_changed", "agent_rejoined", "group_reformed"};
  static_assert(static_cast<std::size_t>(EventType::kGroupReformed) + 1 == kNames.size());
  return name_of(e, kNames);
}

GuidanceEvent group_event(EventType type, const Group& g, double t) {
  GuidanceEvent e;
  e.type = type;
  e.t = t;
  e.group = g.id;
  e.leader = g.leader;
  e.members = g.members;
  e.side = g.side;
  e.plane = g.plane;
  e.commanding = g.commanding;
  e.obstacle = g.obstacle;
  e.omega_lim = g.omega_lim;
  return e;
}

void emit_event(std::vector<GuidanceEvent>* events, GuidanceEvent e) {
  if (events != nullptr) {
    events->push_back(std::move(e));
  }
}

const char* to_string(Status s) {
  static constexpr std::array kNames{
      "ok",       "non_finite_input", "unknown_agent", "clamped_to_limit", "no_feasible_velocity",
      "intrusion"};
  static_assert(static_cast<std::size_t>(Status::kIntrusion) + 1 == kNames.size());
  return name_of(s, kNames);
}

}  // namespace skein::guidance
