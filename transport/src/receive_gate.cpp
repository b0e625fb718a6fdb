#include "skein/transport/receive_gate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "skein/transport/convert.hpp"

namespace skein::transport {

namespace {

constexpr double kHalfPi = guidance::kPi / 2.0;
constexpr double kAngleSlack = 1e-9;  // [rad]: ψ wrapped to (−π, π] may round a hair beyond π

std::string who_agent(std::uint32_t id) { return "agent " + std::to_string(id); }

// splitmix64: a well-mixed 64-bit hash step.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

// A uniform draw in [0, 1) determined by (seed, stream, key, tick, salt) alone.
double draw(std::uint64_t seed, Stream s, std::uint32_t key, std::uint64_t tick,
            std::uint64_t salt) {
  std::uint64_t h = mix(seed);
  h = mix(h ^ static_cast<std::uint64_t>(s));
  h = mix(h ^ key);
  h = mix(h ^ tick);
  h = mix(h ^ salt);
  return static_cast<double>(h >> 11U) * 0x1.0p-53;
}

// First non-finite field of a list, or nullptr.
struct Field {
  const char* name;
  double value;
};
template <std::size_t N>
const char* first_non_finite(const std::array<Field, N>& fields) {
  for (const Field& f : fields) {
    if (!std::isfinite(f.value)) {
      return f.name;
    }
  }
  return nullptr;
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

const char* to_string(Stream s) {
  switch (s) {
    case Stream::kAgentState:
      return "agent_state";
    case Stream::kRadarTrack:
      return "radar_track";
    case Stream::kGroupDecision:
      return "group_decision";
    case Stream::kEvent:
      return "event";
    case Stream::kControl:
      return "control";
  }
  return "unknown";
}

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::kVersion:
      return "version";
    case RejectReason::kScenarioHash:
      return "scenario_hash";
    case RejectReason::kUnknownAgent:
      return "unknown_agent";
    case RejectReason::kUnknownObstacle:
      return "unknown_obstacle";
    case RejectReason::kNonFinite:
      return "non_finite";
    case RejectReason::kTickBackwards:
      return "tick_backwards";
    case RejectReason::kTickRepeated:
      return "tick_repeated";
    case RejectReason::kSpeedRange:
      return "speed_range";
    case RejectReason::kAngleRange:
      return "angle_range";
    case RejectReason::kPositionRange:
      return "position_range";
    case RejectReason::kEnumRange:
      return "enum_range";
    case RejectReason::kBadMembers:
      return "bad_members";
    case RejectReason::kTooManyTracks:
      return "too_many_tracks";
    case RejectReason::kBadValue:
      return "bad_value";
  }
  return "unknown";
}

std::vector<std::string> validate(const GateConfig& c) {
  std::vector<std::string> problems;
  if (c.agents.empty()) {
    problems.emplace_back("agents: the scenario's agent list is empty");
  }
  for (std::size_t i = 0; i < c.agents.size(); ++i) {
    const guidance::AgentSpec& a = c.agents[i];
    if (a.id == guidance::kNoAgent) {
      problems.push_back("agents[" + std::to_string(i) + "]: id 0 is reserved for \"no agent\"");
    }
    if (!(std::isfinite(a.limits.v_max) && a.limits.v_max > 0.0)) {
      problems.push_back("agents[" + std::to_string(i) + "]: v_max must be finite and > 0, got " +
                         num(a.limits.v_max));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.agents[j].id == a.id) {
        problems.push_back("agents[" + std::to_string(i) + "]: duplicate id " +
                           std::to_string(a.id));
      }
    }
  }
  if (!(c.position_bound_m > 0.0)) {  // +inf is allowed: no bound
    problems.push_back("position_bound_m must be > 0, got " + num(c.position_bound_m));
  }
  const LinkEmulation& l = c.link;
  if (!(std::isfinite(l.delay) && l.delay >= 0.0)) {
    problems.push_back("link.delay must be finite and >= 0, got " + num(l.delay));
  }
  if (!(std::isfinite(l.jitter) && l.jitter >= 0.0)) {
    problems.push_back("link.jitter must be finite and >= 0, got " + num(l.jitter));
  }
  if (!(l.loss_probability >= 0.0 && l.loss_probability <= 1.0)) {
    problems.push_back("link.loss_probability must be in [0, 1], got " + num(l.loss_probability));
  }
  return problems;
}

