#include "skein/transport/wire.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace skein::transport {

// ---- scenario hash ----------------------------------------------------------------------------

std::optional<std::uint64_t> parse_scenario_hash(std::string_view hex) {
  std::uint64_t v = 0;
  const char* end = hex.data() + hex.size();
  const auto [ptr, ec] = std::from_chars(hex.data(), end, v, 16);  // no sign, no "0x", no space
  if (hex.size() != 16 || ec != std::errc() || ptr != end) {
    return std::nullopt;
  }
  return v;
}

std::string format_scenario_hash(std::uint64_t hash) {
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(hash));
  return {buf.data()};
}

// ---- the real-number fields -------------------------------------------------------------------

namespace {

#define SKEIN_REAL(Msg, field, check)                                                             \
  RealField<msg::Msg> {                                                                           \
#field, [](const msg::Msg& m) { return m.field(); },                                          \
                                                      [](msg::Msg & m,                            \
                                                         double v) { m.field(v); },               \
                                                                                 RealCheck::check \
  }

constexpr RealField<msg::AgentState> kAgentStateReals[] = {
    SKEIN_REAL(AgentState, t_s, kTime),
    SKEIN_REAL(AgentState, x_m, kPosition),
    SKEIN_REAL(AgentState, y_m, kPosition),
    SKEIN_REAL(AgentState, z_m, kPosition),
    SKEIN_REAL(AgentState, v_mps, kSpeed),
    SKEIN_REAL(AgentState, gamma_rad, kFlightPath),
    SKEIN_REAL(AgentState, psi_rad, kHeading),
    SKEIN_REAL(AgentState, v_c_mps, kSpeed),
    SKEIN_REAL(AgentState, gamma_c_rad, kFlightPath),
    SKEIN_REAL(AgentState, psi_c_rad, kFinite),
    SKEIN_REAL(AgentState, omega_cmd_radps, kFinite),
    SKEIN_REAL(AgentState, dg_omega_left_radps, kFinite),
    SKEIN_REAL(AgentState, dg_omega_right_radps, kFinite),
    SKEIN_REAL(AgentState, rejoin_x_m, kPosition),
    SKEIN_REAL(AgentState, rejoin_y_m, kPosition),
    SKEIN_REAL(AgentState, rejoin_z_m, kPosition),
    SKEIN_REAL(AgentState, rejoin_v_mps, kSpeed),
    SKEIN_REAL(AgentState, rejoin_gamma_rad, kFlightPath),
    SKEIN_REAL(AgentState, rejoin_psi_rad, kHeading),
};
constexpr RealField<msg::ObstacleTrackMsg> kObstacleTrackReals[] = {
    SKEIN_REAL(ObstacleTrackMsg, x_m, kPosition),
    SKEIN_REAL(ObstacleTrackMsg, y_m, kPosition),
    SKEIN_REAL(ObstacleTrackMsg, z_m, kPosition),
    SKEIN_REAL(ObstacleTrackMsg, vx_mps, kFinite),
    SKEIN_REAL(ObstacleTrackMsg, vy_mps, kFinite),
    SKEIN_REAL(ObstacleTrackMsg, vz_mps, kFinite),
    SKEIN_REAL(ObstacleTrackMsg, safety_radius_m, kNonNegative),
    SKEIN_REAL(ObstacleTrackMsg, range_m, kNonNegative),
};
constexpr RealField<msg::RadarTrack> kRadarTrackReals[] = {
    SKEIN_REAL(RadarTrack, t_s, kTime),
};
constexpr RealField<msg::GroupDecision> kGroupDecisionReals[] = {
    SKEIN_REAL(GroupDecision, t_s, kTime),
    SKEIN_REAL(GroupDecision, omega_lim_radps, kNotNaN),
    SKEIN_REAL(GroupDecision, goal_x_m, kPosition),
    SKEIN_REAL(GroupDecision, goal_y_m, kPosition),
    SKEIN_REAL(GroupDecision, goal_z_m, kPosition),
};
constexpr RealField<msg::Event> kEventReals[] = {
    SKEIN_REAL(Event, t_s, kTime),
    SKEIN_REAL(Event, omega_c_radps, kAny),
    SKEIN_REAL(Event, omega_lim_radps, kAny),
};

#undef SKEIN_REAL

// The first `bound` values of from (a sequence<…, bound> on the wire).
template <class T>
void assign_cut(std::vector<T>& to, const std::vector<T>& from, std::size_t bound) {
  to.assign(from.begin(), from.begin() + static_cast<std::ptrdiff_t>(std::min(from.size(), bound)));
}

}  // namespace

