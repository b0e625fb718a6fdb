// The swarm guidance: group state machine (GUIDANCE.md §6), group commands (DG avoidance or
// goal pursuit, §4.6, §7, §8) and per-agent commands (leader or slot keeping, §9).
//
// Everything is a pure function of (spec, previous group table, snapshot of tick k, radar tracks
// of tick k). The reference simulator calls it once per tick for the whole swarm; every agent
// process calls the same functions on the same inputs and takes its own command, so a
// distributed run in lockstep is bit-identical to the simulator, and every agent holds the same
// group table without a vote.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "skein/guidance/dg_law.hpp"
#include "skein/guidance/group.hpp"
#include "skein/guidance/params.hpp"
#include "skein/guidance/point_mass.hpp"
#include "skein/guidance/types.hpp"

namespace skein::guidance {

enum class Status : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,      // own state not finite: a safe finite command was returned
  kUnknownAgent,        // id not in the spec, or not in any group
  kClampedToLimit,      // the group rate was clipped at ω_avail
  kNoFeasibleVelocity,  // heading conversion infeasible (β ≥ 1)
  kIntrusion,           // the commanding vehicle is inside R_p
};

const char* to_string(Status s);

class SeparationIndex;  // separation.hpp

struct StepInput {
  std::uint64_t tick = 0;
  double t = 0.0;                         // sim time [s]
  std::span<const AgentSnapshot> agents;  // every agent of the spec, in spec order
  // Radar tracks of this tick: at most one TrackSet per agent, any order (fastest in spec order),
  // may miss agents.
  std::span<const TrackSet> tracks;
  // Optional: built over `agents` this tick (SeparationIndex::build with this spec's params), for
  // a caller that commands many agents (the simulator); agent_command then finds the same
  // separation threat from the agents near each one. Null, or built over other agents: the scan.
  const SeparationIndex* separation = nullptr;
};

// The group-level command, the same for every member.
struct GroupCommand {
  GroupId group = 0;
  double omega = 0.0;       // group heading rate applied by the leader [rad/s]
  double gamma_rate = 0.0;  // vertical avoidance: γ̇ command of the leader [rad/s]
  bool vertical = false;    // gamma_rate is in use
  double gamma_c = 0.0;     // leader's flight-path command [rad]
  DgOutput dg;              // diagnostics of the DG command (valid in AVOID)
  bool saturated = false;   // |ω_c| > ω_avail: clipped
  Status status = Status::kOk;
};

struct AgentOutput {
  VehicleCommand command;
  Status status = Status::kOk;
  GroupId group = 0;
  AgentId leader = kNoAgent;
  GroupMode mode = GroupMode::kCruise;
  double omega_cmd = 0.0;  // heading-rate command behind command.psi_c [rad/s]
  bool at_goal = false;    // within arrival_radius of its goal: from the next tick on, arrived
  // The agent this one steers away from (agent-to-agent separation overrode the command above);
  // kNoAgent when the group or slot command stands.
  AgentId separating_from = kNoAgent;
};

// An agent's own DG commands for both pass sides, against the obstacle its group watches
// (published in AgentState so a leader can choose a side without another round trip).
struct OwnDgCommands {
  ObstacleId obstacle = kNoObstacle;
  double omega_left = 0.0;
  double omega_right = 0.0;
  bool valid = false;
};

class SwarmGuidance {
 public:
  // Throws std::invalid_argument when validate(spec) reports a problem.
  explicit SwarmGuidance(SwarmSpec spec);

  const SwarmSpec& spec() const { return spec_; }
  const VehicleModel& model(std::size_t agent_index) const { return models_[agent_index]; }
  // Index of an agent id in spec().agents, or −1.
  int index_of(AgentId id) const;

  // One group per formation (ids 1..F in spec order; without spec().formations, one group of
  // every agent), each led by its formation's first agent, in CRUISE.
  GroupTable initial_groups() const;

  // The formations: spec().formations, or the one formation of every agent when it is empty.
  const std::vector<FormationSpec>& formations() const { return formations_; }
  // The formation an agent belongs to (the first one for an unknown id).
  const FormationSpec& formation_of(AgentId id) const;

  // Replicated group update for tick k (events appended when non-null). Never throws.
  GroupTable update_groups(const GroupTable& prev, const StepInput& in,
                           std::vector<GuidanceEvent>* events) const;

  // A lost agent that came back (frozen, then resumed) rejoins as a group of its own, `id`, in
  // CRUISE, flying to its own goal: returns prev with that group added (next_id moves past id)
  // and a kRejoined event. Every agent applies it at the same tick, before that tick's
  // update_groups. Unchanged when the agent is unknown, already in a group, or id is taken.
  GroupTable rejoin(const GroupTable& prev, AgentId agent, GroupId id, double t,
                    std::vector<GuidanceEvent>* events) const;

