// Real-time consistency: a member adopts its leader's published group, or leaves a group whose
// leader no longer counts it (docs/network.md). Pure table edits; no guidance step.
#include <algorithm>
#include <limits>

#include "skein/guidance/swarm_guidance.hpp"

namespace skein::guidance {

namespace {

bool has(const std::vector<AgentId>& v, AgentId id) {
  return std::find(v.begin(), v.end(), id) != v.end();
}

}  // namespace

void SwarmGuidance::remove_members(GroupTable& t, const std::vector<AgentId>& gone,
                                   GroupId except) const {
  for (auto it = t.groups.begin(); it != t.groups.end();) {
    Group& g = *it;
    const std::size_t before = g.members.size();
    if (g.id != except) {
      std::erase_if(g.members, [&gone](AgentId m) { return has(gone, m); });
    }
    if (g.members.empty()) {
      it = t.groups.erase(it);
      continue;
    }
    if (g.members.size() != before) {
      ++g.epoch;
      if (!has(g.members, g.leader)) {
        g.leader = nearest_member(g.members, g.leader);
        g.goal_W = group_goal(g.leader);
      }
      if (g.mode == GroupMode::kAvoid && g.plane == AvoidPlane::kHorizontal &&
          !has(g.members, g.commanding)) {
        g.commanding = outermost(g, g.side);
      }
      refresh_limits(g);
    }
    ++it;
  }
}

GroupTable SwarmGuidance::adopt(const GroupTable& prev, const Group& theirs, AgentId self, double t,
                                double decided_t, std::vector<GuidanceEvent>* events) const {
  if (!has(theirs.members, self) || theirs.id == 0) {
    return prev;
  }
  GroupTable out = prev;
  Group g = theirs;
  const auto copy = std::find_if(out.groups.begin(), out.groups.end(),
                                 [&theirs](const Group& x) { return x.id == theirs.id; });
  if (copy != out.groups.end()) {
    g.zeta_seen = copy->zeta_seen;
    g.mode_since = copy->mode == g.mode ? copy->mode_since : t;
    g.latched_side = copy->latched_side;
    g.track = copy->track;
    g.track_time = copy->track_time;
    out.groups.erase(copy);
  } else {
    g.mode_since = t;
    if (g.leader == self) {
      // A group new to this agent that names it leader: the other half of a split another
      // agent decided. The record takes a group's events from its leader, so the events this
      // agent's own computation of the split would have emitted are emitted here, at the
      // decision's time: the half's split, and its avoidance start, the decision "adopted".
      const Group* parent = group_of(prev, self);
      GuidanceEvent split = group_event(EventType::kSplit, g, decided_t);
      split.parent = parent != nullptr ? parent->id : 0;
      split.commanding = kNoAgent;
      emit_event(events, split);
      if (g.mode == GroupMode::kAvoid) {
        GuidanceEvent start = group_event(EventType::kAvoidStart, g, decided_t);
        start.parent = split.parent;
        start.omega_c = std::numeric_limits<double>::quiet_NaN();  // not carried
        start.detail = "adopted";
        emit_event(events, start);
      }
    }
  }
  refresh_limits(g);
  remove_members(out, g.members, g.id);
  out.groups.insert(std::upper_bound(out.groups.begin(), out.groups.end(), g.id,
                                     [](GroupId v, const Group& x) { return v < x.id; }),
                    g);
  out.next_id = std::max(out.next_id, g.id + 1);
  return out;
}

GroupTable SwarmGuidance::leave(const GroupTable& prev, AgentId agent) const {
  GroupTable out = prev;
  remove_members(out, {agent}, 0);
  return out;
}

}  // namespace skein::guidance