std::span<const RealField<msg::AgentState>> real_fields(const msg::AgentState*) {
  return kAgentStateReals;
}
std::span<const RealField<msg::ObstacleTrackMsg>> real_fields(const msg::ObstacleTrackMsg*) {
  return kObstacleTrackReals;
}
std::span<const RealField<msg::RadarTrack>> real_fields(const msg::RadarTrack*) {
  return kRadarTrackReals;
}
std::span<const RealField<msg::GroupDecision>> real_fields(const msg::GroupDecision*) {
  return kGroupDecisionReals;
}
std::span<const RealField<msg::Event>> real_fields(const msg::Event*) { return kEventReals; }

// ---- AgentState ---------------------------------------------------------------------------------

static_assert(membership::kNoAge == msg::AGENT_STATE_NO_AGE);

msg::AgentState to_msg(const membership::PeerState& p, std::uint64_t scenario_hash) {
  msg::AgentState m;
  m.version(msg::AGENT_STATE_VERSION);
  m.agent_id(p.id);
  m.tick(p.tick);
  m.t_s(p.t);
  m.scenario_hash(scenario_hash);
  m.incarnation(p.incarnation);
  m.x_m(p.state.p_W.x());
  m.y_m(p.state.p_W.y());
  m.z_m(p.state.p_W.z());
  m.v_mps(p.state.V);
  m.gamma_rad(p.state.gamma);
  m.psi_rad(p.state.psi);
  m.v_c_mps(p.command.V_c);
  m.gamma_c_rad(p.command.gamma_c);
  m.psi_c_rad(p.command.psi_c);
  m.omega_cmd_radps(p.omega_cmd);
  m.mode(static_cast<std::uint8_t>(p.mode));
  m.group_id(p.group);
  m.leader_id(p.leader);
  m.group_epoch(p.group_epoch);
  m.arrived(p.arrived);
  m.zeta(p.zeta);
  const bool dg = p.dg.valid && p.dg.obstacle != guidance::kNoObstacle;
  m.dg_obstacle_id(dg ? p.dg.obstacle : guidance::kNoObstacle);
  m.dg_omega_left_radps(dg ? p.dg.omega_left : 0.0);
  m.dg_omega_right_radps(dg ? p.dg.omega_right : 0.0);
  m.publish_time_ns(p.publish_ns);
  m.last_sample(p.final);
  m.event_count(p.event_count);
  const membership::TickTiming& t = p.timing;
  assign_cut(m.state_age_us(), t.state_age_us, msg::AGENT_STATE_MAX_PEERS);
  m.track_age_us(t.track_age_us);
  m.stale_states(t.stale_states);
  m.tick_lateness_us(t.lateness_us);
  m.deadline_missed(t.deadline_missed);
  m.decision_mismatches(t.decision_mismatches);
  m.rejoin_request(p.rejoin_request);
  m.rejoin_agent(p.rejoin_agent);
  m.rejoin_tick(p.rejoin_tick);
  m.rejoin_group(p.rejoin_group);
  m.rejoin_x_m(p.rejoin_state.p_W.x());
  m.rejoin_y_m(p.rejoin_state.p_W.y());
  m.rejoin_z_m(p.rejoin_state.p_W.z());
  m.rejoin_v_mps(p.rejoin_state.V);
  m.rejoin_gamma_rad(p.rejoin_state.gamma);
  m.rejoin_psi_rad(p.rejoin_state.psi);
  m.rejoin_arrived(p.rejoin_arrived);
  assign_cut(m.gate_rejects(), p.gate_rejects, msg::GATE_REJECT_REASONS);
  // A sender's decisions of one tick are at most its group and the two halves of its split,
  // and a scenario has at most GROUP_DECISION_MAX_MEMBERS agents (the loader checks it).
  if (p.decisions.size() > msg::AGENT_STATE_MAX_DECISIONS) {
    throw std::length_error("agent " + std::to_string(p.id) + " tick " + std::to_string(p.tick) +
                            ": " + std::to_string(p.decisions.size()) +
                            " group decisions, more than an AgentState holds");
  }
  m.decisions().resize(p.decisions.size());
  for (std::size_t i = 0; i < p.decisions.size(); ++i) {
    GroupDecisionValues v;
    v.tick = p.tick - std::min<std::uint64_t>(p.tick, 1);
    v.t = p.t;  // the carrying sample's time (AgentState.idl)
    v.scenario_hash = scenario_hash;
    v.group = p.decisions[i];
    v.publisher = p.id;
    if (!to_msg(v, m.decisions()[i])) {
      throw std::length_error("agent " + std::to_string(p.id) + ": group " +
                              std::to_string(v.group.id) + " has more members than a " +
                              "GroupDecision holds");
    }
  }
  return m;
}

