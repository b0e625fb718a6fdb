#include "skein/app/role.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <stdexcept>

#include "skein/security/pki.hpp"

namespace skein::app {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::uint64_t random_incarnation() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32U) ^ rd() ^
         static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

namespace {

bool named_in_test_rebuild(const std::string& who) {
  const char* v = std::getenv("SKEIN_TEST_REBUILD");  // NOLINT(concurrency-mt-unsafe): at setup
  if (v == nullptr) {
    return false;
  }
  const std::string list = std::string(",") + v + ",";
  return list.find("," + who + ",") != std::string::npos;
}

}  // namespace

StuckDiscovery::Setup StuckDiscovery::setup_of(const CommonOptions& o, const scenario::Scenario& s,
                                               bool secure) {
  return Setup{.secure = secure,
               .multicast = unicast_discovery_ids(o, s, "agent") == 0 && !o.discovery.server,
               .participants = s.agents.size() + 3};
}

StuckDiscovery::StuckDiscovery(const Setup& setup, const std::string& who, int rebuilds)
    : natural_(setup.multicast),
      secure_(setup.secure),
      forced_(may_rebuild(setup) && rebuilds == 0 && named_in_test_rebuild(who)),
      rebuilds_(rebuilds),
      stuck_s_(grace_s(setup)) {}

double StuckDiscovery::grace_s(const Setup& setup) {
  return kStuckS +
         kStuckPerParticipantS * static_cast<double>(setup.participants > kStuckParticipants
                                                         ? setup.participants - kStuckParticipants
                                                         : 0);
}

bool StuckDiscovery::stuck(const std::string& progress, bool complete, Clock::time_point now) {
  if (forced_) {
    progress_ = progress + " (forced by SKEIN_TEST_REBUILD)";
    return complete || now - built_ > std::chrono::seconds(1);
  }
  if (complete) {
    return false;
  }
  if (progress != progress_) {
    progress_ = progress;
    since_ = now;
    return false;
  }
  return natural_ && rebuilds_ < kMaxRebuilds &&
         std::chrono::duration<double>(now - since_).count() > stuck_s_;
}

std::string StuckDiscovery::why() const {
  return "rebuilding its participant (" + std::to_string(rebuilds_ + 1) + " of " +
         std::to_string(kMaxRebuilds) + "): " + (secure_ ? "secure " : "") +
         "discovery stuck for " + number_text(stuck_s_) + " s at " + progress_;
}

LoadedScenario load(const CommonOptions& o) {
  LoadedScenario ls;
  std::vector<std::string> sets = o.sets;
  if (o.rate_hz > 0.0) {
    char dt[64];
    std::snprintf(dt, sizeof dt, "time.dt_s=%.17g", 1.0 / o.rate_hz);
    sets.emplace_back(dt);
  }
  if (!(o.speedup > 0.0) || !std::isfinite(o.speedup)) {
    throw std::invalid_argument("--speedup must be a positive number");
  }
  // Checked before anything starts: a zero or negative wait would end every run at once.
  for (const auto& [flag, v] : {std::pair{"--startup-timeout", o.startup_timeout_s},
                                std::pair{"--stall-timeout", o.stall_timeout_s}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      char text[128];
      std::snprintf(text, sizeof text, "%s %g: must be a positive number of seconds", flag, v);
      throw std::invalid_argument(text);
    }
  }
  ls.s = scenario::load_scenario(o.scenario_path, sets);
  ls.hash_text = scenario::scenario_hash(ls.s);
  const std::optional<std::uint64_t> h = transport::parse_scenario_hash(ls.hash_text);
  if (!h) {
    throw std::runtime_error("cannot parse scenario hash " + ls.hash_text);
  }
  ls.hash = *h;
  return ls;
}

std::string participant_profile(const CommonOptions& o) {
  return std::string(
      o.loopback ? (o.shm ? transport::kLoopbackShmProfile : transport::kLoopbackProfile)
                 : (o.shm ? transport::kParticipantShmProfile : transport::kParticipantProfile));
}