ReceiveGate::ReceiveGate(GateConfig config, RejectLog log)
    : config_(std::move(config)), log_(std::move(log)) {
  const std::vector<std::string> problems = validate(config_);
  if (!problems.empty()) {
    std::string what = "ReceiveGate config:";
    for (const std::string& p : problems) {
      what += " " + p + ";";
    }
    throw std::invalid_argument(what);
  }
}

const guidance::AgentSpec* ReceiveGate::agent(std::uint32_t id) const {
  for (const guidance::AgentSpec& a : config_.agents) {
    if (a.id == id) {
      return &a;
    }
  }
  return nullptr;
}

bool ReceiveGate::known_agent_or_none(std::uint32_t id) const {
  return id == guidance::kNoAgent || agent(id) != nullptr;
}

bool ReceiveGate::known_obstacle(std::uint32_t id) const {
  if (config_.obstacles.empty()) {
    return id != guidance::kNoObstacle;
  }
  return std::find(config_.obstacles.begin(), config_.obstacles.end(), id) !=
         config_.obstacles.end();
}

Verdict ReceiveGate::reject(Stream s, RejectReason r, const std::string& message) {
  const std::uint64_t n = ++rejects_[static_cast<std::size_t>(r)];
  if (log_ && n <= config_.log_first) {
    log_(Rejection{r, s, message, n});
  }
  return Verdict{Verdict::Kind::kRejected, r};
}

Verdict ReceiveGate::reject_hash(Stream s, std::uint64_t theirs, const std::string& who) {
  return reject(s, RejectReason::kScenarioHash,
                std::string(to_string(s)) + " from " + who + ": scenario hash " +
                    format_scenario_hash(theirs) + " differs from ours " +
                    format_scenario_hash(config_.scenario_hash) +
                    " (another scenario file, or other overrides)");
}

template <class Prefix>
std::optional<Verdict> ReceiveGate::out_of_order(Stream s, const TickLog& log,
                                                 const TickLog::key_type& key, std::uint64_t tick,
                                                 bool repeat_ok, const Prefix& prefix) {
  const auto it = log.find(key);
  if (it == log.end() || tick > it->second) {
    return std::nullopt;
  }
  if (tick < it->second) {
    return reject(
        s, RejectReason::kTickBackwards,
        prefix() + ": tick " + std::to_string(tick) + " after tick " + std::to_string(it->second));
  }
  if (!repeat_ok) {
    return reject(s, RejectReason::kTickRepeated,
                  prefix() + ": tick " + std::to_string(tick) + " again");
  }
  return std::nullopt;
}

bool ReceiveGate::due(std::uint64_t due_tick, double due_time, const GateTime& now) const {
  if (config_.link.unit == LinkEmulation::Unit::kTicks) {
    return now.tick >= due_tick;
  }
  return now.time_s >= due_time;
}

template <class Msg>
Verdict ReceiveGate::admit(Stream s, std::uint32_t key, std::uint64_t tick, const Msg& m,
                           const GateTime& now, std::deque<Pending<Msg>>& queue) {
  const LinkEmulation& l = config_.link;
  const bool emulate = l.enabled() && (l.include_event_and_control ||
                                       (s != Stream::kEvent && s != Stream::kControl));
  Pending<Msg> p{m, 0, 0.0, seq_++};
  if (emulate) {
    if (l.loss_probability > 0.0 && draw(l.seed, s, key, tick, 1) < l.loss_probability) {
      ++dropped_[static_cast<std::size_t>(s)];
      return Verdict{Verdict::Kind::kDropped, RejectReason::kBadValue};
    }
    const double extra = l.jitter > 0.0 ? l.jitter * draw(l.seed, s, key, tick, 2) : 0.0;
    const double d = l.delay + extra;
    if (l.unit == LinkEmulation::Unit::kTicks) {
      p.due_tick = tick + static_cast<std::uint64_t>(std::ceil(d));
    } else {
      p.due_time = now.time_s + d;
    }
  } else {
    p.due_tick = 0;  // due at once
    p.due_time = -std::numeric_limits<double>::infinity();
  }
  queue.push_back(std::move(p));
  ++accepted_[static_cast<std::size_t>(s)];
  return Verdict{};
}

