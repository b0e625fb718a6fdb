#include "skein/transport/receive_gate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "skein/transport/guid_identity.hpp"
#include "skein/transport/wire.hpp"

namespace skein::transport {

namespace {

static_assert(kRejectReasonCount <= msg::GATE_REJECT_REASONS);

constexpr double kHalfPi = guidance::kPi / 2.0;
constexpr double kAngleSlack = 1e-9;  // [rad]: ψ wrapped to (−π, π] may round a hair beyond π

constexpr std::size_t kMaxHeld = 64;        // states held per agent from one rejoin candidate
constexpr std::size_t kMaxCandidates = 8;   // participants that may ask to rejoin for one agent
constexpr std::size_t kMaxAhead = 65536;    // states held as ahead, all agents together
constexpr double kTimeRelTolerance = 1e-9;  // t_s against tick·dt, relative (at least 1 s)

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

const char* to_string(RejectReason r) {
  // In RejectReason order; kRejectReasonCount names, so none can be missing.
  static constexpr std::array<const char*, kRejectReasonCount> kNames{
      "version",        "scenario_hash", "unknown_agent",   "unknown_obstacle", "non_finite",
      "tick_backwards", "tick_repeated", "speed_range",     "angle_range",      "position_range",
      "enum_range",     "bad_members",   "too_many_tracks", "bad_value",        "foreign_writer",
      "tick_ahead",     "time_mismatch", "discontinuous",   "clock_ahead",      "not_coordinator"};
  static_assert(static_cast<std::size_t>(RejectReason::kNotCoordinator) + 1 == kRejectReasonCount);
  const auto i = static_cast<std::size_t>(r);
  return i < kNames.size() ? kNames[i] : "unknown";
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
  if (!(c.dt_s >= 0.0) || !std::isfinite(c.dt_s)) {
    problems.push_back("dt_s must be finite and >= 0 (0: unchecked), got " + num(c.dt_s));
  }
  if (!(c.position_bound_m > 0.0)) {  // +inf is allowed: no bound
    problems.push_back("position_bound_m must be > 0, got " + num(c.position_bound_m));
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

Verdict ReceiveGate::reject(TopicId s, RejectReason r, const std::string& message) {
  const std::uint64_t n = ++rejects_[static_cast<std::size_t>(r)];
  if (log_ && n <= config_.log_first) {
    log_(Rejection{r, s, message, n});
  }
  return Verdict{Verdict::Kind::kRejected, r};
}

template <class Msg, class Who>
std::optional<Verdict> ReceiveGate::check_origin(TopicId s, const Msg& m, std::uint32_t version,
                                                 const Who& who) {
  // Texts are made only for a rejection: this runs for every sample.
  const auto from = [&] { return std::string(short_name(s)) + " from " + who(); };
  if (m.version() != version) {
    return reject(s, RejectReason::kVersion,
                  from() + ": version " + std::to_string(m.version()) + ", ours is " +
                      std::to_string(version));
  }
  if (m.scenario_hash() != config_.scenario_hash) {
    return reject(s, RejectReason::kScenarioHash,
                  from() + ": scenario hash " + format_scenario_hash(m.scenario_hash()) +
                      " differs from ours " + format_scenario_hash(config_.scenario_hash) +
                      " (another scenario file, or other overrides)");
  }
  return std::nullopt;
}

template <class Prefix>
std::optional<Verdict> ReceiveGate::out_of_order(TopicId s, const TickLog& log,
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

template <class Msg, class Who>
std::optional<Verdict> ReceiveGate::check_reals(TopicId s, const Msg& m, double v_top,
                                                const Who& who) {
  const auto fields = real_fields<Msg>();
  for (const RealField<Msg>& f : fields) {  // non-finite first: it says the most
    const double v = f.get(m);
    if (f.check == RealCheck::kNotNaN ? std::isnan(v)
                                      : f.check != RealCheck::kAny && !std::isfinite(v)) {
      return reject(s, RejectReason::kNonFinite,
                    who() + ": " + std::string(f.name) + " is " + num(v));
    }
  }
  const double b = config_.position_bound_m;
  for (const RealField<Msg>& f : fields) {
    const double v = f.get(m);
    std::optional<std::pair<RejectReason, std::string>> bad;
    switch (f.check) {
      case RealCheck::kTime:
      case RealCheck::kNonNegative:
        if (v < 0.0) {
          bad = {{RejectReason::kBadValue, " < 0"}};
        }
        break;
      case RealCheck::kPosition:
        if (std::abs(v) > b) {
          bad = {{RejectReason::kPositionRange, " beyond " + num(b) + " m"}};
        }
        break;
      case RealCheck::kSpeed:
        if (v < 0.0 || v > v_top) {
          bad = {{RejectReason::kSpeedRange, " outside [0, " + num(v_top) + "] (2 v_max)"}};
        }
        break;
      case RealCheck::kFlightPath:
        if (std::abs(v) > kHalfPi) {
          bad = {{RejectReason::kAngleRange, " beyond ±π/2"}};
        }
        break;
      case RealCheck::kHeading:
        if (std::abs(v) > guidance::kPi + kAngleSlack) {
          bad = {{RejectReason::kAngleRange, " beyond ±π"}};
        }
        break;
      case RealCheck::kFinite:
      case RealCheck::kNotNaN:
      case RealCheck::kAny:
        break;
    }
    if (bad) {
      return reject(s, bad->first, who() + ": " + std::string(f.name) + " " + num(v) + bad->second);
    }
  }
  return std::nullopt;
}

template <class Msg>
Verdict ReceiveGate::admit(TopicId s, std::uint32_t sender, std::uint64_t tick, bool last,
                           const Msg& m, const GateTime& now, std::deque<Pending<Msg>>& queue) {
  double due = now.time_s;
  if (config_.link.enabled() && tick > 0 && !last) {
    const std::optional<double> delay = config_.link.draw(s, sender, tick);
    if (!delay) {
      ++dropped_[static_cast<std::size_t>(s)];
      return Verdict{Verdict::Kind::kDropped, RejectReason::kBadValue};
    }
    due += *delay;
  }
  queue.push_back(Pending<Msg>{m, due});
  ++accepted_[static_cast<std::size_t>(s)];
  return Verdict{};
}

template <class Msg>
void ReceiveGate::release_queue(const GateTime& now, std::deque<Pending<Msg>>& queue,
                                std::vector<Msg>& out, std::size_t& n) const {
  // Keep acceptance order among the due ones; the rest stay queued in their order.
  std::deque<Pending<Msg>> keep;
  for (Pending<Msg>& p : queue) {
    if (now.time_s >= p.due_s) {
      out.push_back(std::move(p.msg));
      ++n;
    } else {
      keep.push_back(std::move(p));
    }
  }
  queue.swap(keep);
}

std::size_t ReceiveGate::release(const GateTime& now, Released& out) {
  // States held as ahead that the receiver is now close enough to: through the checks again.
  if (!ahead_.empty()) {
    std::deque<std::pair<msg::AgentState, std::string>> held;
    held.swap(ahead_);
    for (auto& [m, writer] : held) {
      if (!now.tick || m.tick() <= *now.tick + config_.max_ticks_ahead) {
        accept(m, now, writer);
      } else {
        ahead_.emplace_back(std::move(m), std::move(writer));
      }
    }
  }
  std::size_t n = 0;
  release_queue(now, agent_states_, out.agent_states, n);
  release_queue(now, radar_tracks_, out.radar_tracks, n);
  release_queue(now, group_decisions_, out.group_decisions, n);
  release_queue(now, events_, out.events, n);
  return n;
}

std::size_t ReceiveGate::pending() const {
  return agent_states_.size() + radar_tracks_.size() + group_decisions_.size() + events_.size();
}

template <class From>
std::optional<Verdict> ReceiveGate::check_decision(TopicId s, const msg::GroupDecision& m,
                                                   const From& from) {
  if (m.group_id() == 0) {
    return reject(s, RejectReason::kBadValue, from() + ": group id 0");
  }
  if (agent(m.leader_id()) == nullptr) {
    return reject(s, RejectReason::kUnknownAgent,
                  from() + ": leader " + std::to_string(m.leader_id()) + " is not in the scenario");
  }
  const std::vector<std::uint32_t>& members = m.members();
  if (members.empty() || members.size() > msg::GROUP_DECISION_MAX_MEMBERS ||
      !std::is_sorted(members.begin(), members.end()) ||
      std::adjacent_find(members.begin(), members.end()) != members.end() ||
      !std::binary_search(members.begin(), members.end(), m.leader_id())) {
    return reject(s, RejectReason::kBadMembers,
                  from() + ": " + std::to_string(members.size()) +
                      " members, not a sorted set (≤ " +
                      std::to_string(msg::GROUP_DECISION_MAX_MEMBERS) + ") with the leader");
  }
  for (const std::uint32_t id : members) {
    if (agent(id) == nullptr) {
      return reject(s, RejectReason::kUnknownAgent,
                    from() + ": member " + std::to_string(id) + " is not in the scenario");
    }
  }
  if (m.mode() > static_cast<std::uint8_t>(guidance::GroupMode::kArrived) ||
      m.plane() > static_cast<std::uint8_t>(guidance::AvoidPlane::kVertical) || m.side() < -1 ||
      m.side() > 1) {
    return reject(s, RejectReason::kEnumRange,
                  from() + ": mode " + std::to_string(m.mode()) + ", plane " +
                      std::to_string(m.plane()) + ", side " + std::to_string(m.side()));
  }
  if (!known_agent_or_none(m.commanding_id())) {
    return reject(
        s, RejectReason::kUnknownAgent,
        from() + ": commanding " + std::to_string(m.commanding_id()) + " is not in the scenario");
  }
  if (m.obstacle_id() != guidance::kNoObstacle && !known_obstacle(m.obstacle_id())) {
    return reject(
        s, RejectReason::kUnknownObstacle,
        from() + ": obstacle " + std::to_string(m.obstacle_id()) + " is not in the scenario");
  }
  return check_reals(s, m, 0.0, from);
}

// ---- AgentState ---------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::AgentState& m, const GateTime& now,
                            std::string_view writer) {
  constexpr TopicId kTopic = TopicId::kAgentState;
  // Texts are made only for a rejection: this runs for every sample.
  const auto who = [&m] { return "agent_state from agent " + std::to_string(m.agent_id()); };
  if (auto v = check_origin(kTopic, m, msg::AGENT_STATE_VERSION,
                            [&m] { return "agent " + std::to_string(m.agent_id()); })) {
    return *v;
  }
  const guidance::AgentSpec* spec = agent(m.agent_id());
  if (spec == nullptr) {
    return reject(kTopic, RejectReason::kUnknownAgent,
                  "agent_state: agent id " + std::to_string(m.agent_id()) +
                      " is not one of the scenario's " + std::to_string(config_.agents.size()) +
                      " agents");
  }
  const auto at_tick = [&] { return who() + " tick " + std::to_string(m.tick()); };
  if (auto v = check_reals(kTopic, m, 2.0 * spec->limits.v_max, at_tick)) {
    return *v;
  }
  if (m.mode() > static_cast<std::uint8_t>(guidance::GroupMode::kArrived)) {
    return reject(kTopic, RejectReason::kEnumRange,
                  who() + ": mode " + std::to_string(m.mode()) + " is not 0, 1 or 2");
  }
  if (!known_agent_or_none(m.leader_id())) {
    return reject(kTopic, RejectReason::kUnknownAgent,
                  who() + ": leader " + std::to_string(m.leader_id()) + " is not in the scenario");
  }
  if (m.dg_obstacle_id() != guidance::kNoObstacle && !known_obstacle(m.dg_obstacle_id())) {
    return reject(
        kTopic, RejectReason::kUnknownObstacle,
        who() + ": obstacle " + std::to_string(m.dg_obstacle_id()) + " is not in the scenario");
  }
  if (!known_agent_or_none(m.rejoin_agent())) {
    return reject(
        kTopic, RejectReason::kUnknownAgent,
        who() + ": rejoin of agent " + std::to_string(m.rejoin_agent()) + ", not in the scenario");
  }
  for (const msg::GroupDecision& d : m.decisions()) {
    // The writer's decisions of the tick before (AgentState.idl), of the same scenario and wire
    // version.
    const auto of = [&] {
      return who() + " tick " + std::to_string(m.tick()) + ", its decision on group " +
             std::to_string(d.group_id());
    };
    if (d.tick() + 1 != m.tick() || d.version() != msg::GROUP_DECISION_VERSION ||
        d.scenario_hash() != m.scenario_hash() || d.publisher_id() != m.agent_id()) {
      return reject(kTopic, RejectReason::kBadValue,
                    of() + ": tick " + std::to_string(d.tick()) + ", version " +
                        std::to_string(d.version()) + ", publisher " +
                        std::to_string(d.publisher_id()) +
                        " (a sample carries its writer's decisions of the tick before)");
    }
    if (auto v = check_decision(kTopic, d, of)) {
      return *v;
    }
  }
  // Whose participant it is comes before the order of ticks: it depends on nothing received, and
  // a forgery that comes late is then still counted as what it is (foreign_writer), not as
  // tick_backwards, which would look like the agent's own writer going back.
  if (!writer.empty()) {
    const std::string_view participant = participant_of(writer);
    if (auto v = check_participant_id(kTopic, m.agent_id(), participant,
                                      [&] { return state_from(m, participant); })) {
      return *v;
    }
  }
  const auto key = std::make_pair(m.agent_id(), m.incarnation());
  // A rejoin request repeats its tick.
  if (auto v = out_of_order(kTopic, agent_ticks_, key, m.tick(), m.rejoin_request(), who)) {
    return *v;
  }
  // Only now, so that a rejected sample changes nothing (a forged tick would otherwise make the
  // real agent's next samples "backwards").
  if (!writer.empty()) {
    if (auto v = check_writer(m, participant_of(writer))) {
      return *v;
    }
  }
  if (config_.hold_ahead && now.tick && !m.rejoin_request() &&
      m.tick() > *now.tick + config_.max_ticks_ahead) {
    if (ahead_.size() >= kMaxAhead) {
      return reject(kTopic, RejectReason::kTickAhead,
                    at_tick() + ": this receiver is at tick " + std::to_string(*now.tick) +
                        ", and " + std::to_string(kMaxAhead) + " states ahead are held already");
    }
    ahead_.emplace_back(m, std::string(writer));
    return Verdict{Verdict::Kind::kAhead, RejectReason::kTickAhead};
  }
  if (auto v = check_physics(m, *spec, now)) {
    return *v;
  }
  return admit_state(m, now);
}

Verdict ReceiveGate::admit_state(const msg::AgentState& m, const GateTime& now) {
  agent_ticks_[std::make_pair(m.agent_id(), m.incarnation())] = m.tick();
  if (!m.rejoin_request()) {
    Fix& f = fixes_[m.agent_id()];
    if (m.tick() >= f.tick) {
      f = Fix{m.tick(), m.x_m(), m.y_m(), m.z_m()};
    }
  }
  return admit(TopicId::kAgentState, m.agent_id(), m.tick(), m.last_sample(), m, now,
               agent_states_);
}

std::string ReceiveGate::state_from(const msg::AgentState& m, std::string_view participant) {
  return "agent_state for agent " + std::to_string(m.agent_id()) + " tick " +
         std::to_string(m.tick()) + " from participant " + std::string(participant);
}

std::optional<Verdict> ReceiveGate::check_writer(const msg::AgentState& m,
                                                 std::string_view participant) {
  constexpr TopicId kTopic = TopicId::kAgentState;
  const std::uint32_t id = m.agent_id();
  const auto from = [&] { return state_from(m, participant); };
  if (const auto it = bound_.find(participant); it != bound_.end() && it->second != id) {
    return reject(kTopic, RejectReason::kForeignWriter,
                  from() + ", which speaks for agent " + std::to_string(it->second));
  }
  if (!radar_participant_.empty() && participant == radar_participant_) {
    return reject(kTopic, RejectReason::kForeignWriter, from() + ", the radar's");
  }
  Speaker& sp = speakers_[id];
  if (sp.current.empty()) {  // the first to speak for the agent
    sp.current = participant;
    bound_.emplace(sp.current, id);
    return std::nullopt;
  }
  if (sp.current == participant) {
    sp.open = false;  // its own writer again (a frozen agent resumed, a false loss)
    return std::nullopt;
  }
  const bool candidate =
      std::find(sp.candidates.begin(), sp.candidates.end(), participant) != sp.candidates.end();
  if (m.rejoin_request()) {  // a restarted agent asks: heard (the coordinator answers), not bound
    if (!candidate) {
      if (sp.candidates.size() >= kMaxCandidates) {
        return reject(kTopic, RejectReason::kForeignWriter,
                      from() + ": a rejoin request, and " + std::to_string(kMaxCandidates) +
                          " other participants asked already");
      }
      sp.candidates.emplace_back(participant);
      bound_.emplace(sp.candidates.back(), id);
    }
    return std::nullopt;
  }
  if (!candidate) {
    return reject(
        kTopic, RejectReason::kForeignWriter,
        from() + ", not the agent's (" + sp.current + "), and it did not ask to rejoin for it");
  }
  if (sp.open) {  // the agent's writer is gone and this participant asked: it is the agent now
    sp.current = participant;
    sp.open = false;
    sp.candidates.clear();
    sp.held.clear();
    return std::nullopt;
  }
  // Its states may come before this receiver saw the old writer's liveliness expire: held.
  if (sp.held_from != participant) {
    sp.held.clear();
    sp.held_from = participant;
  }
  if (sp.held.size() >= kMaxHeld) {
    sp.held.pop_front();
  }
  sp.held.push_back(m);
  return Verdict{Verdict::Kind::kHeld, RejectReason::kBadValue};
}

std::optional<Verdict> ReceiveGate::check_physics(const msg::AgentState& m,
                                                  const guidance::AgentSpec& spec,
                                                  const GateTime& now) {
  constexpr TopicId kTopic = TopicId::kAgentState;
  const auto who = [&m] {
    return "agent_state from agent " + std::to_string(m.agent_id()) + " tick " +
           std::to_string(m.tick());
  };
  if (!m.rejoin_request()) {  // a request repeats an old tick, or a restarted agent's first
    if (auto v = check_time(kTopic, m, now, who)) {
      return *v;
    }
  }
  if (now.realtime_ns && m.publish_time_ns() > *now.realtime_ns + kMaxClockAheadNs) {
    return reject(kTopic, RejectReason::kClockAhead,
                  who() + ": published " +
                      num(static_cast<double>(m.publish_time_ns() - *now.realtime_ns) / 1e9) +
                      " s ahead of this receiver's clock (at most " +
                      num(static_cast<double>(kMaxClockAheadNs) / 1e9) + " s)");
  }
  if (config_.dt_s > 0.0 && !m.rejoin_request()) {
    const auto it = fixes_.find(m.agent_id());
    if (it != fixes_.end() && m.tick() > it->second.tick) {
      const Fix& f = it->second;
      const double d = std::hypot(m.x_m() - f.x, m.y_m() - f.y, m.z_m() - f.z);
      const double reach =
          2.0 * spec.limits.v_max * static_cast<double>(m.tick() - f.tick) * config_.dt_s +
          kContinuitySlackM;
      if (d > reach) {
        return reject(kTopic, RejectReason::kDiscontinuous,
                      who() + ": " + num(d) + " m from its state of tick " +
                          std::to_string(f.tick) + ", it can have flown at most " + num(reach) +
                          " m (2 v_max dt per tick + " + num(kContinuitySlackM) + " m)");
      }
    }
  }
  return std::nullopt;
}

template <class Msg, class Who>
std::optional<Verdict> ReceiveGate::check_time(TopicId s, const Msg& m, const GateTime& now,
                                               const Who& who) {
  if (now.tick && m.tick() > *now.tick + config_.max_ticks_ahead) {
    return reject(s, RejectReason::kTickAhead,
                  who() + ": this receiver is at tick " + std::to_string(*now.tick) +
                      ", and a peer can be at most " + std::to_string(config_.max_ticks_ahead) +
                      " ahead");
  }
  if (config_.dt_s > 0.0) {
    const double expected = static_cast<double>(m.tick()) * config_.dt_s;
    if (std::abs(m.t_s() - expected) > kTimeRelTolerance * std::max(1.0, expected)) {
      return reject(s, RejectReason::kTimeMismatch,
                    who() + ": t_s " + num(m.t_s()) + ", tick·dt is " + num(expected));
    }
  }
  return std::nullopt;
}

template <class From>
std::optional<Verdict> ReceiveGate::check_participant_id(TopicId s,
                                                         std::optional<std::uint32_t> agent,
                                                         std::string_view participant,
                                                         const From& from) {
  // Built only for a rejection: this runs for every sample.
  const auto whose = [&] {
    return agent ? "agent " + std::to_string(*agent) : std::string("the radar");
  };
  if (!config_.agent_identity.empty() || config_.radar_identity) {
    const GateConfig::IdentityBits* expected = nullptr;
    if (agent) {
      const auto it = config_.agent_identity.find(*agent);
      expected = it == config_.agent_identity.end() ? nullptr : &it->second;
    } else if (config_.radar_identity) {
      expected = &*config_.radar_identity;
    }
    if (expected != nullptr && identity_matches(participant, *expected)) {
      return std::nullopt;
    }
    return reject(s, RejectReason::kForeignWriter,
                  from() + ": participant " + std::string(participant) +
                      " is not authenticated as " + whose());
  }
  const std::optional<std::uint32_t> expected =
      agent ? (config_.agent_participant_id
                   ? std::optional<std::uint32_t>(config_.agent_participant_id(*agent))
                   : std::nullopt)
            : config_.radar_participant_id;
  if (!expected) {
    return std::nullopt;
  }
  const std::optional<std::uint32_t> got = participant_id_of(participant);
  if (got == expected) {
    return std::nullopt;
  }
  return reject(s, RejectReason::kForeignWriter,
                from() + ": participant id " + (got ? std::to_string(*got) : std::string("?")) +
                    ", the port plan's for " + whose() + " is " + std::to_string(*expected));
}

std::optional<std::uint32_t> ReceiveGate::agent_of(std::string_view writer) const {
  const std::optional<PrefixBytes> prefix = prefix_bytes_of(writer);
  if (!prefix) {
    return std::nullopt;
  }
  if (!config_.agent_identity.empty()) {
    for (const auto& [id, bits] : config_.agent_identity) {
      if (identity_matches(*prefix, bits)) {
        return id;
      }
    }
    return std::nullopt;
  }
  if (!config_.agent_participant_id) {
    return std::nullopt;
  }
  const std::uint32_t participant = participant_id_of(*prefix);
  for (const guidance::AgentSpec& a : config_.agents) {
    if (config_.agent_participant_id(a.id) == participant) {
      return a.id;
    }
  }
  return std::nullopt;
}

std::size_t ReceiveGate::on_writer_lost(std::string_view writer, const GateTime& now) {
  const auto b = bound_.find(participant_of(writer));
  if (b == bound_.end()) {
    return 0;
  }
  Speaker& sp = speakers_[b->second];
  if (sp.current != b->first) {
    return 0;  // a candidate's, or a dead predecessor's
  }
  sp.open = true;
  if (sp.held.empty()) {
    return 0;
  }
  sp.current = sp.held_from;
  sp.open = false;
  sp.candidates.clear();
  const std::string from = sp.held_from;
  std::deque<msg::AgentState> held;
  held.swap(sp.held);
  // Through every check again, now from the agent's participant (as release() does with the
  // states held as ahead).
  std::size_t n = 0;
  for (const msg::AgentState& m : held) {
    n += accept(m, now, from).accepted() ? std::size_t{1} : std::size_t{0};
  }
  return n;
}

// ---- RadarTrack ---------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::RadarTrack& m, const GateTime& now,
                            std::string_view writer) {
  constexpr TopicId kTopic = TopicId::kRadarTrack;
  const auto who = [&m] { return "radar (frame of tick " + std::to_string(m.tick()) + ")"; };
  const auto from = [&] { return "radar_track from " + who(); };
  if (auto v = check_origin(kTopic, m, msg::RADAR_TRACK_VERSION, who)) {
    return *v;
  }
  if (auto v = check_reals(kTopic, m, 0.0, from)) {
    return *v;
  }
  if (m.agents().size() > msg::RADAR_TRACK_MAX_AGENTS) {
    return reject(kTopic, RejectReason::kTooManyTracks,
                  from() + ": " + std::to_string(m.agents().size()) + " agents, at most " +
                      std::to_string(msg::RADAR_TRACK_MAX_AGENTS));
  }
  // The whole frame is refused if any part of it is bad: a radar that sends one bad track
  // cannot be trusted with the others of the same frame.
  const auto& agents = m.agents();
  for (auto a_it = agents.begin(); a_it != agents.end(); ++a_it) {
    const msg::AgentTracksMsg& a = *a_it;
    const auto of = [&] { return from() + ", agent " + std::to_string(a.agent_id()); };
    if (agent(a.agent_id()) == nullptr) {
      return reject(kTopic, RejectReason::kUnknownAgent, of() + ": not in the scenario");
    }
    // At most 64 entries: a scan of the earlier ones, no allocation per frame.
    if (std::any_of(agents.begin(), a_it,
                    [&a](const msg::AgentTracksMsg& e) { return e.agent_id() == a.agent_id(); })) {
      return reject(kTopic, RejectReason::kBadValue, of() + ": twice in one frame");
    }
    if (a.tracks().size() > msg::RADAR_TRACK_MAX_TRACKS) {
      return reject(kTopic, RejectReason::kTooManyTracks,
                    of() + ": " + std::to_string(a.tracks().size()) + " tracks, at most " +
                        std::to_string(msg::RADAR_TRACK_MAX_TRACKS));
    }
    for (const msg::ObstacleTrackMsg& t : a.tracks()) {
      const auto what = [&] { return of() + ", obstacle " + std::to_string(t.obstacle_id()); };
      if (!known_obstacle(t.obstacle_id())) {
        return reject(kTopic, RejectReason::kUnknownObstacle, what() + ": not in the scenario");
      }
      if (auto v = check_reals(kTopic, t, 0.0, what)) {
        return *v;
      }
    }
    // Ticks go forward per agent (per radar incarnation): a frame repeating an agent's tick is
    // the radar renewing its liveliness while the swarm waits, or a duplicate.
    if (auto v = out_of_order(kTopic, radar_ticks_, std::make_pair(a.agent_id(), m.incarnation()),
                              m.tick(), false, of)) {
      return *v;
    }
  }
  if (auto v = check_time(kTopic, m, now, from)) {
    return *v;
  }
  if (!writer.empty()) {
    const std::string_view p = participant_of(writer);
    if (auto v = check_participant_id(kTopic, std::nullopt, p, from)) {
      return *v;
    }
    if (const auto it = bound_.find(p); it != bound_.end()) {
      return reject(kTopic, RejectReason::kForeignWriter,
                    from() + ": from the participant of agent " + std::to_string(it->second));
    }
    if (radar_participant_.empty()) {
      radar_participant_ = p;  // the first to send tracks is the radar
    } else if (p != radar_participant_) {
      return reject(kTopic, RejectReason::kForeignWriter,
                    from() + ": from participant " + std::string(p) + ", not the radar's (" +
                        radar_participant_ + ")");
    }
  }
  for (const msg::AgentTracksMsg& a : m.agents()) {
    radar_ticks_[std::make_pair(a.agent_id(), m.incarnation())] = m.tick();
  }
  return admit(kTopic, 0, m.tick(), false, m, now, radar_tracks_);
}

// ---- GroupDecision ------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::GroupDecision& m, const GateTime& now,
                            std::string_view writer) {
  constexpr TopicId kTopic = TopicId::kGroupDecision;
  const std::string who = "agent " + std::to_string(m.publisher_id()) + " (group " +
                          std::to_string(m.group_id()) + ", leader " +
                          std::to_string(m.leader_id()) + ")";
  const auto from = [&] { return "group_decision from " + who; };
  if (auto v = check_origin(kTopic, m, msg::GROUP_DECISION_VERSION, [&] { return who; })) {
    return *v;
  }
  if (auto v = check_decision(kTopic, m, from)) {
    return *v;
  }
  if (agent(m.publisher_id()) == nullptr) {
    return reject(kTopic, RejectReason::kUnknownAgent,
                  from() + ": the publisher is not in the scenario");
  }
  // Whose participant it is first, as for agent states.
  if (!writer.empty()) {
    if (auto v = check_participant_id(kTopic, m.publisher_id(), participant_of(writer), from)) {
      return *v;
    }
  }
  // Ticks go forward per group and publisher: the leader that split a group and the other
  // half's own leader both publish that half.
  const auto key = std::make_pair(m.group_id(), std::uint64_t{m.publisher_id()});
  if (auto v = out_of_order(kTopic, group_ticks_, key, m.tick(), /*repeat_ok=*/true, from)) {
    return *v;
  }
  if (auto v = check_time(kTopic, m, now, from)) {
    return *v;
  }
  if (!writer.empty()) {
    const auto it = bound_.find(participant_of(writer));
    if (it == bound_.end() || it->second != m.publisher_id()) {
      return reject(
          kTopic, RejectReason::kForeignWriter,
          from() + ": from participant " + std::string(participant_of(writer)) +
              (it == bound_.end() ? std::string(", which speaks for no agent")
                                  : ", which speaks for agent " + std::to_string(it->second)));
    }
  }
  group_ticks_[key] = m.tick();
  // The link model draws a decision's fate per publisher (as for the decisions a state carries).
  return admit(kTopic, m.publisher_id(), m.tick(), false, m, now, group_decisions_);
}

// ---- Event --------------------------------------------------------------------------------------

Verdict ReceiveGate::accept(const msg::Event& m, const GateTime& now, std::string_view writer) {
  constexpr TopicId kTopic = TopicId::kEvent;
  const std::string who = m.source().to_string();
  const auto from = [&] { return "event from " + who; };
  if (auto v = check_origin(kTopic, m, msg::EVENT_VERSION, [&] { return who; })) {
    return *v;
  }
  if (auto v = check_reals(kTopic, m, 0.0, from)) {
    return *v;
  }
  if (m.members().size() > msg::EVENT_MAX_MEMBERS) {
    return reject(kTopic, RejectReason::kBadMembers,
                  from() + ": " + std::to_string(m.members().size()) + " members");
  }
  for (const std::uint32_t id : m.members()) {
    if (agent(id) == nullptr) {
      return reject(kTopic, RejectReason::kUnknownAgent,
                    from() + ": member " + std::to_string(id) + " is not in the scenario");
    }
  }
  if (!known_agent_or_none(m.agent_id()) || !known_agent_or_none(m.leader_id()) ||
      !known_agent_or_none(m.commanding_id())) {
    return reject(kTopic, RejectReason::kUnknownAgent,
                  from() + ": agent " + std::to_string(m.agent_id()) + ", leader " +
                      std::to_string(m.leader_id()) + " or commanding " +
                      std::to_string(m.commanding_id()) + " is not in the scenario");
  }
  if (m.side() < -1 || m.side() > 1) {
    return reject(kTopic, RejectReason::kEnumRange, from() + ": side " + std::to_string(m.side()));
  }
  if (!writer.empty()) {
    const auto it = bound_.find(participant_of(writer));
    if (it == bound_.end() || who != "agent " + std::to_string(it->second)) {
      return reject(
          kTopic, RejectReason::kForeignWriter,
          from() + ": from participant " + std::string(participant_of(writer)) +
              (it == bound_.end() ? std::string(", which speaks for no agent")
                                  : ", which speaks for agent " + std::to_string(it->second)));
    }
  }
  return admit(kTopic, 0, m.tick(), false, m, now, events_);
}

}  // namespace skein::transport
