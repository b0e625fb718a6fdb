#include "skein/transport/convert.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace skein::transport {

// ---- scenario hash ----------------------------------------------------------------------------

std::optional<std::uint64_t> parse_scenario_hash(std::string_view hex) {
  if (hex.size() != 16) {
    return std::nullopt;
  }
  std::uint64_t v = 0;
  for (const char c : hex) {
    std::uint64_t d = 0;
    if (c >= '0' && c <= '9') {
      d = static_cast<std::uint64_t>(c) - static_cast<std::uint64_t>('0');
    } else if (c >= 'a' && c <= 'f') {
      d = static_cast<std::uint64_t>(c) - static_cast<std::uint64_t>('a') + 10U;
    } else if (c >= 'A' && c <= 'F') {
      d = static_cast<std::uint64_t>(c) - static_cast<std::uint64_t>('A') + 10U;
    } else {
      return std::nullopt;
    }
    v = (v << 4U) | d;
  }
  return v;
}

std::string format_scenario_hash(std::uint64_t hash) {
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(hash));
  return {buf.data()};
}

// ---- AgentState ---------------------------------------------------------------------------------

msg::AgentState to_msg(const AgentStateValues& v) {
  msg::AgentState m;
  m.version(msg::AGENT_STATE_VERSION);
  m.agent_id(v.snapshot.id);
  m.tick(v.tick);
  m.t_s(v.t);
  m.scenario_hash(v.scenario_hash);
  m.incarnation(v.incarnation);
  m.x_m(v.snapshot.state.p_W.x());
  m.y_m(v.snapshot.state.p_W.y());
  m.z_m(v.snapshot.state.p_W.z());
  m.v_mps(v.snapshot.state.V);
  m.gamma_rad(v.snapshot.state.gamma);
  m.psi_rad(v.snapshot.state.psi);
  m.v_c_mps(v.command.V_c);
  m.gamma_c_rad(v.command.gamma_c);
  m.psi_c_rad(v.command.psi_c);
  m.omega_cmd_radps(v.omega_cmd);
  m.mode(static_cast<std::uint8_t>(v.mode));
  m.group_id(v.group);
  m.leader_id(v.leader);
  m.group_epoch(v.group_epoch);
  m.arrived(v.snapshot.arrived);
  m.zeta(v.zeta);
  const bool dg = v.dg.valid && v.dg.obstacle != guidance::kNoObstacle;
  m.dg_obstacle_id(dg ? v.dg.obstacle : guidance::kNoObstacle);
  m.dg_omega_left_radps(dg ? v.dg.omega_left : 0.0);
  m.dg_omega_right_radps(dg ? v.dg.omega_right : 0.0);
  m.publish_time_ns(v.publish_time_ns);
  return m;
}