std::optional<int> swarm_participant_id(const std::string& role, std::uint32_t id) {
  if (role == "supervisor") {
    return 0;
  }
  if (role == "radar") {
    return 1;
  }
  if (role == "agent") {
    return 1 + static_cast<int>(id);
  }
  return std::nullopt;
}

std::optional<double> per_tick_heartbeat_s(const CommonOptions& o, std::size_t agents) {
  if (o.heartbeat_s) {
    return o.heartbeat_s;
  }
  if (o.mode == TimeMode::kRealtime) {
    return kRealtimeHeartbeatS;
  }
  if (agents <= kLockstepHeartbeatAgents) {
    return std::nullopt;  // the profiles' kLockstepHeartbeatS
  }
  return std::min(kLockstepHeartbeatMaxS, kLockstepHeartbeatS * static_cast<double>(agents) /
                                              static_cast<double>(kLockstepHeartbeatAgents));
}

void check_secure_options(const CommonOptions& o) {
  if (!o.secure_dir.empty() && o.discovery.server) {
    throw std::invalid_argument(
        "--secure with --discovery server: not supported yet (the server would need an "
        "identity of its own; docs/security.md#what-is-not-there-yet)");
  }
}

void check_static_options(const CommonOptions& o, bool hosts) {
  if (o.discovery.static_edp && (!o.loopback || !o.secure_dir.empty() || o.shm || hosts)) {
    throw std::invalid_argument(
        "--discovery static works with --loopback only, and without --secure, --shm or --hosts "
        "(docs/distributed.md#static-endpoint-discovery)");
  }
}

std::string identity_of(const CommonOptions& o, const std::string& role, std::uint32_t id) {
  if (!o.identity.empty()) {
    return o.identity;
  }
  if (role == "agent") {
    return security::agent_identity(id);
  }
  if (role == "radar" || role == "supervisor") {
    return role;
  }
  if (role == "launcher") {
    return std::string(security::kWatcher);
  }
  throw std::invalid_argument("--secure: a " + role +
                              " has no identity of its own: name one with --identity");
}

int watcher_participant_id(const scenario::Scenario& s) {
  int top = *swarm_participant_id("radar", 0);
  for (const guidance::AgentId a : agent_ids(s)) {
    top = std::max(top, *swarm_participant_id("agent", a));
  }
  return top + 1;
}

int unicast_discovery_ids(const CommonOptions& o, const scenario::Scenario& s,
                          const std::string& role) {
  if (!o.loopback || o.discovery.server ||
      (o.secure_dir.empty() && role != "inject" && !o.discovery.static_edp)) {
    return 0;
  }
  return watcher_participant_id(s) + 1 + kAutomaticIdHeadroom;
}

std::vector<transport::StaticEndpoint> static_endpoints(const std::string& role) {
  using transport::TopicId;
  // Writers true, readers false. The readers are Inbox's (Inbox::Topics of each role).
  if (role == "agent") {
    return {{TopicId::kAgentState, true},    {TopicId::kEvent, true},
            {TopicId::kGroupDecision, true}, {TopicId::kAgentState, false},
            {TopicId::kRadarTrack, false},   {TopicId::kGroupDecision, false}};
  }
  if (role == "radar") {
    return {{TopicId::kRadarTrack, true}, {TopicId::kAgentState, false}};
  }
  if (role == "supervisor") {
    return {{TopicId::kAgentState, false},
            {TopicId::kRadarTrack, false},
            {TopicId::kGroupDecision, false},
            {TopicId::kEvent, false}};
  }
  if (role == "launcher") {  // the watcher (FaultInjector)
    return {{TopicId::kAgentState, false}, {TopicId::kEvent, false}};
  }
  throw std::invalid_argument("--discovery static: a " + role +
                              " is not part of a swarm's static endpoint discovery file");
}