template <class Msg>
void ReceiveGate::release_queue(const GateTime& now, std::deque<Pending<Msg>>& queue,
                                std::vector<Msg>& out, std::size_t& n) const {
  // Keep acceptance order among the due ones; the rest stay queued in their order.
  std::deque<Pending<Msg>> keep;
  for (Pending<Msg>& p : queue) {
    if (due(p.due_tick, p.due_time, now)) {
      out.push_back(std::move(p.msg));
      ++n;
    } else {
      keep.push_back(std::move(p));
    }
  }
  queue.swap(keep);
}

std::size_t ReceiveGate::release(const GateTime& now, Released& out) {
  std::size_t n = 0;
  release_queue(now, agent_states_, out.agent_states, n);
  release_queue(now, radar_tracks_, out.radar_tracks, n);
  release_queue(now, group_decisions_, out.group_decisions, n);
  release_queue(now, events_, out.events, n);
  release_queue(now, controls_, out.controls, n);
  return n;
}

std::uint64_t ReceiveGate::rejected_total() const {
  std::uint64_t n = 0;
  for (const std::uint64_t c : rejects_) {
    n += c;
  }
  return n;
}

std::map<std::string, std::uint64_t> ReceiveGate::reject_counts() const {
  std::map<std::string, std::uint64_t> m;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    if (rejects_[i] != 0) {
      m[to_string(static_cast<RejectReason>(i))] = rejects_[i];
    }
  }
  return m;
}

std::size_t ReceiveGate::pending() const {
  return agent_states_.size() + radar_tracks_.size() + group_decisions_.size() + events_.size() +
         controls_.size();
}