  // Real time (docs/network.md, consistency): `self` adopts `theirs`, a group as its leader
  // published it (a GroupDecision's fields), into prev. It replaces the copy of that group; its
  // members leave every other group (one left empty goes, one that lost its leader is led by
  // the member nearest the old leader's slot, with a new epoch). The fields a decision does not
  // carry come from the copy of the same group if there is one (else: the mode since t, the
  // limits recomputed). Unchanged when self is not a member of theirs. A group new to prev
  // that names self leader (the other half of a split another agent decided) emits its split
  // and, in AVOID, its avoidance start ("adopted") at decided_t, the decision's time.
  GroupTable adopt(const GroupTable& prev, const Group& theirs, AgentId self, double t,
                   double decided_t, std::vector<GuidanceEvent>* events) const;
  // Real time: `agent` leaves its group (its leader no longer counts it), as above for a group
  // that loses a member; then rejoin() makes it a group of its own.
  GroupTable leave(const GroupTable& prev, AgentId agent) const;

  // The group command of one group of the (updated) table.
  GroupCommand group_command(const Group& g, const StepInput& in) const;

  // The command of one agent, given its group's command, overridden by agent-to-agent separation
  // when another agent is in conflict with it (separation.hpp). Never throws; NaN-safe.
  AgentOutput agent_command(AgentId id, const Group& g, const GroupCommand& gc,
                            const StepInput& in) const;

  // Convenience: find the agent's group, compute its group command and the agent's command.
  AgentOutput command(AgentId id, const GroupTable& table, const StepInput& in) const;

  OwnDgCommands own_dg_commands(AgentId id, const GroupTable& table, const StepInput& in) const;

  // The goal of an agent: its group leader's goal plus the agent's slot relative to the leader,
  // in the slot frame of the leader's formation.
  Eigen::Vector3d agent_goal(AgentId id, const Group& g) const;

 private:
  struct Knowledge;       // per-group view of the obstacles, built from the members' tracks
  struct VerticalChoice;  // the best vertical-plane avoidance of a group

  Knowledge gather(const Group& g, const StepInput& in) const;
  AgentOutput formation_command(AgentId id, const Group& g, const GroupCommand& gc,
                                const StepInput& in) const;
  void separate(AgentId id, const Group& g, const StepInput& in, AgentOutput& o) const;
  void update_group(Group g, const StepInput& in, GroupTable& out,
                    std::vector<GuidanceEvent>* events) const;
  bool drop_lost_members(Group& g, const StepInput& in, std::vector<GuidanceEvent>* events) const;
  // Removes `gone` from every group of t but `except` (adopt, leave).
  void remove_members(GroupTable& t, const std::vector<AgentId>& gone, GroupId except) const;
  void continue_avoidance(Group& g, const Knowledge& k, const StepInput& in,
                          std::vector<GuidanceEvent>* events) const;
  ObstacleId conflict_obstacle(const Group& g, const Knowledge& k, const StepInput& in) const;
  void decide(Group g, const StepInput& in, Side forced_side, GroupTable& out,
              std::vector<GuidanceEvent>* events, GroupId parent) const;
  VerticalChoice vertical_choice(const Group& g, const Knowledge& k, const ObstacleTrack& obstacle,
                                 const StepInput& in) const;
  void split_or_clip(const Group& g, const StepInput& in, GuidanceEvent start, GroupTable& out,
                     std::vector<GuidanceEvent>* events) const;
  bool exit_reason(const Group& g, const Knowledge& k, const StepInput& in,
                   const char** reason) const;
  DgInput dg_input(const Group& g, AgentId vehicle, const Knowledge& k, const StepInput& in,
                   Side side) const;
  double turn_limit(const Group& g, double v_leader, Side side) const;
  void refresh_limits(Group& g) const;
  AgentId outermost(const Group& g, Side side) const;
  AgentId nearest_member(const std::vector<AgentId>& members, AgentId ref) const;
  Eigen::Vector3d slot_rel(AgentId id, AgentId leader) const;
  const AgentSnapshot* snapshot(const StepInput& in, AgentId id) const;
  Eigen::Vector3d group_goal(AgentId leader) const;

  SwarmSpec spec_;
  std::vector<VehicleModel> models_;
  std::vector<FormationSpec> formations_;
  std::vector<std::size_t> formation_index_;  // per agent index: its formation in formations_
};

}  // namespace skein::guidance