std::string swarm_static_xml(const CommonOptions& o, const LoadedScenario& ls, bool watcher) {
  std::vector<transport::StaticParticipant> ps;
  const auto add = [&ps](const std::string& role, std::uint32_t id, int participant_id) {
    ps.push_back({.role = role,
                  .id = id,
                  .participant_id = participant_id,
                  .endpoints = static_endpoints(role)});
  };
  add("supervisor", 0, *swarm_participant_id("supervisor", 0));
  add("radar", 0, *swarm_participant_id("radar", 0));
  for (const guidance::AgentSpec& a : ls.s.agents) {
    add("agent", a.id, *swarm_participant_id("agent", a.id));
  }
  if (watcher) {
    add("launcher", 0, watcher_participant_id(ls.s));
  }
  transport::StaticEdpOptions so;
  so.domain_id = o.domain_id;
  so.profile = participant_profile(o);
  so.liveliness_lease_s = ls.s.faults.lease_s;
  return transport::static_edp_xml(ps, so);
}

namespace {

transport::ParticipantOptions participant_options(const CommonOptions& o, const std::string& role,
                                                  std::uint32_t id) {
  transport::ParticipantOptions po;
  po.peers = process_peers();
  po.domain_id = o.domain_id;
  po.profile = participant_profile(o);
  po.role = role;
  po.id = id;
  po.participant_id = swarm_participant_id(role, id);
  if (o.discovery.static_edp) {
    if (o.discovery.static_file.empty()) {
      throw std::invalid_argument("--discovery static: a " + role +
                                  " needs the file, static=FILE (only skein run writes one "
                                  "itself)");
    }
    check_static_options(o);
    po.static_edp_file = o.discovery.static_file;
  }
  if (o.discovery.server) {
    if (o.discovery.address.empty()) {
      throw std::invalid_argument(
          "--discovery server: a " + role +
          " needs the server's address, server=IP:PORT (only skein run starts a Discovery "
          "Server itself)");
    }
    po.discovery_server = transport::parse_server_address(o.discovery.address);
  }
  if (!o.secure_dir.empty()) {
    check_secure_options(o);
    const security::Files f = security::files_of(o.secure_dir, identity_of(o, role, id));
    security::verify(f);  // refused here, said clearly, before Fast DDS refuses it in its log
    po.security_properties = security::dds_properties(f);
  }
  return po;
}

}  // namespace

const std::shared_ptr<transport::PeerDirectory>& process_peers() {
  static const std::shared_ptr<transport::PeerDirectory> peers =
      std::make_shared<transport::PeerDirectory>();
  return peers;
}

namespace {

// What this process knows of an agent's participants (PeerDirectory, each participant's GUID
// prefix mapped to its agent by the gate: the port plan's id, or the authenticated identity).
struct Seen {
  bool there = false;                                               // one is there now
  std::optional<transport::PeerDirectory::Clock::time_point> gone;  // when the last one went
};
std::map<guidance::AgentId, Seen> seen_agents(const transport::Participant& part, const Inbox& in) {
  std::map<guidance::AgentId, Seen> out;
  for (const transport::PeerDirectory::Entry& e : part.peers().entries()) {
    const std::optional<std::uint32_t> a = in.agent_of(e.guid);
    if (!a) {
      continue;
    }
    Seen& s = out[*a];
    if (!e.gone) {
      s.there = true;
    } else if (!s.gone || *e.gone > *s.gone) {
      s.gone = e.gone;
    }
  }
  return out;
}

}  // namespace

bool all_gone(const transport::Participant& part, const Inbox& in,
              const std::vector<guidance::AgentId>& agents, double gone_s) {
  const std::map<guidance::AgentId, Seen> seen = seen_agents(part, in);
  return !agents.empty() && std::all_of(agents.begin(), agents.end(), [&](guidance::AgentId id) {
    const auto it = seen.find(id);
    return it != seen.end() && !it->second.there && it->second.gone &&
           seconds_since(*it->second.gone) >= gone_s;
  });
}

double gone_s(const StuckDiscovery::Setup& setup) {
  return std::max(kGoneS, StuckDiscovery::grace_s(setup));
}

bool GoneLook::due(bool rebuild_due, bool settled, Clock::time_point now) {
  if (rebuild_first_ && (rebuild_due || !settled)) {
    return false;
  }
  if (last_ && std::chrono::duration<double>(now - *last_).count() < kEveryS) {
    return false;
  }
  last_ = now;
  return true;
}

