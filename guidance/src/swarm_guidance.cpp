#include "skein/guidance/swarm_guidance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "skein/guidance/angles.hpp"
#include "skein/guidance/collision_cone.hpp"
#include "skein/guidance/formation.hpp"
#include "skein/guidance/separation.hpp"

namespace skein::guidance {

// What a group knows about the obstacles at this tick: the union of its members' tracks (the
// lowest member id's track wins for the position), ζ_G per obstacle as the OR over members.
struct SwarmGuidance::Knowledge {
  struct Entry {
    ObstacleTrack track;
    bool zeta = false;
    bool fresh = true;  // false: propagated from the group's last track (radar dropout)
  };
  std::vector<Entry> entries;

  const Entry* find(ObstacleId id) const {
    for (const Entry& e : entries) {
      if (e.track.obstacle_id == id) {
        return &e;
      }
    }
    return nullptr;
  }
};

namespace {

constexpr double kNever = -1e300;  // "no mode change yet"

bool finite_state(const VehicleState& x) {
  return x.p_W.allFinite() && std::isfinite(x.V) && std::isfinite(x.gamma) && std::isfinite(x.psi);
}

// The tracks of agent `id`, whose index in the spec is `hint` (or −1): callers that keep one
// TrackSet per agent in spec order (the simulator, the agent) are found there without a scan.
const TrackSet* find_tracks(std::span<const TrackSet> tracks, AgentId id, int hint) {
  if (hint >= 0 && static_cast<std::size_t>(hint) < tracks.size() &&
      tracks[static_cast<std::size_t>(hint)].agent_id == id) {
    return &tracks[static_cast<std::size_t>(hint)];
  }
  for (const TrackSet& t : tracks) {
    if (t.agent_id == id) {
      return &t;
    }
  }
  return nullptr;
}

const ObstacleTrack* find_track(const TrackSet* set, ObstacleId id) {
  if (set == nullptr) {
    return nullptr;
  }
  for (const ObstacleTrack& t : set->tracks) {
    if (t.obstacle_id == id) {
      return &t;
    }
  }
  return nullptr;
}

// The tick's SeparationIndex when the caller built one over these agents, else null.
const SeparationIndex* tick_index(const StepInput& in) {
  return in.separation != nullptr && in.separation->covers(in.agents) ? in.separation : nullptr;
}

bool finite_track(const ObstacleTrack& t) {
  return t.p_W.allFinite() && t.v_W.allFinite() && std::isfinite(t.safety_radius) &&
         t.safety_radius > 0.0;
}

}  // namespace

SwarmGuidance::SwarmGuidance(SwarmSpec spec) : spec_(std::move(spec)) {
  const std::vector<std::string> problems = validate(spec_);
  if (!problems.empty()) {
    throw std::invalid_argument("SwarmSpec: " + problems.front());
  }
  models_.reserve(spec_.agents.size());
  for (const AgentSpec& a : spec_.agents) {
    models_.emplace_back(a.limits, spec_.dt);
  }
  formations_ = spec_.formations;
  if (formations_.empty()) {
    formations_.push_back(
        FormationSpec{0, spec_.agents.size(), spec_.goal_W, spec_.formation_heading});
  }
  formation_index_.resize(spec_.agents.size(), 0);
  for (std::size_t f = 0; f < formations_.size(); ++f) {
    for (std::size_t i = 0; i < formations_[f].count; ++i) {
      formation_index_[formations_[f].first + i] = f;
    }
  }
}

const FormationSpec& SwarmGuidance::formation_of(AgentId id) const {
  const int i = index_of(id);
  return formations_[i < 0 ? 0 : formation_index_[static_cast<std::size_t>(i)]];
}

int SwarmGuidance::index_of(AgentId id) const {
  // Ids are usually 1..N in spec order (scenario files number them so): no search then.
  if (id >= 1 && static_cast<std::size_t>(id) <= spec_.agents.size() &&
      spec_.agents[static_cast<std::size_t>(id) - 1].id == id) {
    return static_cast<int>(id) - 1;
  }
  const auto it = std::lower_bound(spec_.agents.begin(), spec_.agents.end(), id,
                                   [](const AgentSpec& a, AgentId v) { return a.id < v; });
  if (it == spec_.agents.end() || it->id != id) {
    return -1;
  }
  return static_cast<int>(it - spec_.agents.begin());
}

const AgentSnapshot* SwarmGuidance::snapshot(const StepInput& in, AgentId id) const {
  const int idx = index_of(id);
  if (idx >= 0 && static_cast<std::size_t>(idx) < in.agents.size() &&
      in.agents[static_cast<std::size_t>(idx)].id == id) {
    return &in.agents[static_cast<std::size_t>(idx)];
  }
  for (const AgentSnapshot& a : in.agents) {  // caller passed another order
    if (a.id == id) {
      return &a;
    }
  }
  return nullptr;
}

Eigen::Vector3d SwarmGuidance::slot_rel(AgentId id, AgentId leader) const {
  const int i = index_of(id);
  const int l = index_of(leader);
  if (i < 0 || l < 0) {
    return Eigen::Vector3d::Zero();
  }
  return spec_.agents[static_cast<std::size_t>(i)].slot_B -
         spec_.agents[static_cast<std::size_t>(l)].slot_B;
}

// The goal of a (new) group leader: its formation's goal plus its slot relative to the
// formation's leader (GUIDANCE.md §7, "Goals after a split").
Eigen::Vector3d SwarmGuidance::group_goal(AgentId leader) const {
  const FormationSpec& f = formation_of(leader);
  const Eigen::Vector3d off = slot_rel(leader, spec_.agents[f.first].id);
  return slot_position(f.goal_W, f.heading, off);
}

Eigen::Vector3d SwarmGuidance::agent_goal(AgentId id, const Group& g) const {
  return slot_position(g.goal_W, formation_of(g.leader).heading, slot_rel(id, g.leader));
}

double SwarmGuidance::turn_limit(const Group& g, double v_leader, Side side) const {
  std::vector<TurnMember> members;
  members.reserve(g.members.size());
  for (AgentId m : g.members) {
    const int i = index_of(m);
    if (i < 0 || m == g.leader) {
      continue;
    }
    const Eigen::Vector3d rel = slot_rel(m, g.leader);
    const VehicleLimits& l = spec_.agents[static_cast<std::size_t>(i)].limits;
    members.push_back(TurnMember{rel.x(), rel.y(), l.v_min, l.v_max});
  }
  return formation_turn_limit(members, v_leader, side);
}

void SwarmGuidance::refresh_limits(Group& g) const {
  const int l = index_of(g.leader);
  const double v = l >= 0 ? spec_.agents[static_cast<std::size_t>(l)].limits.v_cruise : 0.0;
  g.cruise_limit = std::min(turn_limit(g, v, Side::kLeft), turn_limit(g, v, Side::kRight));
}

AgentId SwarmGuidance::nearest_member(const std::vector<AgentId>& members, AgentId ref) const {
  // Deterministic on every agent: the smallest slot distance, ties to the lowest id.
  AgentId best = members.front();
  double best_d = slot_rel(best, ref).norm();
  for (AgentId m : members) {
    const double d = slot_rel(m, ref).norm();
    if (d < best_d - 1e-9) {
      best = m;
      best_d = d;
    }
  }
  return best;
}

AgentId SwarmGuidance::outermost(const Group& g, Side side) const {
  // The member on the largest turn radius: the most negative s·b (ties: furthest back, then
  // the lowest id). For the V: right turn → leftmost (UAV 4), left turn → rightmost (UAV 5).
  AgentId best = g.leader;
  double best_sb = 0.0;
  double best_a = 0.0;
  for (AgentId m : g.members) {
    const Eigen::Vector3d rel = slot_rel(m, g.leader);
    const double sb = sign(side) * rel.y();
    if (sb < best_sb - 1e-9 || (std::abs(sb - best_sb) <= 1e-9 && rel.x() < best_a - 1e-9)) {
      best = m;
      best_sb = sb;
      best_a = rel.x();
    }
  }
  return best;
}

GroupTable SwarmGuidance::initial_groups() const {
  GroupTable t;
  for (const FormationSpec& f : formations_) {
    Group g;
    g.id = t.next_id++;
    g.leader = spec_.agents[f.first].id;
    for (std::size_t i = f.first; i < f.first + f.count; ++i) {
      g.members.push_back(spec_.agents[i].id);
    }
    g.mode = GroupMode::kCruise;
    g.mode_since = kNever;
    g.goal_W = group_goal(g.leader);
    g.epoch = 1;
    refresh_limits(g);
    t.groups.push_back(g);
  }
  return t;
}

GroupTable SwarmGuidance::rejoin(const GroupTable& prev, AgentId agent, GroupId id, double t,
                                 std::vector<GuidanceEvent>* events) const {
  if (index_of(agent) < 0) {
    return prev;
  }
  for (const Group& g : prev.groups) {
    if (g.id == id || std::find(g.members.begin(), g.members.end(), agent) != g.members.end()) {
      return prev;
    }
  }
  Group g;
  g.id = id;
  g.leader = agent;
  g.members = {agent};
  g.mode = GroupMode::kCruise;
  g.mode_since = kNever;
  g.goal_W = group_goal(agent);
  g.epoch = 1;
  refresh_limits(g);
  GroupTable out = prev;
  out.groups.insert(std::upper_bound(out.groups.begin(), out.groups.end(), id,
                                     [](GroupId v, const Group& x) { return v < x.id; }),
                    g);
  out.next_id = std::max(out.next_id, id + 1);
  GuidanceEvent e = group_event(EventType::kRejoined, g, t);
  e.detail = "agent=" + std::to_string(agent);
  emit_event(events, e);
  return out;
}

SwarmGuidance::Knowledge SwarmGuidance::gather(const Group& g, const StepInput& in) const {
  Knowledge k;
  // The entry of each obstacle id below kDirect (ids are usually 1..N), found without a scan of
  // the entries per track; other ids by the scan.
  constexpr std::size_t kDirect = 64;
  std::array<int, kDirect> entry_of;
  entry_of.fill(-1);
  for (AgentId m : g.members) {
    const TrackSet* set = find_tracks(in.tracks, m, index_of(m));
    if (set == nullptr) {
      continue;
    }
    if (k.entries.empty()) {
      k.entries.reserve(set->tracks.size());
    }
    for (const ObstacleTrack& tr : set->tracks) {
      if (!finite_track(tr)) {
        continue;
      }
      Knowledge::Entry* found = nullptr;
      if (tr.obstacle_id < kDirect) {
        const int at = entry_of[tr.obstacle_id];
        found = at < 0 ? nullptr : &k.entries[static_cast<std::size_t>(at)];
      } else {
        for (Knowledge::Entry& e : k.entries) {
          if (e.track.obstacle_id == tr.obstacle_id) {
            found = &e;
            break;
          }
        }
      }
      if (found != nullptr) {
        found->zeta = found->zeta || tr.zeta;
      } else {
        if (tr.obstacle_id < kDirect) {
          entry_of[tr.obstacle_id] = static_cast<int>(k.entries.size());
        }
        k.entries.push_back(Knowledge::Entry{tr, tr.zeta, true});
      }
    }
  }
  // Keep avoiding an obstacle the radar stopped reporting: propagate the last track.
  if (g.mode == GroupMode::kAvoid && g.obstacle != kNoObstacle && k.find(g.obstacle) == nullptr &&
      g.track.obstacle_id == g.obstacle) {
    Knowledge::Entry e{g.track, true, false};
    e.track.p_W = g.track.p_W + (in.t - g.track_time) * g.track.v_W;
    k.entries.push_back(e);
  }
  return k;
}

DgInput SwarmGuidance::dg_input(const Group& g, AgentId vehicle, const Knowledge& k,
                                const StepInput& in, Side side) const {
  DgInput d;
  d.side = side;
  const AgentSnapshot* c = snapshot(in, vehicle);
  const AgentSnapshot* l = snapshot(in, g.leader);
  // §4.6: the commanding vehicle's position, the group's reference (leader's) velocity.
  d.p_W = c != nullptr ? c->state.p_W : Eigen::Vector3d::Constant(std::nan(""));
  d.v_ref_W = l != nullptr ? velocity_W(l->state) : Eigen::Vector3d::Constant(std::nan(""));
  const ObstacleTrack* own =
      find_track(find_tracks(in.tracks, vehicle, index_of(vehicle)), g.obstacle);
  const Knowledge::Entry* e = k.find(g.obstacle);
  const ObstacleTrack* tr =
      (own != nullptr && finite_track(*own)) ? own : (e != nullptr ? &e->track : nullptr);
  if (tr == nullptr) {
    d.p_obs_W = Eigen::Vector3d::Constant(std::nan(""));
    return d;
  }
  d.p_obs_W = tr->p_W;
  d.v_obs_W = tr->v_W;
  d.safety_radius = tr->safety_radius;
  return d;
}

// The best vertical-plane avoidance (GUIDANCE.md §8.1): commanding is kNoAgent when no side
// respects γ_max and the altitude floor.
struct SwarmGuidance::VerticalChoice {
  Side side = Side::kNone;
  AgentId commanding = kNoAgent;
  DgOutput dg;
};

SwarmGuidance::VerticalChoice SwarmGuidance::vertical_choice(const Group& g, const Knowledge& k,
                                                             const ObstacleTrack& obstacle,
                                                             const StepInput& in) const {
  const AvoidanceParams& p = spec_.params.avoidance;
  VerticalChoice best;
  for (const Side sv : {Side::kUp, Side::kDown}) {
    AgentId c_v = kNoAgent;
    DgOutput worst;
    for (AgentId m : g.members) {
      const DgOutput o = dg_vertical(dg_input(g, m, k, in, sv), p);
      if (o.status == DgStatus::kNoVerticalConflict || o.status == DgStatus::kNonFiniteInput) {
        continue;
      }
      // The most demanding member in the direction s_v (a member already clear of the
      // tangent has s_v·θ_e < 0 and does not constrain the climb or descent).
      if (c_v == kNoAgent || sign(sv) * o.theta_e > sign(sv) * worst.theta_e) {
        c_v = m;
        worst = o;
      }
    }
    if (c_v == kNoAgent || sign(sv) * worst.theta_e <= 0.0) {
      continue;
    }
    const int ci = index_of(c_v);
    const double g_max = spec_.agents[static_cast<std::size_t>(std::max(ci, 0))].limits.gamma_max;
    const double floor_needed = obstacle.p_W.z() - guidance_radius(p, obstacle.safety_radius);
    const bool feasible = std::abs(worst.theta_r_hat) <= g_max &&
                          (sv == Side::kUp || floor_needed >= p.altitude_floor);
    if (feasible &&
        (best.commanding == kNoAgent || std::abs(worst.theta_e) < std::abs(best.dg.theta_e))) {
      best = VerticalChoice{sv, c_v, worst};
    }
  }
  return best;
}

void SwarmGuidance::decide(Group g, const StepInput& in, Side forced_side, GroupTable& out,
                           std::vector<GuidanceEvent>* events, GroupId parent) const {
  const AvoidanceParams& p = spec_.params.avoidance;
  // This group's own view: a subgroup born out of range has ζ_G = 0 and must not take the
  // ζ = 0 exit before ζ_G has been 1 (GUIDANCE.md §10).
  const Knowledge k = gather(g, in);
  const AgentSnapshot* lead = snapshot(in, g.leader);
  const Knowledge::Entry* obs = k.find(g.obstacle);
  if (lead == nullptr || obs == nullptr || !finite_state(lead->state)) {
    out.groups.push_back(g);
    return;
  }
  const Eigen::Vector3d v_l = velocity_W(lead->state);
  Side side = forced_side;
  if (side == Side::kNone) {
    // §3.3: the leader picks the closest tangent of its own relative velocity (tie → left).
    side = closest_side(obs->track.p_W - lead->state.p_W, v_l - obs->track.v_W);
  }
  g.mode = GroupMode::kAvoid;
  g.mode_since = in.t;
  g.zeta_seen = obs->zeta;
  g.latched_side = forced_side != Side::kNone;
  g.track = obs->track;
  g.track_time = in.t;
  g.plane = AvoidPlane::kHorizontal;
  g.side = side;
  g.commanding = outermost(g, side);
  const DgOutput dg = dg_horizontal(dg_input(g, g.commanding, k, in, side), p);
  if (p.vertical_enabled && forced_side == Side::kNone) {
    // §8.1: the vertical plane, if it needs a smaller deflection and respects γ_max and the floor.
    const VerticalChoice v = vertical_choice(g, k, obs->track, in);
    if (v.commanding != kNoAgent && std::abs(v.dg.theta_e) < std::abs(dg.theta_e)) {
      g.plane = AvoidPlane::kVertical;
      g.side = v.side;
      g.commanding = v.commanding;
      g.omega_lim = kNoLimit;  // a common climb or descent needs no speed change
      GuidanceEvent e = group_event(EventType::kAvoidStart, g, in.t);
      e.omega_c = v.dg.rate;
      e.detail = "vertical";
      emit_event(events, e);
      out.groups.push_back(g);
      return;
    }
  }
  g.omega_lim = turn_limit(g, lead->state.V, side);
  GuidanceEvent start = group_event(EventType::kAvoidStart, g, in.t);
  start.omega_c = dg.rate;
  start.parent = parent;
  if (std::abs(dg.rate) <= g.omega_lim) {
    start.detail = "preserve";
    emit_event(events, start);
    out.groups.push_back(g);
    return;
  }
  split_or_clip(g, in, std::move(start), out, events);
}

// §6.3 step 5: the group in AVOID needs more than ω_lim,G, so the branch opposite to the turn
// splits off and avoids to the other side; with no such branch (or splits disabled) it clips.
void SwarmGuidance::split_or_clip(const Group& g, const StepInput& in, GuidanceEvent start,
                                  GroupTable& out, std::vector<GuidanceEvent>* events) const {
  const bool split_enabled = spec_.params.avoidance.split_enabled;
  const Side side = g.side;
  std::vector<AgentId> b_out;
  std::vector<AgentId> rest;
  for (AgentId m : g.members) {
    (sign(side) * slot_rel(m, g.leader).y() < -1e-9 ? b_out : rest).push_back(m);
  }
  if (!split_enabled || b_out.empty()) {
    start.detail = split_enabled ? "clip" : "clip (split disabled)";
    emit_event(events, start);
    GuidanceEvent clip = group_event(EventType::kLimitClip, g, in.t);
    clip.omega_c = start.omega_c;
    clip.detail = start.detail;
    emit_event(events, clip);
    out.groups.push_back(g);
    return;
  }
  start.detail = "split";
  emit_event(events, start);
  GuidanceEvent end = group_event(EventType::kAvoidEnd, g, in.t);
  end.detail = "split";
  emit_event(events, end);

  Group r = g;
  r.id = out.next_id++;
  r.members = rest;
  r.epoch = g.epoch + 1;
  refresh_limits(r);

  Group b = g;
  b.id = out.next_id++;
  b.members = b_out;
  b.leader = nearest_member(b_out, g.leader);  // the member nearest the old leader
  b.goal_W = group_goal(b.leader);
  b.epoch = 1;
  refresh_limits(b);

  for (const Group* child : {&r, &b}) {
    GuidanceEvent s = group_event(EventType::kSplit, *child, in.t);
    s.parent = g.id;
    s.side = child == &r ? side : opposite(side);
    s.commanding = kNoAgent;
    emit_event(events, s);
  }
  decide(r, in, side, out, events, g.id);
  decide(b, in, opposite(side), out, events, g.id);
}

bool SwarmGuidance::exit_reason(const Group& g, const Knowledge& k, const StepInput& in,
                                const char** reason) const {
  const AvoidanceParams& p = spec_.params.avoidance;
  const Knowledge::Entry* obs = k.find(g.obstacle);
  if (obs == nullptr) {
    return false;  // nothing known at all: keep avoiding
  }
  const bool zeta = obs->fresh && obs->zeta;
  if (g.zeta_seen && !zeta && obs->fresh) {
    *reason = "zeta_clear";
    return true;
  }
  if (p.exit_rule == ExitRule::kZetaOnly) {
    return false;
  }
  const AgentSnapshot* lead = snapshot(in, g.leader);
  if (lead == nullptr) {
    return false;
  }
  // Goal-safe: would every member be conflict-free (R_exit) flying the leader's goal bearing?
  const Eigen::Vector3d to_goal = g.goal_W - lead->state.p_W;
  const double lambda_g = std::atan2(to_goal.y(), to_goal.x());
  const double cos_g = std::cos(lambda_g);
  const double sin_g = std::sin(lambda_g);
  bool goal_safe = true;
  bool path_clear = true;
  bool intrusion = false;  // a member inside R_p of an obstacle the group knows (§3.2)
  for (AgentId m : g.members) {
    const AgentSnapshot* a = snapshot(in, m);
    if (a == nullptr || !a->alive || a->arrived) {
      continue;
    }
    const Eigen::Vector3d v_goal(a->state.V * cos_g, a->state.V * sin_g, 0.0);
    const Eigen::Vector3d v = velocity_W(a->state);
    for (const Knowledge::Entry& e : k.entries) {
      const Eigen::Vector3d r = e.track.p_W - a->state.p_W;
      const double r_exit = p.exit_margin * guidance_radius(p, e.track.safety_radius);
      if (cone_test(r, v_goal - e.track.v_W, r_exit).conflict) {
        goal_safe = false;
      }
      // The current velocity against R_p: inside R_p (closing or receding) is an intrusion,
      // not clear; for the avoided obstacle, nor is a straight path that penetrates R_p.
      const ConeVerdict now = cone_test(r, v - e.track.v_W, e.track.safety_radius).verdict;
      if (now == ConeVerdict::kIntrusion) {
        intrusion = true;
      }
      if (e.track.obstacle_id == g.obstacle && now != ConeVerdict::kClear) {
        path_clear = false;
      }
    }
  }
  // §3.2: d ≤ R_p is an intrusion, handled by the escape branch in AVOID; it blocks both the
  // goal-safe and the passed exit until every member is outside R_p again.
  if (intrusion) {
    return false;
  }
  if (goal_safe) {
    *reason = "goal_safe";
    return true;
  }
  // Passed: the commanding vehicle recedes and no member's straight path penetrates R_p.
  const AgentSnapshot* c = snapshot(in, g.commanding);
  if (c != nullptr && path_clear) {
    const Eigen::Vector3d r = obs->track.p_W - c->state.p_W;
    if (r.dot(velocity_W(c->state) - obs->track.v_W) <= 0.0) {
      *reason = "passed";
      return true;
    }
  }
  return false;
}

GroupTable SwarmGuidance::update_groups(const GroupTable& prev, const StepInput& in,
                                        std::vector<GuidanceEvent>* events) const {
  GroupTable out;
  out.next_id = prev.next_id;
  out.groups.reserve(prev.groups.size() + 2);
  for (const Group& g : prev.groups) {
    update_group(g, in, out, events);
  }
  std::sort(out.groups.begin(), out.groups.end(),
            [](const Group& a, const Group& b) { return a.id < b.id; });
  return out;
}

// One group's step of the state machine (§6): appends it, or the groups it split into, to out.
void SwarmGuidance::update_group(Group g, const StepInput& in, GroupTable& out,
                                 std::vector<GuidanceEvent>* events) const {
  if (!drop_lost_members(g, in, events)) {
    return;
  }
  if (g.mode != GroupMode::kArrived &&
      std::all_of(g.members.begin(), g.members.end(), [&](AgentId m) {
        const AgentSnapshot* a = snapshot(in, m);
        return a != nullptr && a->arrived;
      })) {
    g.mode = GroupMode::kArrived;
    g.mode_since = in.t;
    emit_event(events, group_event(EventType::kArrived, g, in.t));
  }
  if (g.mode == GroupMode::kArrived) {
    out.groups.push_back(g);
    return;
  }
  const Knowledge k = gather(g, in);
  ObstacleId chosen = kNoObstacle;
  if (g.mode == GroupMode::kAvoid) {
    continue_avoidance(g, k, in, events);
  } else if (!(in.t - g.mode_since < spec_.params.avoidance.dwell - 1e-9)) {
    // CRUISE → AVOID, but not within the dwell of the last exit (against CRUISE/AVOID chattering).
    chosen = conflict_obstacle(g, k, in);
  }
  if (chosen == kNoObstacle) {
    out.groups.push_back(g);
    return;
  }
  g.obstacle = chosen;
  decide(g, in, Side::kNone, out, events, 0);
}

// Drops the members that are gone (lost, or not finite); a successor takes over from a lost
// leader. False when no member is left.
bool SwarmGuidance::drop_lost_members(Group& g, const StepInput& in,
                                      std::vector<GuidanceEvent>* events) const {
  std::vector<AgentId> kept;
  for (AgentId m : g.members) {
    const AgentSnapshot* a = snapshot(in, m);
    if (a != nullptr && a->alive && finite_state(a->state)) {
      kept.push_back(m);
    } else {
      GuidanceEvent e = group_event(EventType::kMemberLost, g, in.t);
      e.detail = "agent=" + std::to_string(m);
      emit_event(events, e);
    }
  }
  if (kept.empty()) {
    return false;
  }
  if (kept.size() != g.members.size()) {
    const AgentId old_leader = g.leader;
    g.members = kept;
    ++g.epoch;
    if (std::find(kept.begin(), kept.end(), old_leader) == kept.end()) {
      // Succession: the member whose slot is nearest the lost leader's.
      g.leader = nearest_member(kept, old_leader);
      g.goal_W = group_goal(g.leader);
      emit_event(events, group_event(EventType::kLeaderChanged, g, in.t));
    }
    if (g.mode == GroupMode::kAvoid && g.plane == AvoidPlane::kHorizontal &&
        std::find(kept.begin(), kept.end(), g.commanding) == kept.end()) {
      g.commanding = outermost(g, g.side);
    }
    refresh_limits(g);
    GuidanceEvent reformed = group_event(EventType::kGroupReformed, g, in.t);
    reformed.detail = "epoch=" + std::to_string(g.epoch);
    emit_event(events, reformed);
  }
  return true;
}

// A group in AVOID: keeps the avoided obstacle's track fresh, and returns to CRUISE on an exit.
void SwarmGuidance::continue_avoidance(Group& g, const Knowledge& k, const StepInput& in,
                                       std::vector<GuidanceEvent>* events) const {
  const Knowledge::Entry* obs = k.find(g.obstacle);
  if (obs != nullptr && obs->fresh) {
    g.zeta_seen = g.zeta_seen || obs->zeta;
    g.track = obs->track;
    g.track_time = in.t;
  }
  // The dwell delays only a re-entry after an exit (§6.3), never the exit itself: a group with
  // nothing left to avoid, such as the remaining group of a split that the obstacle passes by,
  // leaves AVOID at once instead of steering to its tangent.
  const char* reason = "";
  if (exit_reason(g, k, in, &reason)) {
    GuidanceEvent e = group_event(EventType::kAvoidEnd, g, in.t);
    e.detail = reason;
    emit_event(events, e);
    g.mode = GroupMode::kCruise;
    g.mode_since = in.t;
    g.side = Side::kNone;
    g.commanding = kNoAgent;
    g.obstacle = kNoObstacle;
    g.latched_side = false;
    g.zeta_seen = false;
  }
}

// The obstacle a group in CRUISE must avoid: ζ_G and a member in conflict with its R_g, the
// smallest t_cpa first; kNoObstacle when none.
ObstacleId SwarmGuidance::conflict_obstacle(const Group& g, const Knowledge& k,
                                            const StepInput& in) const {
  ObstacleId chosen = kNoObstacle;
  double chosen_t = 0.0;
  for (const Knowledge::Entry& e : k.entries) {
    if (!e.zeta) {
      continue;
    }
    const double r_g = guidance_radius(spec_.params.avoidance, e.track.safety_radius);
    for (AgentId m : g.members) {
      const AgentSnapshot* a = snapshot(in, m);
      if (a == nullptr || a->arrived) {
        continue;
      }
      const ConeResult c =
          cone_test(e.track.p_W - a->state.p_W, velocity_W(a->state) - e.track.v_W, r_g);
      if (c.conflict && (chosen == kNoObstacle || c.t_cpa < chosen_t)) {
        chosen = e.track.obstacle_id;
        chosen_t = c.t_cpa;
      }
    }
  }
  return chosen;
}

GroupCommand SwarmGuidance::group_command(const Group& g, const StepInput& in) const {
  GroupCommand gc;
  gc.group = g.id;
  const AgentSnapshot* lead = snapshot(in, g.leader);
  const int li = index_of(g.leader);
  if (lead == nullptr || li < 0) {
    gc.status = Status::kUnknownAgent;
    return gc;
  }
  if (!finite_state(lead->state)) {
    gc.status = Status::kNonFiniteInput;
    return gc;
  }
  if (g.mode == GroupMode::kArrived || lead->arrived) {
    return gc;
  }
  const VehicleModel& model = models_[static_cast<std::size_t>(li)];
  const VehicleLimits& lim = model.limits();
  const VehicleState& x = lead->state;
  const Eigen::Vector3d to_goal = g.goal_W - x.p_W;
  const double dist_xy = to_goal.head<2>().norm();
  // u_G2 (§7): pure pursuit in ψ and γ.
  const double lambda_g = dist_xy > kTiny ? std::atan2(to_goal.y(), to_goal.x()) : x.psi;
  const double pursuit_avail = std::min(model.omega_eff(x), g.cruise_limit);
  const double pursuit =
      clamp_abs(spec_.params.goal.gain_k_g * wrap(lambda_g - x.psi), pursuit_avail);
  gc.gamma_c = clamp_abs(std::atan2(to_goal.z(), std::max(dist_xy, kTiny)), lim.gamma_max);
  gc.omega = pursuit;
  if (g.mode != GroupMode::kAvoid) {
    return gc;
  }
  const Knowledge k = gather(g, in);
  const DgInput di = dg_input(g, g.commanding, k, in, g.side);
  const AvoidanceParams& p = spec_.params.avoidance;
  if (g.plane == AvoidPlane::kVertical) {
    gc.dg = dg_vertical(di, p);
    if (gc.dg.status == DgStatus::kNonFiniteInput) {
      gc.status = Status::kNonFiniteInput;
      return gc;
    }
    gc.vertical = true;
    gc.gamma_rate = gc.dg.status == DgStatus::kNoVerticalConflict ? 0.0 : gc.dg.rate;
    gc.saturated = std::abs(gc.gamma_rate) > lim.q_max;
    gc.gamma_rate = clamp_abs(gc.gamma_rate, lim.q_max);
    gc.gamma_c = model.gamma_command_for_rate(x.gamma, gc.gamma_rate);
    return gc;
  }
  gc.dg = dg_horizontal(di, p);
  if (gc.dg.status == DgStatus::kNonFiniteInput) {
    gc.status = Status::kNonFiniteInput;
    return gc;
  }
  double omega_c = gc.dg.rate;
  if (p.law == AvoidanceLaw::kHeadingHold) {
    const HeadingSolution h = heading_for_relative_direction(
        gc.dg.theta_r_hat, std::hypot(velocity_W(x).x(), velocity_W(x).y()), di.v_obs_W);
    if (h.feasible) {
      omega_c = wrap(h.psi - x.psi) / lim.tau_psi;
    } else {
      gc.status = Status::kNoFeasibleVelocity;
    }
  }
  const double avail = std::min(model.omega_eff(x), g.omega_lim);
  gc.saturated = std::abs(omega_c) > avail;
  gc.omega = clamp_abs(omega_c, avail);
  if (gc.dg.status == DgStatus::kIntrusion) {
    gc.status = Status::kIntrusion;
  } else if (gc.saturated && gc.status == Status::kOk) {
    gc.status = Status::kClampedToLimit;
  }
  gc.gamma_c = clamp_abs(std::atan2(to_goal.z(), std::max(dist_xy, kTiny)), lim.gamma_max);
  return gc;
}

AgentOutput SwarmGuidance::agent_command(AgentId id, const Group& g, const GroupCommand& gc,
                                         const StepInput& in) const {
  AgentOutput o = formation_command(id, g, gc, in);
  if (spec_.params.separation.enabled && o.status != Status::kUnknownAgent) {
    separate(id, g, in, o);
  }
  return o;
}

// Agent-to-agent separation (separation.hpp): between agents of different groups (within the
// group too with separation.same_group, and always against a member that has arrived and holds
// still) the most urgent conflict replaces the agent's command: the heading of its desired
// velocity (the heading-hold form of GUIDANCE.md §2.2, the turn limited by its own ω_eff only: it
// steers itself, not its group) and that velocity's speed within [V_min, V_max].
void SwarmGuidance::separate(AgentId id, const Group& g, const StepInput& in,
                             AgentOutput& o) const {
  const SeparationParams& sp = spec_.params.separation;
  // The common case, first and cheaply: the whole swarm in this agent's group and nobody
  // arrived leaves nobody to separate from (a formation that holds costs nothing here).
  const SeparationIndex* index = tick_index(in);
  if (!sp.same_group && g.members.size() == in.agents.size() &&
      (index != nullptr ? !index->any_arrived()
                        : std::none_of(in.agents.begin(), in.agents.end(),
                                       [](const AgentSnapshot& a) { return a.arrived; }))) {
    return;
  }
  const AgentSnapshot* self = snapshot(in, id);
  const int si = index_of(id);
  if (self == nullptr || si < 0 || self->arrived) {
    return;
  }
  const std::span<const AgentId> own =
      sp.same_group ? std::span<const AgentId>{} : std::span(g.members);
  const SeparationThreat threat =
      index != nullptr ? separation_threat(static_cast<std::size_t>(self - in.agents.data()),
                                           in.agents, *index, own, sp, spec_.params.avoidance)
                       : separation_threat(*self, in.agents, own, sp, spec_.params.avoidance);
  const double speed = threat.v_des_W.head<2>().norm();
  if (threat.other == kNoAgent || !(speed > kTinySpeed)) {
    return;
  }
  const VehicleModel& model = models_[static_cast<std::size_t>(si)];
  const VehicleLimits& lim = model.limits();
  const double psi_c = std::atan2(threat.v_des_W.y(), threat.v_des_W.x());
  o.omega_cmd =
      clamp_abs(wrap(psi_c - self->state.psi) / lim.tau_psi, model.omega_eff(self->state));
  o.command.V_c = std::clamp(speed, lim.v_min, lim.v_max);
  o.command.psi_c = psi_c;
  o.separating_from = threat.other;
}

AgentOutput SwarmGuidance::formation_command(AgentId id, const Group& g, const GroupCommand& gc,
                                             const StepInput& in) const {
  AgentOutput o;
  o.group = g.id;
  o.leader = g.leader;
  o.mode = g.mode;
  const AgentSnapshot* self = snapshot(in, id);
  const int si = index_of(id);
  if (self == nullptr || si < 0) {
    o.status = Status::kUnknownAgent;
    return o;
  }
  const VehicleModel& model = models_[static_cast<std::size_t>(si)];
  const VehicleLimits& lim = model.limits();
  const VehicleState& x = self->state;
  if (!finite_state(x)) {
    // A safe, finite command: cruise speed, level, straight on (or north if ψ is lost too).
    o.status = Status::kNonFiniteInput;
    o.command = VehicleCommand{lim.v_cruise, 0.0, std::isfinite(x.psi) ? wrap(x.psi) : 0.0};
    return o;
  }
  if (self->arrived) {
    o.mode = GroupMode::kArrived;
    o.command = VehicleCommand{x.V, x.gamma, x.psi};
    o.at_goal = true;
    return o;
  }
  o.at_goal = (x.p_W - agent_goal(id, g)).norm() < spec_.params.goal.arrival_radius;
  if (id == g.leader) {
    o.status = gc.status;
    o.omega_cmd = gc.omega;
    o.command =
        VehicleCommand{lim.v_cruise, gc.gamma_c, model.heading_command_for_rate(x.psi, gc.omega)};
    return o;
  }
  const AgentSnapshot* lead = snapshot(in, g.leader);
  if (lead == nullptr || !finite_state(lead->state) || gc.status == Status::kNonFiniteInput ||
      gc.status == Status::kUnknownAgent) {
    // No usable leader: hold the current heading at cruise speed.
    o.status = Status::kNonFiniteInput;
    o.command = VehicleCommand{lim.v_cruise, 0.0, x.psi};
    return o;
  }
  SlotInput si_in;
  si_in.leader = lead->state;
  // agent_velocity_W(*lead); the tick's index has it already (the same value).
  const auto lead_index = static_cast<std::size_t>(lead - in.agents.data());
  const SeparationIndex* index = tick_index(in);
  si_in.leader_v_W = index != nullptr && index->in_cell(lead_index) ? index->velocity(lead_index)
                                                                    : agent_velocity_W(*lead);
  si_in.leader_rate = lead->arrived ? 0.0 : gc.omega;
  si_in.slot_L = slot_rel(id, g.leader);
  si_in.self = x;
  const SlotOutput s = keep_slot(si_in, spec_.params.formation, lim);
  o.omega_cmd = s.omega;
  o.command = VehicleCommand{s.V_c, s.gamma_c, model.heading_command_for_rate(x.psi, s.omega)};
  return o;
}

AgentOutput SwarmGuidance::command(AgentId id, const GroupTable& table, const StepInput& in) const {
  for (const Group& g : table.groups) {
    if (std::find(g.members.begin(), g.members.end(), id) != g.members.end()) {
      return agent_command(id, g, group_command(g, in), in);
    }
  }
  AgentOutput o;
  o.status = Status::kUnknownAgent;
  const AgentSnapshot* self = snapshot(in, id);
  const int si = index_of(id);
  if (self != nullptr && si >= 0 && finite_state(self->state)) {
    o.command = VehicleCommand{spec_.agents[static_cast<std::size_t>(si)].limits.v_cruise, 0.0,
                               self->state.psi};
  }
  return o;
}

OwnDgCommands SwarmGuidance::own_dg_commands(AgentId id, const GroupTable& table,
                                             const StepInput& in) const {
  OwnDgCommands out;
  for (const Group& g : table.groups) {
    if (std::find(g.members.begin(), g.members.end(), id) == g.members.end()) {
      continue;
    }
    const Knowledge k = gather(g, in);
    Group probe = g;
    if (probe.obstacle == kNoObstacle) {
      // Not avoiding: the nearest obstacle this agent's radar reports.
      const TrackSet* set = find_tracks(in.tracks, id, index_of(id));
      double best = 0.0;
      if (set != nullptr) {
        for (const ObstacleTrack& tr : set->tracks) {
          if (finite_track(tr) && (probe.obstacle == kNoObstacle || tr.range < best)) {
            probe.obstacle = tr.obstacle_id;
            best = tr.range;
          }
        }
      }
    }
    if (probe.obstacle == kNoObstacle) {
      return out;
    }
    const DgOutput left =
        dg_horizontal(dg_input(probe, id, k, in, Side::kLeft), spec_.params.avoidance);
    const DgOutput right =
        dg_horizontal(dg_input(probe, id, k, in, Side::kRight), spec_.params.avoidance);
    out.obstacle = probe.obstacle;
    out.valid =
        left.status != DgStatus::kNonFiniteInput && right.status != DgStatus::kNonFiniteInput;
    out.omega_left = left.rate;
    out.omega_right = right.rate;
    return out;
  }
  return out;
}

}  // namespace skein::guidance