membership::PeerState from_msg(const msg::AgentState& m) {
  membership::PeerState p;
  p.id = m.agent_id();
  p.tick = m.tick();
  p.t = m.t_s();
  p.incarnation = m.incarnation();
  p.state.p_W = Eigen::Vector3d(m.x_m(), m.y_m(), m.z_m());
  p.state.V = m.v_mps();
  p.state.gamma = m.gamma_rad();
  p.state.psi = m.psi_rad();
  p.command.V_c = m.v_c_mps();
  p.command.gamma_c = m.gamma_c_rad();
  p.command.psi_c = m.psi_c_rad();
  p.omega_cmd = m.omega_cmd_radps();
  p.mode = static_cast<guidance::GroupMode>(m.mode());
  p.group = m.group_id();
  p.leader = m.leader_id();
  p.group_epoch = m.group_epoch();
  p.arrived = m.arrived();
  p.zeta = m.zeta();
  p.dg.obstacle = m.dg_obstacle_id();
  p.dg.omega_left = m.dg_omega_left_radps();
  p.dg.omega_right = m.dg_omega_right_radps();
  p.dg.valid = m.dg_obstacle_id() != guidance::kNoObstacle;
  p.publish_ns = m.publish_time_ns();
  p.final = m.last_sample();
  p.event_count = m.event_count();
  membership::TickTiming& t = p.timing;
  t.state_age_us.assign(m.state_age_us().begin(), m.state_age_us().end());
  t.track_age_us = m.track_age_us();
  t.stale_states = m.stale_states();
  t.lateness_us = m.tick_lateness_us();
  t.deadline_missed = m.deadline_missed();
  t.decision_mismatches = m.decision_mismatches();
  p.rejoin_request = m.rejoin_request();
  p.rejoin_agent = m.rejoin_agent();
  p.rejoin_tick = m.rejoin_tick();
  p.rejoin_group = m.rejoin_group();
  p.rejoin_state.p_W = Eigen::Vector3d(m.rejoin_x_m(), m.rejoin_y_m(), m.rejoin_z_m());
  p.rejoin_state.V = m.rejoin_v_mps();
  p.rejoin_state.gamma = m.rejoin_gamma_rad();
  p.rejoin_state.psi = m.rejoin_psi_rad();
  p.rejoin_arrived = m.rejoin_arrived();
  p.gate_rejects.assign(m.gate_rejects().begin(), m.gate_rejects().end());
  for (const msg::GroupDecision& d : m.decisions()) {
    p.decisions.push_back(from_msg(d).group);
  }
  return p;
}