std::optional<std::vector<guidance::AgentId>> missing_on_both_sides(
    const ReaderSeats& seats, const std::vector<std::string>& matched_readers, const Inbox& in) {
  std::optional<std::vector<guidance::AgentId>> readers = seats.empty_agent_seats(matched_readers);
  if (!readers || readers->empty() ||
      in.agents_unmatched() != std::set<guidance::AgentId>(readers->begin(), readers->end())) {
    return std::nullopt;
  }
  return readers;
}

bool may_give_up_at_start(const CommonOptions& o, const scenario::Scenario& s, bool restarted) {
  return o.mode == TimeMode::kLockstep && (!s.network.enabled || restarted);
}

std::string id_list(const std::vector<guidance::AgentId>& ids) {
  std::string out;
  for (guidance::AgentId id : ids) {
    out += (out.empty() ? "" : ",") + std::to_string(id);
  }
  return out;
}

std::string gone_reason(double gone_s) {
  return "their participants are gone (left, or their leases expired, " + number_text(gone_s) +
         " s ago or more)";
}

std::string participants_of(const transport::Participant& part, const Inbox& in,
                            const std::set<guidance::AgentId>& agents) {
  const std::map<guidance::AgentId, Seen> seen = seen_agents(part, in);
  std::string out;
  for (guidance::AgentId id : agents) {
    const auto it = seen.find(id);
    const std::string what =
        it == seen.end() ? std::string("never discovered")
        : it->second.there
            ? std::string("there")
            : "gone " + number_text(std::round(seconds_since(*it->second.gone) * 10) / 10) +
                  " s ago";
    out += (out.empty() ? "agent " + std::to_string(id) + "'s participant: "
                        : "; agent " + std::to_string(id) + "'s: ") +
           what;
  }
  return out;
}

transport::Participant make_participant(const CommonOptions& o, const LoadedScenario& ls,
                                        const std::string& role, std::uint32_t id) {
  transport::ParticipantOptions po = participant_options(o, role, id);
  if (role == "launcher") {
    po.participant_id = watcher_participant_id(ls.s);
  }
  po.liveliness_lease_s = ls.s.faults.lease_s;
  po.unicast_discovery_ids = unicast_discovery_ids(o, ls.s, role);
  if (o.link_layer == LinkLayer::kDds && role == "agent") {
    po.datagram_draw = dds_link(ls.s, id, o.mode == TimeMode::kRealtime ? o.speedup : 1.0);
  }
  return transport::Participant(po);
}

transport::Participant make_participant(const CommonOptions& o, const std::string& role,
                                        std::uint32_t id) {
  return transport::Participant(participant_options(o, role, id));
}

transport::GateConfig gate_config(const LoadedScenario& ls, transport::LinkEmulation link,
                                  bool secure) {
  transport::GateConfig c;
  c.link = std::move(link);
  c.scenario_hash = ls.hash;
  c.agents = ls.s.agents;
  c.dt_s = ls.s.dt;
  // Every role of a swarm runs on the port plan's ids: the gate checks them.
  c.agent_participant_id = [](std::uint32_t agent) {
    return static_cast<std::uint32_t>(*swarm_participant_id("agent", agent));
  };
  c.radar_participant_id = static_cast<std::uint32_t>(*swarm_participant_id("radar", 0));
  if (secure) {  // the authenticated identities instead (the participant ids are hashed away)
    for (const guidance::AgentSpec& a : ls.s.agents) {
      c.agent_identity[a.id] = security::guid_prefix_bits(security::agent_identity(a.id));
    }
    c.radar_identity = security::guid_prefix_bits(security::kRadar);
  }
  for (const guidance::Obstacle& ob : ls.s.obstacles) {
    c.obstacles.push_back(ob.id);
  }
  return c;
}

namespace {

// The link model's fate of (stream, sender, tick) at this receiver, before the content: nullopt
// when lost, else the delay on the wall clock at `speedup` x (the model's delays are simulated
// seconds). One model per receiver, shared by the copies of the function.
std::function<std::optional<double>(scenario::Stream, std::uint32_t, std::uint64_t)> wall_fate(
    const scenario::Scenario& s, guidance::AgentId receiver, double speedup) {
  auto model = std::make_shared<scenario::LinkModel>(s.network);
  return [model, receiver, speedup](scenario::Stream st, std::uint32_t sender,
                                    std::uint64_t tick) -> std::optional<double> {
    const scenario::Fate f = model->fate_before_content(st, sender, receiver, tick);
    return f.lost ? std::nullopt : std::optional<double>(f.delay_s / speedup);
  };
}

}  // namespace

