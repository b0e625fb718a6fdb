#include "skein/guidance/types.hpp"

#include <cmath>

#include "skein/guidance/group.hpp"
#include "skein/guidance/swarm_guidance.hpp"

namespace skein::guidance {

Eigen::Vector3d velocity_W(const VehicleState& x) {
  const double c = std::cos(x.gamma);
  return Eigen::Vector3d(x.V * c * std::cos(x.psi), x.V * c * std::sin(x.psi),
                         x.V * std::sin(x.gamma));
}

const char* to_string(GroupMode m) {
  switch (m) {
    case GroupMode::kCruise:
      return "cruise";
    case GroupMode::kAvoid:
      return "avoid";
    case GroupMode::kArrived:
      return "arrived";
  }
  return "unknown";
}

const char* to_string(AvoidPlane p) {
  return p == AvoidPlane::kVertical ? "vertical" : "horizontal";
}

const char* to_string(EventType e) {
  switch (e) {
    case EventType::kAvoidStart:
      return "avoid_start";
    case EventType::kAvoidEnd:
      return "avoid_end";
    case EventType::kSplit:
      return "split";
    case EventType::kLimitClip:
      return "limit_clip";
    case EventType::kArrived:
      return "arrived";
    case EventType::kMemberLost:
      return "member_lost";
    case EventType::kLeaderChanged:
      return "leader_changed";
    case EventType::kRejoined:
      return "agent_rejoined";
    case EventType::kGroupReformed:
      return "group_reformed";
  }
  return "unknown";
}

const char* to_string(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kNonFiniteInput:
      return "non_finite_input";
    case Status::kUnknownAgent:
      return "unknown_agent";
    case Status::kClampedToLimit:
      return "clamped_to_limit";
    case Status::kNoFeasibleVelocity:
      return "no_feasible_velocity";
    case Status::kIntrusion:
      return "intrusion";
  }
  return "unknown";
}

}  // namespace skein::guidance