// ---- RadarTrack ---------------------------------------------------------------------------------

msg::ObstacleTrackMsg to_msg(const guidance::ObstacleTrack& t) {
  msg::ObstacleTrackMsg m;
  m.obstacle_id(t.obstacle_id);
  m.x_m(t.p_W.x());
  m.y_m(t.p_W.y());
  m.z_m(t.p_W.z());
  m.vx_mps(t.v_W.x());
  m.vy_mps(t.v_W.y());
  m.vz_mps(t.v_W.z());
  m.safety_radius_m(t.safety_radius);
  m.range_m(t.range);
  m.zeta(t.zeta);
  return m;
}

guidance::ObstacleTrack from_msg(const msg::ObstacleTrackMsg& m) {
  guidance::ObstacleTrack t;
  t.obstacle_id = m.obstacle_id();
  t.p_W = Eigen::Vector3d(m.x_m(), m.y_m(), m.z_m());
  t.v_W = Eigen::Vector3d(m.vx_mps(), m.vy_mps(), m.vz_mps());
  t.safety_radius = m.safety_radius_m();
  t.range = m.range_m();
  t.zeta = m.zeta();
  return t;
}

bool to_msg(const RadarTrackValues& v, msg::RadarTrack& out) {
  out = msg::RadarTrack{};
  out.version(msg::RADAR_TRACK_VERSION);
  out.tick(v.tick);
  out.t_s(v.t);
  out.scenario_hash(v.scenario_hash);
  out.incarnation(v.incarnation);
  const std::size_t n = std::min<std::size_t>(v.agents.size(), msg::RADAR_TRACK_MAX_AGENTS);
  bool fits = n == v.agents.size();
  out.agents().resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const guidance::TrackSet& set = v.agents[a];
    msg::AgentTracksMsg& m = out.agents()[a];
    m.agent_id(set.agent_id);
    const std::size_t k = std::min<std::size_t>(set.tracks.size(), msg::RADAR_TRACK_MAX_TRACKS);
    fits = fits && k == set.tracks.size();
    m.tracks().reserve(k);
    for (std::size_t i = 0; i < k; ++i) {
      m.tracks().push_back(to_msg(set.tracks[i]));
    }
  }
  out.publish_time_ns(v.publish_time_ns);
  assign_cut(out.gate_rejects(), v.gate_rejects, msg::GATE_REJECT_REASONS);
  return fits;
}

RadarTrackValues from_msg(const msg::RadarTrack& m) {
  RadarTrackValues v;
  v.tick = m.tick();
  v.t = m.t_s();
  v.scenario_hash = m.scenario_hash();
  v.incarnation = m.incarnation();
  v.agents.resize(m.agents().size());
  for (std::size_t a = 0; a < m.agents().size(); ++a) {
    const msg::AgentTracksMsg& am = m.agents()[a];
    guidance::TrackSet& set = v.agents[a];
    set.agent_id = am.agent_id();
    set.tracks.reserve(am.tracks().size());
    for (const msg::ObstacleTrackMsg& t : am.tracks()) {
      set.tracks.push_back(from_msg(t));
    }
  }
  v.publish_time_ns = m.publish_time_ns();
  v.gate_rejects.assign(m.gate_rejects().begin(), m.gate_rejects().end());
  return v;
}

// ---- GroupDecision ------------------------------------------------------------------------------

bool to_msg(const GroupDecisionValues& v, msg::GroupDecision& out) {
  const guidance::Group& g = v.group;
  out = msg::GroupDecision{};
  out.version(msg::GROUP_DECISION_VERSION);
  out.group_id(g.id);
  out.epoch(g.epoch);
  out.tick(v.tick);
  out.t_s(v.t);
  out.scenario_hash(v.scenario_hash);
  out.leader_id(g.leader);
  assign_cut(out.members(), g.members, msg::GROUP_DECISION_MAX_MEMBERS);
  out.mode(static_cast<std::uint8_t>(g.mode));
  out.side(static_cast<std::int32_t>(g.side));
  out.plane(static_cast<std::uint8_t>(g.plane));
  out.commanding_id(g.commanding);
  out.obstacle_id(g.obstacle);
  out.omega_lim_radps(g.omega_lim);
  out.goal_x_m(g.goal_W.x());
  out.goal_y_m(g.goal_W.y());
  out.goal_z_m(g.goal_W.z());
  out.publisher_id(v.publisher);
  return out.members().size() == g.members.size();
}