transport::LinkEmulation realtime_link(const scenario::Scenario& s, guidance::AgentId receiver,
                                       double speedup) {
  if (!s.network.enabled) {
    return {};
  }
  static_assert(static_cast<std::size_t>(transport::TopicId::kAgentState) ==
                    static_cast<std::size_t>(scenario::Stream::kAgentState) &&
                static_cast<std::size_t>(transport::TopicId::kRadarTrack) ==
                    static_cast<std::size_t>(scenario::Stream::kRadarTrack) &&
                static_cast<std::size_t>(transport::TopicId::kGroupDecision) ==
                    static_cast<std::size_t>(scenario::Stream::kGroupDecision) &&
                static_cast<std::size_t>(transport::TopicId::kEvent) ==
                    static_cast<std::size_t>(scenario::Stream::kEvent));
  return {[d = wall_fate(s, receiver, speedup)](transport::TopicId t, std::uint32_t sender,
                                                std::uint64_t tick) {
    return d(static_cast<scenario::Stream>(t), sender, tick);
  }};
}

transport::DatagramDraw dds_link(const scenario::Scenario& s, guidance::AgentId receiver,
                                 double speedup) {
  if (!s.network.enabled) {
    return {};
  }
  return [d = wall_fate(s, receiver, speedup)](std::uint32_t sender, std::uint64_t n) {
    return d(scenario::Stream::kAgentState, sender, n);
  };
}

scenario::Scenario core_scenario(const CommonOptions& o, const LoadedScenario& ls) {
  scenario::Scenario s = ls.s;
  if (o.link_layer != LinkLayer::kApp && s.network.enabled) {
    const bool realtime = o.mode == TimeMode::kRealtime;
    s.network = scenario::NetworkConfig{};
    s.network.enabled = realtime;
  }
  return s;
}

std::vector<guidance::AgentId> agent_ids(const scenario::Scenario& s) {
  std::vector<guidance::AgentId> ids;
  for (const guidance::AgentSpec& a : s.agents) {
    ids.push_back(a.id);
  }
  return ids;
}

ReaderSeats::ReaderSeats(const scenario::Scenario& s, bool secure, Of of) {
  const auto seat = [&](std::string name, const std::string& role, std::uint32_t id,
                        std::string_view identity) {
    Seat st{std::move(name),
            role == "agent" ? id : guidance::kNoAgent,
            static_cast<std::uint32_t>(*swarm_participant_id(role, id)),
            {}};
    if (secure) {
      st.identity = security::guid_prefix_bits(identity);
    }
    seats_.push_back(std::move(st));
  };
  if (of.agents) {
    for (const guidance::AgentSpec& a : s.agents) {
      seat("agent " + std::to_string(a.id), "agent", a.id, security::agent_identity(a.id));
    }
  }
  if (of.radar) {
    seat("radar", "radar", 0, security::kRadar);
  }
  if (of.supervisor) {
    seat("supervisor", "supervisor", 0, security::kSupervisor);
  }
}

bool ReaderSeats::takes(const Seat& seat, const transport::PrefixBytes& reader) const {
  return seat.identity ? transport::identity_matches(reader, *seat.identity)
                       : transport::participant_id_of(reader) == seat.participant_id;
}

std::vector<const ReaderSeats::Seat*> ReaderSeats::empty_seats(
    const std::vector<std::string>& readers) const {
  std::vector<transport::PrefixBytes> prefixes;  // each GUID parsed once, not once per seat
  prefixes.reserve(readers.size());
  for (const std::string& r : readers) {
    if (const std::optional<transport::PrefixBytes> b = transport::prefix_bytes_of(r)) {
      prefixes.push_back(*b);
    }
  }
  std::vector<const Seat*> out;
  for (const Seat& seat : seats_) {
    if (std::none_of(prefixes.begin(), prefixes.end(),
                     [&](const transport::PrefixBytes& b) { return takes(seat, b); })) {
      out.push_back(&seat);
    }
  }
  return out;
}