AgentStateValues from_msg(const msg::AgentState& m) {
  AgentStateValues v;
  v.tick = m.tick();
  v.t = m.t_s();
  v.scenario_hash = m.scenario_hash();
  v.incarnation = m.incarnation();
  v.snapshot.id = m.agent_id();
  v.snapshot.state.p_W = Eigen::Vector3d(m.x_m(), m.y_m(), m.z_m());
  v.snapshot.state.V = m.v_mps();
  v.snapshot.state.gamma = m.gamma_rad();
  v.snapshot.state.psi = m.psi_rad();
  v.snapshot.alive = true;
  v.snapshot.arrived = m.arrived();
  v.command.V_c = m.v_c_mps();
  v.command.gamma_c = m.gamma_c_rad();
  v.command.psi_c = m.psi_c_rad();
  v.omega_cmd = m.omega_cmd_radps();
  v.mode = static_cast<guidance::GroupMode>(m.mode());
  v.group = m.group_id();
  v.leader = m.leader_id();
  v.group_epoch = m.group_epoch();
  v.zeta = m.zeta();
  v.dg.obstacle = m.dg_obstacle_id();
  v.dg.omega_left = m.dg_omega_left_radps();
  v.dg.omega_right = m.dg_omega_right_radps();
  v.dg.valid = m.dg_obstacle_id() != guidance::kNoObstacle;
  v.publish_time_ns = m.publish_time_ns();
  return v;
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
  const std::size_t n = std::min<std::size_t>(g.members.size(), msg::GROUP_DECISION_MAX_MEMBERS);
  out.members().assign(g.members.begin(), g.members.begin() + static_cast<std::ptrdiff_t>(n));
  out.mode(static_cast<std::uint8_t>(g.mode));
  out.side(static_cast<std::int32_t>(g.side));
  out.plane(static_cast<std::uint8_t>(g.plane));
  out.commanding_id(g.commanding);
  out.obstacle_id(g.obstacle);
  out.omega_lim_radps(g.omega_lim);
  out.goal_x_m(g.goal_W.x());
  out.goal_y_m(g.goal_W.y());
  out.goal_z_m(g.goal_W.z());
  return n == g.members.size();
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

bool to_msg(const EventValues& v, msg::Event& out) {
  out = msg::Event{};
  bool complete = true;
  out.version(msg::EVENT_VERSION);
  out.tick(v.tick);
  out.t_s(v.t);
  out.scenario_hash(v.scenario_hash);
  complete = assign_bounded(out.source(), v.source) && complete;
  complete = assign_bounded(out.type(), v.type) && complete;
  out.group_id(v.group);
  out.agent_id(v.agent);
  out.leader_id(v.leader);
  const std::size_t n = std::min<std::size_t>(v.members.size(), msg::EVENT_MAX_MEMBERS);
  out.members().assign(v.members.begin(), v.members.begin() + static_cast<std::ptrdiff_t>(n));
  complete = complete && n == v.members.size();
  out.side(v.side);
  complete = assign_bounded(out.plane(), v.plane) && complete;
  out.commanding_id(v.commanding);
  out.omega_c_radps(v.omega_c);
  out.omega_lim_radps(v.omega_lim);
  out.parent_group_id(v.parent);
  complete = assign_bounded(out.detail(), v.detail) && complete;
  return complete;
}

EventValues from_msg(const msg::Event& m) {
  EventValues v;
  v.tick = m.tick();
  v.t = m.t_s();
  v.scenario_hash = m.scenario_hash();
  v.source = m.source().to_string();
  v.type = m.type().to_string();
  v.group = m.group_id();
  v.agent = m.agent_id();
  v.leader = m.leader_id();
  v.members.assign(m.members().begin(), m.members().end());
  v.side = m.side();
  v.plane = m.plane().to_string();
  v.commanding = m.commanding_id();
  v.omega_c = m.omega_c_radps();
  v.omega_lim = m.omega_lim_radps();
  v.parent = m.parent_group_id();
  v.detail = m.detail().to_string();
  return v;
}

// ---- Control ------------------------------------------------------------------------------------

msg::Control to_msg(const ControlValues& v) {
  msg::Control m;
  m.version(msg::CONTROL_VERSION);
  m.command(static_cast<std::uint8_t>(v.command));
  m.start_epoch_ns(v.start_epoch_ns);
  m.scenario_hash(v.scenario_hash);
  m.mode(static_cast<std::uint8_t>(v.mode));
  m.rate_hz(v.rate_hz);
  m.speedup(v.speedup);
  return m;
}

std::optional<ControlValues> from_msg(const msg::Control& m) {
  ControlValues v;
  if (m.command() == msg::CONTROL_COMMAND_START) {
    v.command = ControlCommand::kStart;
  } else if (m.command() == msg::CONTROL_COMMAND_STOP) {
    v.command = ControlCommand::kStop;
  } else {
    return std::nullopt;
  }
  if (m.mode() == msg::CONTROL_MODE_LOCKSTEP) {
    v.mode = RunMode::kLockstep;
  } else if (m.mode() == msg::CONTROL_MODE_REALTIME) {
    v.mode = RunMode::kRealtime;
  } else {
    return std::nullopt;
  }
  v.start_epoch_ns = m.start_epoch_ns();
  v.scenario_hash = m.scenario_hash();
  v.rate_hz = m.rate_hz();
  v.speedup = m.speedup();
  return v;
}

}  // namespace skein::transport
