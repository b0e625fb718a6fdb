// The replicated group table and the events its state machine emits (GUIDANCE.md §6).
//
// Every agent evaluates the same deterministic update on the same inputs, so every agent holds
// the same table without a vote; the leader of each group publishes it as a GroupDecision.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/guidance/types.hpp"

namespace skein::guidance {

enum class GroupMode : std::uint8_t {
  kCruise = 0,   // goal tracking u_G2
  kAvoid = 1,    // DG avoidance u_G1
  kArrived = 2,  // every member has reached its goal
};

enum class AvoidPlane : std::uint8_t {
  kHorizontal = 0,  // heading channel (ψ)
  kVertical = 1,    // flight-path channel (γ), GUIDANCE.md §8.1
};

const char* to_string(GroupMode m);
const char* to_string(AvoidPlane p);

struct Group {
  GroupId id = 0;
  AgentId leader = kNoAgent;
  std::vector<AgentId> members;  // sorted by id; includes the leader
  GroupMode mode = GroupMode::kCruise;
  // Avoidance episode (valid while mode == kAvoid):
  Side side = Side::kNone;  // s_G: +1 left, −1 right (vertical: +1 up, −1 down)
  AvoidPlane plane = AvoidPlane::kHorizontal;
  AgentId commanding = kNoAgent;                     // c_G, whose DG command steers the group
  ObstacleId obstacle = kNoObstacle;                 // the obstacle being avoided
  double omega_lim = 0.0;                            // ω_lim,G(s_G) at decision [rad/s]
  bool zeta_seen = false;                            // ζ_G has been 1 in this episode
  double mode_since = 0.0;                           // sim time of the last mode change [s]
  bool latched_side = false;                         // side was imposed at birth (split subgroup)
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // where the group leader flies [m]
  std::uint32_t epoch = 0;    // bumped on every change of membership or leader
  double cruise_limit = 0.0;  // min(ω_lim,G(+1), ω_lim,G(−1)) at V_cruise [rad/s]
  // Last track of the avoided obstacle seen by any member, kept through radar dropouts.
  ObstacleTrack track;
  double track_time = 0.0;  // sim time of that track [s]
};

struct GroupTable {
  std::vector<Group> groups;  // sorted by id
  GroupId next_id = 1;
};

// The group of the table that has `id` as a member; nullptr when there is none.
inline const Group* group_of(const GroupTable& t, AgentId id) {
  for (const Group& g : t.groups) {
    if (std::find(g.members.begin(), g.members.end(), id) != g.members.end()) {
      return &g;
    }
  }
  return nullptr;
}

enum class EventType : std::uint8_t {
  kAvoidStart,     // group entered AVOID (side, commanding, ω_c, ω_lim, decision)
  kAvoidEnd,       // group left AVOID (reason)
  kSplit,          // a group split: parent and the new groups with leaders and sides
  kLimitClip,      // |ω_c| > ω_lim with nothing left to split off: command clipped
  kArrived,        // every member of a group reached its goal
  kMemberLost,     // a member stopped being alive and was dropped
  kLeaderChanged,  // the leader was lost; a successor took over
  kRejoined,       // a lost agent came back as a group of its own
  kGroupReformed,  // a group went on without its lost members: the new membership and epoch
};

const char* to_string(EventType e);

struct GuidanceEvent {
  EventType type = EventType::kAvoidStart;
  double t = 0.0;  // sim time [s]
  GroupId group = 0;
  AgentId leader = kNoAgent;
  std::vector<AgentId> members;
  Side side = Side::kNone;
  AvoidPlane plane = AvoidPlane::kHorizontal;
  AgentId commanding = kNoAgent;
  ObstacleId obstacle = kNoObstacle;
  double omega_c = 0.0;    // [rad/s] (vertical plane: γ̇ command)
  double omega_lim = 0.0;  // [rad/s]
  GroupId parent = 0;      // kSplit: the group that split
  std::string detail;      // short free text: decision, exit reason
};

// An event of group g at time t, with the group's fields (id, leader, members, side, plane,
// commanding, obstacle, ω_lim); emit_event() appends it when events is not null.
GuidanceEvent group_event(EventType type, const Group& g, double t);
void emit_event(std::vector<GuidanceEvent>* events, GuidanceEvent e);

}  // namespace skein::guidance