std::vector<std::string> ReaderSeats::empty(const std::vector<std::string>& readers) const {
  std::vector<std::string> out;
  for (const Seat* seat : empty_seats(readers)) {
    out.push_back(seat->name);
  }
  return out;
}

std::optional<std::vector<guidance::AgentId>> ReaderSeats::empty_agent_seats(
    const std::vector<std::string>& readers) const {
  std::vector<guidance::AgentId> out;
  for (const Seat* seat : empty_seats(readers)) {
    if (seat->agent == guidance::kNoAgent) {
      return std::nullopt;
    }
    out.push_back(seat->agent);
  }
  return out;
}

std::string ReaderSeats::describe(const std::vector<std::string>& readers,
                                  const std::string& what) const {
  const std::vector<std::string> left = empty(readers);
  std::string text = std::to_string(seats_.size() - left.size()) + " of " +
                     std::to_string(seats_.size()) + " " + what + " matched";
  if (!left.empty() && left.size() <= 3) {
    text += " (not yet the ";
    for (std::size_t i = 0; i < left.size(); ++i) {
      text += (i == 0 ? "" : i + 1 == left.size() ? " and the " : ", the ") + left[i] + "'s";
    }
    text += ")";
  }
  return text;
}

transport::RejectLog reject_logger(const std::string& who) {
  return [who](const transport::Rejection& r) {
    if (r.reason == transport::RejectReason::kTickRepeated) {
      return;  // a waiting process writes its last sample again to stay alive: expected, counted
    }
    std::fprintf(stderr, "%s: rejected %s (%s, %llu so far): %s\n", who.c_str(),
                 std::string(transport::short_name(r.topic)).c_str(),
                 transport::to_string(r.reason), static_cast<unsigned long long>(r.count),
                 r.message.c_str());
  };
}

void ReaderTally::count(const transport::ReaderEvent& e) {
  switch (e.kind) {
    case transport::ReaderEventKind::kWriterMatched:
    case transport::ReaderEventKind::kWriterUnmatched:
      writers_matched = e.count;
      break;
    case transport::ReaderEventKind::kSampleLost:
      samples_lost = e.count;
      break;
    case transport::ReaderEventKind::kSampleRejected:
      samples_rejected = e.count;
      break;
    case transport::ReaderEventKind::kIncompatibleQos:
      incompatible_qos = e.count;
      break;
    default:
      break;
  }
}

std::string ReaderTally::describe() const {
  return std::to_string(writers_matched) + " writers matched, " + std::to_string(samples_lost) +
         " samples lost, " + std::to_string(samples_rejected) + " rejected, " +
         std::to_string(incompatible_qos) + " with incompatible QoS";
}

namespace {

// Drains r, if the role reads it, into buf (emptied first).
template <class Msg>
void drain(std::optional<transport::Reader<Msg>>& r, std::vector<transport::Sample<Msg>>& buf) {
  buf.clear();
  if (r) {
    r->drain(buf);
  }
}

// Hands every sample of buf to the gate; returns how many.
template <class Msg>
std::size_t accept_all(const std::vector<transport::Sample<Msg>>& buf, transport::ReceiveGate& gate,
                       const transport::GateTime& now) {
  for (const transport::Sample<Msg>& s : buf) {
    gate.accept(s.msg, now, s.writer_guid);
  }
  return buf.size();
}

}  // namespace