// ---- AgentState ---------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::AgentState& m, const GateTime& now) {
  constexpr Stream kStream = Stream::kAgentState;
  const std::string who = who_agent(m.agent_id());
  if (m.version() != msg::AGENT_STATE_VERSION) {
    return reject(kStream, RejectReason::kVersion,
                  "agent_state from " + who + ": version " + std::to_string(m.version()) +
                      ", ours is " + std::to_string(msg::AGENT_STATE_VERSION));
  }
  if (m.scenario_hash() != config_.scenario_hash) {
    return reject_hash(kStream, m.scenario_hash(), who);
  }
  const guidance::AgentSpec* spec = agent(m.agent_id());
  if (spec == nullptr) {
    return reject(kStream, RejectReason::kUnknownAgent,
                  "agent_state: agent id " + std::to_string(m.agent_id()) +
                      " is not one of the scenario's " + std::to_string(config_.agents.size()) +
                      " agents");
  }
  const std::array<Field, 19> fields{{{"t_s", m.t_s()},
                                      {"x_m", m.x_m()},
                                      {"y_m", m.y_m()},
                                      {"z_m", m.z_m()},
                                      {"v_mps", m.v_mps()},
                                      {"gamma_rad", m.gamma_rad()},
                                      {"psi_rad", m.psi_rad()},
                                      {"v_c_mps", m.v_c_mps()},
                                      {"gamma_c_rad", m.gamma_c_rad()},
                                      {"psi_c_rad", m.psi_c_rad()},
                                      {"omega_cmd_radps", m.omega_cmd_radps()},
                                      {"dg_omega_left_radps", m.dg_omega_left_radps()},
                                      {"dg_omega_right_radps", m.dg_omega_right_radps()},
                                      {"rejoin_x_m", m.rejoin_x_m()},
                                      {"rejoin_y_m", m.rejoin_y_m()},
                                      {"rejoin_z_m", m.rejoin_z_m()},
                                      {"rejoin_v_mps", m.rejoin_v_mps()},
                                      {"rejoin_gamma_rad", m.rejoin_gamma_rad()},
                                      {"rejoin_psi_rad", m.rejoin_psi_rad()}}};
  if (const char* f = first_non_finite(fields)) {
    return reject(kStream, RejectReason::kNonFinite,
                  "agent_state from " + who + " tick " + std::to_string(m.tick()) + ": " + f +
                      " is not finite");
  }
  if (m.t_s() < 0.0) {
    return reject(kStream, RejectReason::kBadValue,
                  "agent_state from " + who + ": t_s " + num(m.t_s()) + " < 0");
  }
  const double v_top = 2.0 * spec->limits.v_max;
  if (m.v_mps() < 0.0 || m.v_mps() > v_top || m.v_c_mps() < 0.0 || m.v_c_mps() > v_top) {
    return reject(kStream, RejectReason::kSpeedRange,
                  "agent_state from " + who + ": speed " + num(m.v_mps()) + " m/s (command " +
                      num(m.v_c_mps()) + ") outside [0, " + num(v_top) + "] (2 v_max)");
  }
  if (std::abs(m.gamma_rad()) > kHalfPi || std::abs(m.gamma_c_rad()) > kHalfPi ||
      std::abs(m.psi_rad()) > guidance::kPi + kAngleSlack) {
    return reject(kStream, RejectReason::kAngleRange,
                  "agent_state from " + who + ": gamma " + num(m.gamma_rad()) + " (command " +
                      num(m.gamma_c_rad()) + ") or psi " + num(m.psi_rad()) + " out of range");
  }
  const double b = config_.position_bound_m;
  if (std::abs(m.x_m()) > b || std::abs(m.y_m()) > b || std::abs(m.z_m()) > b) {
    return reject(kStream, RejectReason::kPositionRange,
                  "agent_state from " + who + ": position (" + num(m.x_m()) + ", " + num(m.y_m()) +
                      ", " + num(m.z_m()) + ") beyond " + num(b) + " m");
  }
  if (m.mode() > static_cast<std::uint8_t>(guidance::GroupMode::kArrived)) {
    return reject(
        kStream, RejectReason::kEnumRange,
        "agent_state from " + who + ": mode " + std::to_string(m.mode()) + " is not 0, 1 or 2");
  }
  if (!known_agent_or_none(m.leader_id())) {
    return reject(kStream, RejectReason::kUnknownAgent,
                  "agent_state from " + who + ": leader " + std::to_string(m.leader_id()) +
                      " is not in the scenario");
  }
  if (m.dg_obstacle_id() != guidance::kNoObstacle && !known_obstacle(m.dg_obstacle_id())) {
    return reject(kStream, RejectReason::kUnknownObstacle,
                  "agent_state from " + who + ": obstacle " + std::to_string(m.dg_obstacle_id()) +
                      " is not in the scenario");
  }
  if (!known_agent_or_none(m.rejoin_agent())) {
    return reject(kStream, RejectReason::kUnknownAgent,
                  "agent_state from " + who + ": rejoin of agent " +
                      std::to_string(m.rejoin_agent()) + ", not in the scenario");
  }
  const auto key = std::make_pair(m.agent_id(), m.incarnation());
  // A rejoin request repeats its tick.
  if (auto v = out_of_order(kStream, agent_ticks_, key, m.tick(), m.rejoin_request(),
                            [&] { return "agent_state from " + who; })) {
    return *v;
  }
  agent_ticks_[key] = m.tick();
  return admit(kStream, m.agent_id(), m.tick(), m, now, agent_states_);
}

