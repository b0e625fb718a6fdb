// Cross-check of the replicated group table against the leaders' published GroupDecisions.
//
// Every agent computes the same group table (lockstep: exactly; real time: from the newest data,
// so a late sample can make two agents disagree for a while). A leader publishes a group's
// decision whenever that group changes; every other agent compares it with its own table at the
// decision's tick. A mismatch is counted and described, never silently adopted: it is a
// measurement of how consistent the swarm is, and in lockstep it must stay 0.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "skein/guidance/group.hpp"

namespace skein::membership {

// The fields of a group decision that every agent must agree on.
struct DecisionKey {
  guidance::GroupId id = 0;
  std::uint32_t epoch = 0;
  guidance::AgentId leader = guidance::kNoAgent;
  std::vector<guidance::AgentId> members;
  guidance::GroupMode mode = guidance::GroupMode::kCruise;
  guidance::Side side = guidance::Side::kNone;
  guidance::AvoidPlane plane = guidance::AvoidPlane::kHorizontal;
  guidance::AgentId commanding = guidance::kNoAgent;
  guidance::ObstacleId obstacle = guidance::kNoObstacle;

  bool operator==(const DecisionKey& o) const = default;  // != too (C++20)
};
DecisionKey key_of(const guidance::Group& g);
// The group as a GroupDecision carries it: the wire's fields (id, epoch, leader, members, mode,
// side, plane, commanding, obstacle, omega_lim, goal_W); the others, which every agent derives
// itself, at their defaults. What a decision sent over DDS is on arrival, so that skein sim and
// lockstep adopt the same values.
guidance::Group decision_fields(const guidance::Group& g);
std::string describe(const DecisionKey& k);

class DecisionCheck {
 public:
  // The own table after the step of tick k (ticks in increasing order). Returns the groups led
  // by `self` whose decision changed at this tick (to publish).
  std::vector<const guidance::Group*> record(std::uint64_t k, const guidance::GroupTable& table,
                                             guidance::AgentId self);

  enum class Verdict { kAgree, kPending, kMismatch };
  // A decision published for tick k. kPending while this agent has not computed tick k yet
  // (offer it again later). On kMismatch, *why says what differs.
  Verdict check(std::uint64_t k, const DecisionKey& theirs, std::string* why) const;

  std::uint32_t mismatches() const { return mismatches_; }
  void count_mismatch() { ++mismatches_; }

 private:
  // Per group: its key from each tick where it changed (nullopt: the group did not exist).
  std::map<guidance::GroupId, std::map<std::uint64_t, std::optional<DecisionKey>>> history_;
  std::optional<std::uint64_t> last_tick_;
  std::uint32_t mismatches_ = 0;
};

}  // namespace skein::membership