Inbox::Inbox(const transport::Participant& part, const LoadedScenario& ls, const std::string& who,
             Topics topics, transport::LinkEmulation link)
    : ids_(agent_ids(ls.s)),
      hash_(ls.hash),
      wake_(std::make_shared<transport::WakeSignal>()),
      states_(part.make_reader<msg::AgentState>(
          {.max_instances = ls.s.agents.size() + kUnknownInstanceHeadroom, .wake = wake_})),
      gate_(gate_config(ls, std::move(link), part.secure()), reject_logger(who)),
      watch_(ids_),
      lease_ns_(static_cast<std::int64_t>(ls.s.faults.lease_s * 1e9)) {
  if (topics.tracks) {
    tracks_.emplace(part.make_reader<msg::RadarTrack>({.wake = wake_}));
  }
  if (topics.decisions) {
    decisions_.emplace(
        part.make_reader<msg::GroupDecision>({.max_instances = kGroupInstances, .wake = wake_}));
  }
  if (topics.events) {
    events_.emplace(part.make_reader<msg::Event>({.wake = wake_}));
  }
  // The readers exist from now on: a first pump long after this (a discovery, an agent waiting
  // for its tick 0 to be acknowledged) comes after a gap in this process's reads, and the
  // expiries queued meanwhile are suspected, not declared (PeerWatch::note_read). Without this,
  // a 48-agent start declared hundreds of peers lost on the first pump of agents that had
  // waited seconds for acknowledgements, while those peers were waiting for them at tick 1.
  watch_.note_read(realtime_ns(), lease_ns_);
}

void Inbox::suspect_unheard(const std::string& writer, std::int64_t now_ns) {
  const std::optional<std::uint32_t> a = gate_.agent_of(writer);
  if (!a) {
    return;
  }
  // Another state writer of its participant still matched (a rebuilt participant's, matched
  // before the first one's going away was reported): the agent is there.
  for (const std::string& w : states_.matched_writers()) {
    if (w != writer && gate_.agent_of(w) == a) {
      return;
    }
  }
  watch_.on_unheard_writer_lost(*a, now_ns, start_grace_ns_);
}

std::set<guidance::AgentId> Inbox::agents_unmatched() const {
  std::set<guidance::AgentId> left(ids_.begin(), ids_.end());
  for (const std::string& w : states_.matched_writers()) {
    if (const std::optional<std::uint32_t> a = gate_.agent_of(w)) {
      left.erase(*a);
    }
  }
  return left;
}

std::map<guidance::AgentId, std::uint64_t> Inbox::newest_waiting_ticks() const {
  std::map<guidance::AgentId, std::uint64_t> newest;
  std::map<std::string, std::optional<std::uint32_t>> owners;  // each writer's GUID parsed once
  states_.look([&](const transport::MailboxView<msg::AgentState>& v) {
    for (const transport::Sample<msg::AgentState>& s : v.samples) {
      auto owner = owners.find(s.writer_guid);
      if (owner == owners.end()) {
        owner = owners.emplace(s.writer_guid, gate_.agent_of(s.writer_guid)).first;
      }
      if (s.msg.scenario_hash() != hash_ || owner->second != s.msg.agent_id()) {
        continue;
      }
      std::uint64_t& t = newest[s.msg.agent_id()];
      t = std::max(t, s.msg.tick());
    }
  });
  return newest;
}

void Inbox::give_up_on(const std::vector<guidance::AgentId>& ids) {
  const std::int64_t now_ns = realtime_ns();
  for (guidance::AgentId id : ids) {
    watch_.give_up(id, now_ns);
  }
}

