#include "skein/membership/decision_check.hpp"

#include <iterator>
#include <set>

namespace skein::membership {

DecisionKey key_of(const guidance::Group& g) {
  DecisionKey k;
  k.id = g.id;
  k.epoch = g.epoch;
  k.leader = g.leader;
  k.members = g.members;
  k.mode = g.mode;
  const bool avoiding = g.mode == guidance::GroupMode::kAvoid;
  k.side = avoiding ? g.side : guidance::Side::kNone;
  k.plane = avoiding ? g.plane : guidance::AvoidPlane::kHorizontal;
  k.commanding = avoiding ? g.commanding : guidance::kNoAgent;
  k.obstacle = avoiding ? g.obstacle : guidance::kNoObstacle;
  return k;
}

guidance::Group decision_fields(const guidance::Group& g) {
  guidance::Group d;
  d.id = g.id;
  d.epoch = g.epoch;
  d.leader = g.leader;
  d.members = g.members;
  d.mode = g.mode;
  d.side = g.side;
  d.plane = g.plane;
  d.commanding = g.commanding;
  d.obstacle = g.obstacle;
  d.omega_lim = g.omega_lim;
  d.goal_W = g.goal_W;
  return d;
}

std::string describe(const DecisionKey& k) {
  std::string members;
  for (guidance::AgentId id : k.members) {
    if (!members.empty()) {
      members += ',';
    }
    members += std::to_string(id);
  }
  return "group " + std::to_string(k.id) + " epoch " + std::to_string(k.epoch) + " leader " +
         std::to_string(k.leader) + " {" + members + "} " + guidance::to_string(k.mode) + " side " +
         std::to_string(static_cast<int>(k.side)) + " commanding " + std::to_string(k.commanding) +
         " obstacle " + std::to_string(k.obstacle);
}

std::vector<const guidance::Group*> DecisionCheck::record(std::uint64_t k,
                                                          const guidance::GroupTable& table,
                                                          guidance::AgentId self) {
  std::vector<const guidance::Group*> changed;
  std::set<guidance::GroupId> present;
  for (const guidance::Group& g : table.groups) {
    present.insert(g.id);
    auto& h = history_[g.id];
    const DecisionKey key = key_of(g);
    if (h.empty() || !h.rbegin()->second || *h.rbegin()->second != key) {
      h[k] = key;
      if (g.leader == self) {
        changed.push_back(&g);
      }
    }
  }
  for (auto& [id, h] : history_) {
    if (present.count(id) == 0 && !h.empty() && h.rbegin()->second) {
      h[k] = std::nullopt;
    }
  }
  last_tick_ = k;
  return changed;
}

DecisionCheck::Verdict DecisionCheck::check(std::uint64_t k, const DecisionKey& theirs,
                                            std::string* why) const {
  if (!last_tick_ || k > *last_tick_) {
    return Verdict::kPending;
  }
  const auto h = history_.find(theirs.id);
  const std::optional<DecisionKey>* mine = nullptr;
  if (h != history_.end()) {
    const auto at = h->second.upper_bound(k);
    if (at != h->second.begin()) {
      mine = &std::prev(at)->second;
    }
  }
  const bool none = mine == nullptr || !*mine;
  if (none || **mine != theirs) {
    if (why != nullptr) {
      *why = "tick " + std::to_string(k) + ": leader has " + describe(theirs) +
             "; this agent has " + (none ? "no such group" : describe(**mine));
    }
    return Verdict::kMismatch;
  }
  return Verdict::kAgree;
}

}  // namespace skein::membership