GroupDecisionValues from_msg(const msg::GroupDecision& m) {
  GroupDecisionValues v;
  v.tick = m.tick();
  v.t = m.t_s();
  v.scenario_hash = m.scenario_hash();
  guidance::Group& g = v.group;
  g.id = m.group_id();
  g.epoch = m.epoch();
  g.leader = m.leader_id();
  g.members.assign(m.members().begin(), m.members().end());
  g.mode = static_cast<guidance::GroupMode>(m.mode());
  g.side = static_cast<guidance::Side>(m.side());
  g.plane = static_cast<guidance::AvoidPlane>(m.plane());
  g.commanding = m.commanding_id();
  g.obstacle = m.obstacle_id();
  g.omega_lim = m.omega_lim_radps();
  g.goal_W = Eigen::Vector3d(m.goal_x_m(), m.goal_y_m(), m.goal_z_m());
  v.publisher = m.publisher_id();
  return v;
}

// ---- Event --------------------------------------------------------------------------------------

namespace {

// Copies s into a bounded wire string; false when it had to cut.
template <std::size_t N>
bool assign_bounded(eprosima::fastrtps::fixed_string<N>& out, const std::string& s) {
  // Not fixed_string::assign(): in Fast DDS 2.9 it does not write the terminating NUL, so a
  // shorter string after a longer one would keep the old tail (c_str() is what is serialised).
  out = s.substr(0, std::min(s.size(), N));
  return s.size() <= N;
}

}  // namespace

bool to_msg(const sim::EventRecord& e, std::uint64_t scenario_hash, std::string_view source,
            std::uint32_t index, msg::Event& out) {
  out = msg::Event{};
  bool complete = true;
  out.version(msg::EVENT_VERSION);
  out.tick(e.tick);
  out.t_s(e.t);
  out.scenario_hash(scenario_hash);
  complete = assign_bounded(out.source(), std::string(source)) && complete;
  complete = assign_bounded(out.type(), e.type) && complete;
  out.group_id(e.group);
  out.agent_id(e.agent);
  out.leader_id(e.leader);
  assign_cut(out.members(), e.members, msg::EVENT_MAX_MEMBERS);
  complete = complete && out.members().size() == e.members.size();
  out.side(static_cast<std::int32_t>(e.side));
  complete = assign_bounded(out.plane(), e.plane) && complete;
  out.commanding_id(e.commanding);
  out.omega_c_radps(e.omega_c);
  out.omega_lim_radps(e.omega_lim);
  out.parent_group_id(e.parent);
  complete = assign_bounded(out.detail(), e.detail) && complete;
  out.index_in_tick(index);
  return complete;
}

sim::EventRecord from_msg(const msg::Event& m, std::uint32_t* index) {
  sim::EventRecord e;
  e.tick = m.tick();
  e.t = m.t_s();
  e.type = m.type().to_string();
  e.group = m.group_id();
  e.agent = m.agent_id();
  e.leader = m.leader_id();
  e.members.assign(m.members().begin(), m.members().end());
  e.side = static_cast<guidance::Side>(m.side());
  e.plane = m.plane().to_string();
  e.commanding = m.commanding_id();
  e.omega_c = m.omega_c_radps();
  e.omega_lim = m.omega_lim_radps();
  e.parent = m.parent_group_id();
  e.detail = m.detail().to_string();
  if (index != nullptr) {
    *index = m.index_in_tick();
  }
  return e;
}

}  // namespace skein::transport