const Inbox::Pumped& Inbox::pump(bool self_late, std::optional<std::uint64_t> tick) {
  Pumped& p = pumped_;
  p.heard.clear();
  p.ahead.clear();
  p.losses.clear();
  p.radar_changed = false;
  p.released.clear();
  // Everything is taken first and the readers' liveliness events last, and the time of this
  // read (which says whether this process was late: PeerWatch::note_read) after all of it. A
  // process frozen in the middle of a pump (SIGSTOP) otherwise took the expiries decided when
  // it resumed with a time from before the freeze, as if it had been on time, and declared its
  // peers lost.
  state_samples_.clear();
  states_.drain(state_samples_);
  drain(tracks_, track_samples_);
  drain(decisions_, decision_samples_);
  drain(events_, event_samples_);
  reader_events_.clear();
  states_.drain_events(reader_events_);
  track_events_.clear();
  if (tracks_) {
    tracks_->drain_events(track_events_);
  }
  const std::int64_t now_ns = realtime_ns();
  const transport::GateTime now{seconds_since(t_start_), tick, now_ns};
  const bool late = watch_.note_read(now_ns, lease_ns_) || self_late;
  for (const transport::Sample<msg::AgentState>& s : state_samples_) {
    // A rejoin request does not make its writer the agent's current one: a restarted agent's
    // dead predecessor must still be declared lost (its expiry is the loss) before it rejoins.
    const transport::Verdict v = gate_.accept(s.msg, now, s.writer_guid);
    if (v.accepted() && !s.msg.rejoin_request()) {
      watch_.on_sample(s.msg.agent_id(), s.writer_guid, s.msg.tick(), s.msg.publish_time_ns(),
                       s.msg.last_sample(), s.msg.deadline_missed());
      p.heard.emplace_back(s.msg.agent_id(), s.msg.tick());
      continue;
    }
    // Not taken now (held as ahead, a repeated tick while the peer waits at the barrier), but if
    // it came from the writer this agent is followed by, that writer is alive. Fast DDS does not
    // always say so after an expiry (an expiry and no "alive" after it: 1 of 6 runs of
    // InboxDdsTest's freeze test with another DDS test beside it), and a peer whose states are
    // all ahead would otherwise never be heard again. Another writer's sample (a forger's, a
    // restarted agent's) clears nothing (PeerWatch::on_writer_alive).
    watch_.on_writer_alive(s.msg.agent_id(), s.writer_guid);
    if (lost_on_rejoin_request_ && v.accepted() && s.msg.rejoin_request()) {
      if (const std::optional<membership::Loss> l =
              watch_.on_rejoin_request(s.msg.agent_id(), s.writer_guid, now_ns)) {
        p.losses.push_back(*l);
      }
    }
    if (v.kind == transport::Verdict::Kind::kAhead ||
        (v.kind == transport::Verdict::Kind::kRejected &&
         v.reason == transport::RejectReason::kTickAhead)) {
      p.ahead.emplace_back(s.msg.agent_id(), s.msg.tick());
    }
  }
  bool track_taken = false;
  for (const transport::Sample<msg::RadarTrack>& s : track_samples_) {
    track_taken = gate_.accept(s.msg, now, s.writer_guid).accepted() || track_taken;
  }
  p.received = state_samples_.size() + accept_all(decision_samples_, gate_, now) +
               accept_all(event_samples_, gate_, now);
  // In the order the leases decided them: an expiry, then (a sample came after it) alive again.
  for (const transport::ReaderEvent& e : reader_events_) {
    tally_.count(e);
    if (e.kind == transport::ReaderEventKind::kWriterLost) {
      // A participant that asked to rejoin for the agent may speak for it now (its held states
      // are admitted, and released below).
      gate_.on_writer_lost(e.writer_guid, now);
      if (const std::optional<membership::Loss> l = watch_.on_writer_lost(
              e.key, e.writer_guid, now_ns, late, lease_ns_, start_grace_ns_)) {
        p.losses.push_back(*l);
      }
      suspect_unheard(e.writer_guid, now_ns);
    } else if (e.kind == transport::ReaderEventKind::kWriterUnmatched) {
      suspect_unheard(e.writer_guid, now_ns);
    } else if (e.kind == transport::ReaderEventKind::kWriterMatched) {
      if (const std::optional<std::uint32_t> a = gate_.agent_of(e.writer_guid)) {
        watch_.on_unheard_writer_matched(*a);
      }
    } else if (e.kind == transport::ReaderEventKind::kWriterAlive) {
      watch_.on_writer_alive(e.key, e.writer_guid);
    }
  }
  for (const membership::Loss& l : watch_.expire_suspects(now_ns, lease_ns_)) {
    p.losses.push_back(l);
  }
  if (tracks_) {
    const bool was_live = radar_.live();
    if (track_taken) {  // a frame the gate took is the radar's: alive, as for a peer above
      radar_.on_alive();
    }
    for (const transport::ReaderEvent& e : track_events_) {
      if (e.kind == transport::ReaderEventKind::kWriterLost) {
        radar_.on_lost(now_ns, late);
      } else if (e.kind == transport::ReaderEventKind::kWriterAlive) {
        radar_.on_alive();
      }
    }
    radar_.expire(now_ns, lease_ns_);
    p.radar_changed = radar_.live() != was_live;
  }
  gate_.release(now, p.released);
  return p;
}

}  // namespace skein::app