// ---- RadarTrack ---------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::RadarTrack& m, const GateTime& now) {
  constexpr Stream kStream = Stream::kRadarTrack;
  // Texts are made only for a rejection: this runs for every frame.
  const auto who = [&m] { return "radar (frame of tick " + std::to_string(m.tick()) + ")"; };
  if (m.version() != msg::RADAR_TRACK_VERSION) {
    return reject(kStream, RejectReason::kVersion,
                  "radar_track from " + who() + ": version " + std::to_string(m.version()) +
                      ", ours is " + std::to_string(msg::RADAR_TRACK_VERSION));
  }
  if (m.scenario_hash() != config_.scenario_hash) {
    return reject_hash(kStream, m.scenario_hash(), who());
  }
  if (!std::isfinite(m.t_s()) || m.t_s() < 0.0) {
    return reject(kStream,
                  std::isfinite(m.t_s()) ? RejectReason::kBadValue : RejectReason::kNonFinite,
                  "radar_track from " + who() + ": t_s " + num(m.t_s()));
  }
  if (m.agents().size() > msg::RADAR_TRACK_MAX_AGENTS) {
    return reject(kStream, RejectReason::kTooManyTracks,
                  "radar_track from " + who() + ": " + std::to_string(m.agents().size()) +
                      " agents, at most " + std::to_string(msg::RADAR_TRACK_MAX_AGENTS));
  }
  // The whole frame is refused if any part of it is bad: a radar that sends one bad track
  // cannot be trusted with the others of the same frame.
  const double b = config_.position_bound_m;
  const auto& agents = m.agents();
  for (auto a_it = agents.begin(); a_it != agents.end(); ++a_it) {
    const msg::AgentTracksMsg& a = *a_it;
    const auto of = [&] {
      return "radar_track from " + who() + ", agent " + std::to_string(a.agent_id());
    };
    if (agent(a.agent_id()) == nullptr) {
      return reject(kStream, RejectReason::kUnknownAgent, of() + ": not in the scenario");
    }
    // At most 64 entries: a scan of the earlier ones, no allocation per frame.
    if (std::any_of(agents.begin(), a_it,
                    [&a](const msg::AgentTracksMsg& e) { return e.agent_id() == a.agent_id(); })) {
      return reject(kStream, RejectReason::kBadValue, of() + ": twice in one frame");
    }
    if (a.tracks().size() > msg::RADAR_TRACK_MAX_TRACKS) {
      return reject(kStream, RejectReason::kTooManyTracks,
                    of() + ": " + std::to_string(a.tracks().size()) + " tracks, at most " +
                        std::to_string(msg::RADAR_TRACK_MAX_TRACKS));
    }
    for (const msg::ObstacleTrackMsg& t : a.tracks()) {
      const auto what = [&] {
        return of() + ", obstacle " + std::to_string(t.obstacle_id()) + ": ";
      };
      if (!known_obstacle(t.obstacle_id())) {
        return reject(kStream, RejectReason::kUnknownObstacle, what() + "not in the scenario");
      }
      const std::array<Field, 8> fields{{{"x_m", t.x_m()},
                                         {"y_m", t.y_m()},
                                         {"z_m", t.z_m()},
                                         {"vx_mps", t.vx_mps()},
                                         {"vy_mps", t.vy_mps()},
                                         {"vz_mps", t.vz_mps()},
                                         {"safety_radius_m", t.safety_radius_m()},
                                         {"range_m", t.range_m()}}};
      if (const char* f = first_non_finite(fields)) {
        return reject(kStream, RejectReason::kNonFinite, what() + f + " is not finite");
      }
      if (t.safety_radius_m() < 0.0 || t.range_m() < 0.0) {
        return reject(kStream, RejectReason::kBadValue,
                      what() + "negative safety radius " + num(t.safety_radius_m()) + " or range " +
                          num(t.range_m()));
      }
      if (std::abs(t.x_m()) > b || std::abs(t.y_m()) > b || std::abs(t.z_m()) > b) {
        return reject(kStream, RejectReason::kPositionRange,
                      what() + "position beyond " + num(b) + " m");
      }
    }
    // Ticks go forward per agent (per radar incarnation): a frame repeating an agent's tick is
    // the radar renewing its liveliness while the swarm waits, or a duplicate.
    if (auto v = out_of_order(kStream, radar_ticks_, std::make_pair(a.agent_id(), m.incarnation()),
                              m.tick(), false, of)) {
      return *v;
    }
  }
  for (const msg::AgentTracksMsg& a : m.agents()) {
    radar_ticks_[std::make_pair(a.agent_id(), m.incarnation())] = m.tick();
  }
  return admit(kStream, 0, m.tick(), m, now, radar_tracks_);
}

// ---- GroupDecision ------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::GroupDecision& m, const GateTime& now) {
  constexpr Stream kStream = Stream::kGroupDecision;
  const std::string who =
      "leader " + std::to_string(m.leader_id()) + " (group " + std::to_string(m.group_id()) + ")";
  if (m.version() != msg::GROUP_DECISION_VERSION) {
    return reject(kStream, RejectReason::kVersion,
                  "group_decision from " + who + ": version " + std::to_string(m.version()) +
                      ", ours is " + std::to_string(msg::GROUP_DECISION_VERSION));
  }
  if (m.scenario_hash() != config_.scenario_hash) {
    return reject_hash(kStream, m.scenario_hash(), who);
  }
  if (m.group_id() == 0) {
    return reject(kStream, RejectReason::kBadValue, "group_decision from " + who + ": group id 0");
  }
  if (agent(m.leader_id()) == nullptr) {
    return reject(
        kStream, RejectReason::kUnknownAgent,
        "group_decision: leader " + std::to_string(m.leader_id()) + " is not in the scenario");
  }
  const std::vector<std::uint32_t>& members = m.members();
  if (members.empty() || members.size() > msg::GROUP_DECISION_MAX_MEMBERS ||
      !std::is_sorted(members.begin(), members.end()) ||
      std::adjacent_find(members.begin(), members.end()) != members.end() ||
      !std::binary_search(members.begin(), members.end(), m.leader_id())) {
    return reject(kStream, RejectReason::kBadMembers,
                  "group_decision from " + who + ": " + std::to_string(members.size()) +
                      " members, not a sorted set (≤ " +
                      std::to_string(msg::GROUP_DECISION_MAX_MEMBERS) + ") with the leader");
  }
  for (const std::uint32_t id : members) {
    if (agent(id) == nullptr) {
      return reject(kStream, RejectReason::kUnknownAgent,
                    "group_decision from " + who + ": member " + std::to_string(id) +
                        " is not in the scenario");
    }
  }
  if (m.mode() > static_cast<std::uint8_t>(guidance::GroupMode::kArrived) ||
      m.plane() > static_cast<std::uint8_t>(guidance::AvoidPlane::kVertical) || m.side() < -1 ||
      m.side() > 1) {
    return reject(kStream, RejectReason::kEnumRange,
                  "group_decision from " + who + ": mode " + std::to_string(m.mode()) + ", plane " +
                      std::to_string(m.plane()) + ", side " + std::to_string(m.side()));
  }
  if (!known_agent_or_none(m.commanding_id())) {
    return reject(kStream, RejectReason::kUnknownAgent,
                  "group_decision from " + who + ": commanding " +
                      std::to_string(m.commanding_id()) + " is not in the scenario");
  }
  if (m.obstacle_id() != guidance::kNoObstacle && !known_obstacle(m.obstacle_id())) {
    return reject(kStream, RejectReason::kUnknownObstacle,
                  "group_decision from " + who + ": obstacle " + std::to_string(m.obstacle_id()) +
                      " is not in the scenario");
  }
  // ω_lim may be +inf (no limit, GUIDANCE.md: vertical plane or no follower), never NaN.
  const std::array<Field, 4> fields{{{"t_s", m.t_s()},
                                     {"goal_x_m", m.goal_x_m()},
                                     {"goal_y_m", m.goal_y_m()},
                                     {"goal_z_m", m.goal_z_m()}}};
  if (const char* f = first_non_finite(fields)) {
    return reject(kStream, RejectReason::kNonFinite,
                  "group_decision from " + who + ": " + f + " is not finite");
  }
  if (std::isnan(m.omega_lim_radps())) {
    return reject(kStream, RejectReason::kNonFinite,
                  "group_decision from " + who + ": omega_lim_radps is NaN");
  }
  const double b = config_.position_bound_m;
  if (std::abs(m.goal_x_m()) > b || std::abs(m.goal_y_m()) > b || std::abs(m.goal_z_m()) > b) {
    return reject(kStream, RejectReason::kPositionRange,
                  "group_decision from " + who + ": goal beyond " + num(b) + " m");
  }
  const auto it = group_ticks_.find(m.group_id());
  if (it != group_ticks_.end() && m.tick() < it->second) {
    return reject(kStream, RejectReason::kTickBackwards,
                  "group_decision from " + who + ": tick " + std::to_string(m.tick()) +
                      " after tick " + std::to_string(it->second));
  }
  group_ticks_[m.group_id()] = m.tick();
  return admit(kStream, m.group_id(), m.tick(), m, now, group_decisions_);
}

// ---- Event --------------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::Event& m, const GateTime& now) {
  constexpr Stream kStream = Stream::kEvent;
  const std::string who = m.source().to_string();
  if (m.version() != msg::EVENT_VERSION) {
    return reject(kStream, RejectReason::kVersion,
                  "event from " + who + ": version " + std::to_string(m.version()) + ", ours is " +
                      std::to_string(msg::EVENT_VERSION));
  }
  if (m.scenario_hash() != config_.scenario_hash) {
    return reject_hash(kStream, m.scenario_hash(), who);
  }
  if (!std::isfinite(m.t_s()) || m.t_s() < 0.0) {
    return reject(kStream,
                  std::isfinite(m.t_s()) ? RejectReason::kBadValue : RejectReason::kNonFinite,
                  "event from " + who + ": t_s " + num(m.t_s()));
  }
  if (m.members().size() > msg::EVENT_MAX_MEMBERS) {
    return reject(kStream, RejectReason::kBadMembers,
                  "event from " + who + ": " + std::to_string(m.members().size()) + " members");
  }
  for (const std::uint32_t id : m.members()) {
    if (agent(id) == nullptr) {
      return reject(
          kStream, RejectReason::kUnknownAgent,
          "event from " + who + ": member " + std::to_string(id) + " is not in the scenario");
    }
  }
  if (!known_agent_or_none(m.agent_id()) || !known_agent_or_none(m.leader_id()) ||
      !known_agent_or_none(m.commanding_id())) {
    return reject(kStream, RejectReason::kUnknownAgent,
                  "event from " + who + ": agent " + std::to_string(m.agent_id()) + ", leader " +
                      std::to_string(m.leader_id()) + " or commanding " +
                      std::to_string(m.commanding_id()) + " is not in the scenario");
  }
  if (m.side() < -1 || m.side() > 1) {
    return reject(kStream, RejectReason::kEnumRange,
                  "event from " + who + ": side " + std::to_string(m.side()));
  }
  // omega_c / omega_lim may be NaN ("none"): the event log is informational, never guidance.
  return admit(kStream, 0, m.tick(), m, now, events_);
}

// ---- Control ------------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::Control& m, const GateTime& now) {
  constexpr Stream kStream = Stream::kControl;
  const std::string who = "launcher";
  if (m.version() != msg::CONTROL_VERSION) {
    return reject(kStream, RejectReason::kVersion,
                  "control from " + who + ": version " + std::to_string(m.version()) +
                      ", ours is " + std::to_string(msg::CONTROL_VERSION));
  }
  if (m.scenario_hash() != config_.scenario_hash) {
    return reject_hash(kStream, m.scenario_hash(), who);
  }
  if ((m.command() != msg::CONTROL_COMMAND_START && m.command() != msg::CONTROL_COMMAND_STOP) ||
      (m.mode() != msg::CONTROL_MODE_LOCKSTEP && m.mode() != msg::CONTROL_MODE_REALTIME)) {
    return reject(kStream, RejectReason::kEnumRange,
                  "control from " + who + ": command " + std::to_string(m.command()) + ", mode " +
                      std::to_string(m.mode()));
  }
  if (!std::isfinite(m.rate_hz()) || !std::isfinite(m.speedup())) {
    return reject(
        kStream, RejectReason::kNonFinite,
        "control from " + who + ": rate_hz " + num(m.rate_hz()) + ", speedup " + num(m.speedup()));
  }
  if (m.rate_hz() <= 0.0 || m.speedup() <= 0.0 || m.start_epoch_ns() < 0) {
    return reject(kStream, RejectReason::kBadValue,
                  "control from " + who + ": rate_hz " + num(m.rate_hz()) + ", speedup " +
                      num(m.speedup()) + ", start_epoch_ns " + std::to_string(m.start_epoch_ns()));
  }
  return admit(kStream, 0, 0, m, now, controls_);
}

}  // namespace skein::transport
