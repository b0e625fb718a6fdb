// The skeleton every Skein process is built on (agent, radar, supervisor): the scenario it flies,
// its DDS participant, and its one receive path. Thin wiring only: the decisions live in the
// DDS-free *_core libraries of the roles.
//
//   Inbox      the readers of a role, one wake signal, the receive gate (every sample passes it
//              before anything else sees it) and who of the swarm is alive (PeerWatch; the radar's
//              liveliness). pump() is the drain → gate → liveness step of every loop.
//   LiveWriter a writer that renews its liveliness while its role waits (keep_alive()).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "skein/app/options.hpp"
#include "skein/membership/peer_state.hpp"
#include "skein/membership/peer_watch.hpp"
#include "skein/scenario/network.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/transport/participant.hpp"
#include "skein/transport/receive_gate.hpp"
#include "skein/transport/static_edp.hpp"
#include "skein/transport/wire.hpp"

namespace skein::app {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0);
std::int64_t realtime_ns();  // CLOCK_REALTIME [ns]: the common clock of the swarm
std::uint64_t random_incarnation();
std::string number_text(double x);  // shortest text of a number ("0.5", "2")

// The resolved scenario, its hash as text and as the number on the wire.
struct LoadedScenario {
  scenario::Scenario s;
  std::string hash_text;
  std::uint64_t hash = 0;
};
// Throws std::invalid_argument for bad options, scenario::ScenarioError for a bad scenario.
LoadedScenario load(const CommonOptions& o);

// The participant profile the options ask for (--loopback, --shm).
std::string participant_profile(const CommonOptions& o);
// The swarm's port plan (docs/distributed.md#port-plan): the RTPS participant id of a role's
// process, supervisor 0, radar 1, agent k 1 + k, so that no process of a swarm walks the ports
// (Fast DDS walks at most 100 ports: 110 processes with automatic ids never discovered each
// other). Other roles (the launcher, skein inject, skein rtt): nullopt, Fast DDS's automatic id.
std::optional<int> swarm_participant_id(const std::string& role, std::uint32_t id);
// The heartbeat period of the writers that write every tick (agent_state, radar_track) in this
// time mode, for a swarm of `agents`. Every heartbeat is answered by every reader, so the control
// traffic is writers x readers / period (docs/distributed.md#heartbeats-per-time-mode).
// Lockstep: the profiles' 100 ms up to kLockstepHeartbeatAgents agents, since a barrier waits for
// a lost sample's repair; beyond, 100 ms for every kLockstepHeartbeatAgents agents, up to
// kLockstepHeartbeatMaxS (48 agents: 0.3 s), where a tick takes longer than that anyway and the
// heartbeats and their ACKNACKs held the swarm to half its pace. Real time kRealtimeHeartbeatS.
// --heartbeat-s overrides both.
inline constexpr double kRealtimeHeartbeatS = 0.25;
inline constexpr double kLockstepHeartbeatS = 0.1;  // the profiles' (skein_profiles.xml)
inline constexpr std::size_t kLockstepHeartbeatAgents = 16;
inline constexpr double kLockstepHeartbeatMaxS = 1.0;
std::optional<double> per_tick_heartbeat_s(const CommonOptions& o, std::size_t agents);
// The participant of a role: its swarm_participant_id, the profile the options ask for, with the
// scenario's lease on every endpoint with liveliness (without a scenario: the profiles' lease).
transport::Participant make_participant(const CommonOptions& o, const LoadedScenario& ls,
                                        const std::string& role, std::uint32_t id);
transport::Participant make_participant(const CommonOptions& o, const std::string& role,
                                        std::uint32_t id);
// The participants this process's role participants discovered, and those gone since
// (transport::PeerDirectory): one per process, kept across the rebuilds of StuckDiscovery, so
// that a rebuilt participant still knows who went before it was built.
const std::shared_ptr<transport::PeerDirectory>& process_peers();
// How long an agent's participant must have been gone before a discovery stops waiting for that
// agent (all_gone): two participant leases, so that an agent rebuilding its participant, whose
// new one is rediscovered within about a second, is not taken for a dead one; in a large swarm
// the stuck grace, where that is longer (gone_s).
inline constexpr double kGoneS = 8.0;
// Whether a role may stop waiting at its start for agents the swarm will not see again
// (an agent's flown_on_without and gone_without, the radar's and the supervisor's gone rule):
// lockstep only (real time has no rejoin), and with a link model only for a restarted agent
// (there "left behind" is no tick gap, and only a restarted agent asks to rejoin without it).
bool may_give_up_at_start(const CommonOptions& o, const scenario::Scenario& s, bool restarted);
// "3,5": agent ids for a log line.
std::string id_list(const std::vector<guidance::AgentId>& ids);
// Why a discovery gave up on agents all_gone found, gone_s as given to it: "their participants
// are gone (left, or their leases expired, 8 s ago or more)".
std::string gone_reason(double gone_s);
// The participant id of the launcher's watcher (role "launcher", with a scenario): the one
// above the swarm's, so that it takes no port of the plan. It is made before the swarm starts,
// and with Fast DDS's automatic id (0 in every process) it held the supervisor's ports, which
// moved every process after it to the next one's.
int watcher_participant_id(const scenario::Scenario& s);
// With --secure and --loopback, discovery by unicast only (transport::ParticipantOptions::
// unicast_discovery_ids): the swarm's participant ids (port plan), the watcher's, and
// kAutomaticIdHeadroom more for participants with automatic ids (skein inject), which take the
// first free discovery port. `skein inject` (role "inject") announces itself that way with
// --loopback even without --secure, as a rogue participant that knows the ports would, so that
// a swarm that discovers by unicast still hears it. Otherwise 0, the profile's discovery.
inline constexpr int kAutomaticIdHeadroom = 8;
int unicast_discovery_ids(const CommonOptions& o, const scenario::Scenario& s,
                          const std::string& role);
// --discovery static: the endpoints each role of a swarm makes ("supervisor", "radar", "agent",
// "launcher": the watcher), as the STATIC endpoint discovery file describes them. A participant
// refuses to make an endpoint the file does not describe (ParticipantCore), so a role whose
// endpoints change without this list fails at its start, naming the endpoint.
std::vector<transport::StaticEndpoint> static_endpoints(const std::string& role);
// The file of a swarm: supervisor, radar, every agent, and the watcher when `watcher` (a fault
// plan), each with its port-plan participant id and the scenario's liveliness lease.
std::string swarm_static_xml(const CommonOptions& o, const LoadedScenario& ls, bool watcher);
// secure: the participants are authenticated (--secure): the gate checks their identities instead
// of the port plan's participant ids.
transport::GateConfig gate_config(const LoadedScenario& ls, transport::LinkEmulation link = {},
                                  bool secure = false);
// Throws std::invalid_argument for what --secure cannot be combined with (--discovery server).
void check_secure_options(const CommonOptions& o);
// --discovery static needs --loopback and neither --secure, --shm nor (`skein run`'s) --hosts,
// whose hosts leave loopback; else std::invalid_argument saying so.
void check_static_options(const CommonOptions& o, bool hosts = false);
// The PKI identity a role's process speaks as with --secure: o.identity, else agent-<id>,
// radar, supervisor, or watcher for the launcher; std::invalid_argument for other roles.
std::string identity_of(const CommonOptions& o, const std::string& role, std::uint32_t id);
// The real-time link emulation of a receiver: the scenario's link model (its network: section)
// on the receive path; off without one. Its delays are simulated seconds, so at `speedup` x they
// are x times shorter on the wall clock: the flight sees the delay every engine sees. Range-
// dependent loss needs the receiver's position: AgentCore applies it.
transport::LinkEmulation realtime_link(const scenario::Scenario& s, guidance::AgentId receiver,
                                       double speedup);
// --link-layer dds: the link model on the datagrams an agent's participant receives
// (transport/datagram_shim.hpp), with the agent_state stream's link for every datagram (DDS's
// own traffic has no stream), `sender` the remote locator's key and the tick the n-th datagram
// from it; delays x times shorter at `speedup` x. Range-dependent loss and per-pair overrides
// need agent ids, which a datagram does not carry: they do not apply. Off without a link model.
transport::DatagramDraw dds_link(const scenario::Scenario& s, guidance::AgentId receiver,
                                 double speedup);
// The scenario an agent's AgentCore flies: the scenario itself, or with --link-layer dds or
// kernel the same without the link's impairments in the agent (lockstep: no link model at all, so
// the run equals `skein sim` without one; real time: a link without impairments, so that dead
// reckoning of late states stays on).
scenario::Scenario core_scenario(const CommonOptions& o, const LoadedScenario& ls);
std::vector<guidance::AgentId> agent_ids(const scenario::Scenario& s);

// The readers of the swarm a writer must have matched before it writes what none of them may
// miss (an agent's tick 0 or its rejoin request, the radar's first frame): one per participant,
// each known by its GUID (the port plan's participant id; with DDS Security the identity's 47
// prefix bits, as the receive gate knows them). A count of matched readers was not enough: any
// other reader on the domain (the launcher's fault watcher, a monitor) took the place of a
// missing one. An agent restarted by a fault plan then counted "7 of 7 state readers" without
// the supervisor's, went on, and the supervisor, matched a moment later, never saw its rejoin
// request and stalled (CI, 2026-12-24).
class ReaderSeats {
 public:
  struct Of {
    bool agents = true;  // every agent of the scenario
    bool radar = true;
    bool supervisor = true;
  };
  ReaderSeats(const scenario::Scenario& s, bool secure, Of of);
  std::size_t size() const { return seats_.size(); }
  // The seats ("agent 3", "radar", "supervisor") that none of these reader GUIDs
  // (Writer::matched_readers) takes, in the scenario's order.
  std::vector<std::string> empty(const std::vector<std::string>& readers) const;
  // Of those, the agents' seats; nullopt when a seat that is not an agent's is empty too.
  std::optional<std::vector<guidance::AgentId>> empty_agent_seats(
      const std::vector<std::string>& readers) const;
  // "6 of 7 state readers matched", and the empty seats after it when there are 3 or fewer
  // ("… matched (not yet the supervisor's)").
  std::string describe(const std::vector<std::string>& readers, const std::string& what) const;

 private:
  struct Seat {
    std::string name;
    guidance::AgentId agent = guidance::kNoAgent;  // an agent's seat: its id
    std::uint32_t participant_id = 0;
    std::optional<transport::IdentityBits> identity;  // secure: instead of the participant id
  };
  bool takes(const Seat& seat, const transport::PrefixBytes& reader) const;
  std::vector<const Seat*> empty_seats(const std::vector<std::string>& readers) const;
  std::vector<Seat> seats_;
};

// A start that does not move. Fast DDS 2.9.1 now and then leaves an endpoint pair unmatched
// for good, and the swarm waits at tick 0:
//  - with DDS Security and discovery by multicast (between hosts, in containers), the pair's key
//    exchange never completes (docs/known-problems.md#secure-discovery-stalls);
//  - without security too: one side of a match is missing and stays so. Seen in a fresh clone's
//    `./skein demo` beside the test suite: agent 2's state writer never matched agent 1's reader
//    in 20 s, while agent 1's reader had matched that writer and every other pair was complete;
//    and at 104 probes, one writer missed one reader for 400 s. The discovery heartbeat (1 s)
//    repaired neither (docs/known-problems.md#one-sided-matches).
// A new participant is discovered by everybody again, and every peer's discovery writers send
// it their whole history. A role that has published nothing yet asks StuckDiscovery, while it
// waits for its matches, whether to rebuild its participant: yes when the participant discovers
// by multicast, its match counts (`progress`) have not changed for stuck_s(), and fewer than
// kMaxRebuilds rebuilds were made. Discovery by unicast (--secure --loopback:
// unicast_discovery_ids) does not race, and never rebuilds on its own: the handshakes of a
// large swarm can hold the counts still for seconds (16 agents: "1 of 16" after 3 s), and a
// rebuild there only adds handshakes (27 rebuilds, and the start failed). Nor does a client of
// a Discovery Server, whose server would have to forget it first.
// Test hook: a process named in SKEIN_TEST_REBUILD (a comma-separated list of "agent 3",
// "radar", "supervisor", "watcher") rebuilds its first participant once its matches are
// complete, or 1 s after it was built if they are not (tests/process/rebuild.sh,
// tests/unit/app/secure_start_test.cpp); with --secure, or with multicast discovery.
class StuckDiscovery {
 public:
  // The grace: kStuckS up to kStuckParticipants participants, kStuckPerParticipantS more for
  // each one beyond (every one is a handshake more for everybody).
  static constexpr double kStuckS = 3.0;
  static constexpr std::size_t kStuckParticipants = 8;
  static constexpr double kStuckPerParticipantS = 0.5;
  static constexpr int kMaxRebuilds = 3;
  struct Setup {
    bool secure = false;
    bool multicast = false;        // discovery by multicast (else by unicast or a server)
    std::size_t participants = 0;  // the swarm's: agents, radar, supervisor, watcher
  };
  // The setup of a role of the swarm of scenario s with these options.
  static Setup setup_of(const CommonOptions& o, const scenario::Scenario& s, bool secure);
  // rebuilds: how many this process made already.
  StuckDiscovery(const Setup& setup, const std::string& who, int rebuilds);
  // How long match counts that do not move are taken for progress (the grace above).
  static double grace_s(const Setup& setup);
  // Whether a role of a swarm with this setup can rebuild its participant at the start (by
  // itself, or forced by the test hook): then its peers must see its new endpoints matched
  // before they count it as there.
  static bool may_rebuild(const Setup& setup) { return setup.secure || setup.multicast; }
  // Call with the current match counts, and whether they are all there, while waiting.
  bool stuck(const std::string& progress, bool complete, Clock::time_point now = Clock::now());
  double stuck_s() const { return stuck_s_; }
  // How long the progress last passed to stuck() has stood (since this object was built, if it
  // never changed).
  double unchanged_s(Clock::time_point now = Clock::now()) const {
    return std::chrono::duration<double>(now - since_).count();
  }
  // "rebuilding its participant (1 of 3): discovery stuck for 3 s at <progress>" ("secure
  // discovery" with --secure)
  std::string why() const;

 private:
  bool natural_;  // may rebuild when stuck
  bool secure_;
  bool forced_;
  int rebuilds_;
  double stuck_s_;
  std::string progress_;
  Clock::time_point built_ = Clock::now();
  Clock::time_point since_ = built_;
};
// What a role's run() returns to ask its caller for a new process object, participant and all
// (never an exit status: those are >= 0).
inline constexpr int kRebuildParticipant = -1;
// Runs a role's process object, Process(o, rebuilds, started), until its run() returns an exit
// status: each kRebuildParticipant drops the object, participant and all, and builds the next.
template <class Process, class Options>
int run_with_rebuilds(const Options& o) {
  const Clock::time_point started = Clock::now();
  for (int rebuilds = 0;; ++rebuilds) {
    Process p(o, rebuilds, started);
    if (const int rc = p.run(); rc != kRebuildParticipant) {
      return rc;
    }
  }
}

// Keyed readers keep this many instances beyond the swarm, so that samples with unknown agent
// ids reach the receive gate (and are rejected and counted there) instead of being dropped
// silently by DDS resource limits.
inline constexpr std::size_t kUnknownInstanceHeadroom = 8;

// GroupDecision instances a writer or reader keeps (group ids over a run, splits included).
inline constexpr std::size_t kGroupInstances = 1024;  // 4 × the largest swarm

// Logs a rejected sample on stderr: "<role>: rejected <topic> (<reason>, n so far): message".
transport::RejectLog reject_logger(const std::string& who);

// What the agent_state reader reported beside its samples, counted (for diagnosing a stall).
struct ReaderTally {
  int writers_matched = 0;  // current count, from the last match event
  int samples_lost = 0;     // total, from the last kSampleLost
  int samples_rejected = 0;
  int incompatible_qos = 0;
  void count(const transport::ReaderEvent& e);
  std::string describe() const;  // "5 writers matched, 0 samples lost, 0 rejected, 0 bad QoS"
};

// Writes m, retrying while the writer's history is full of samples a slow reliable reader
// (typically the supervisor) has not acknowledged yet: lockstep samples must never be lost, so a
// slow reader slows the writer down instead. Such a wait is backpressure, not an error: it is
// said only when it lasted timeout_s and the write was given up (false). Other failures are
// reported by the writer at once, and retried just the same.
template <class Msg>
bool write_reliably(transport::Writer<Msg>& w, const Msg& m, double timeout_s) {
  const auto start = Clock::now();
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  for (;;) {
    const auto outcome = w.try_write(m);
    if (outcome == transport::Writer<Msg>::Outcome::kWritten) {
      return true;
    }
    if (Clock::now() > deadline) {
      w.report("write on " + w.topic_name() + " given up after " +
               number_text(seconds_since(start)) + " s: " +
               (outcome == transport::Writer<Msg>::Outcome::kTimedOut
                    ? "a reliable reader acknowledged nothing meanwhile (the history stayed full)"
                    : "it kept failing"));
      return false;
    }
  }
}

// A writer whose role renews its liveliness while it waits: MANUAL_BY_TOPIC liveliness is
// renewed by every write, and a lockstep swarm waiting for a lost peer writes nothing for up to
// a lease. DataWriter::assert_liveliness() alone did not renew it across processes here (peers
// waiting for a killed agent were declared lost with it in 3 of 15 runs), so keep_alive() writes
// the last sample again: a duplicate every reader ignores (same sender, same tick).
template <class Msg>
class LiveWriter {
 public:
  LiveWriter(transport::Writer<Msg> w, double lease_s) : w_(std::move(w)), lease_s_(lease_s) {}
  // write_reliably, remembered for keep_alive().
  bool write(const Msg& m, double timeout_s) {
    last_ = m;
    last_write_ = Clock::now();
    return write_reliably(w_, m, timeout_s);
  }
  // Writes the last sample again when a quarter of the lease passed since the last write.
  void keep_alive() {
    if (last_ && Clock::now() - last_write_ > std::chrono::duration<double>(lease_s_ / 4.0)) {
      rewrite();
    }
  }
  // (Once: a history still full after max_blocking_time is a slow reader, and the next
  // keep_alive() tries again; other failures are reported by the writer.)
  void rewrite() {
    if (last_) {
      w_.try_write(*last_);
      last_write_ = Clock::now();
    }
  }
  std::optional<Msg>& last() { return last_; }
  transport::Writer<Msg>& writer() { return w_; }
  const transport::Writer<Msg>& writer() const { return w_; }

 private:
  transport::Writer<Msg> w_;
  double lease_s_;
  std::optional<Msg> last_;
  Clock::time_point last_write_ = Clock::now();
};

// The start grace of every role's Inbox: half its stall timeout, so that a peer that really died
// at tick 0 is still declared lost, and the swarm flies on without it, before anyone gives up
// waiting at the barrier.
inline double start_grace_s(const CommonOptions& o) { return o.stall_timeout_s / 2.0; }

class Inbox {
 public:
  struct Topics {
    bool tracks = false;     // skein/radar_track (and the radar's liveliness)
    bool decisions = false;  // skein/group_decision
    bool events = false;     // skein/event
  };
  Inbox(const transport::Participant& part, const LoadedScenario& ls, const std::string& who,
        Topics topics, transport::LinkEmulation link = {});

  // What one pump() brought.
  struct Pumped {
    transport::Released released;  // validated samples that are due, per topic
    // Accepted agent states that are not rejoin requests, in arrival order (id, tick).
    std::vector<std::pair<guidance::AgentId, std::uint64_t>> heard;
    // States of bound writers too far ahead of this receiver's tick, held or rejected (id,
    // tick): a swarm that moved on without this agent (RejoinTracker), or one agent that lies.
    std::vector<std::pair<guidance::AgentId, std::uint64_t>> ahead;
    // Agents whose state writer went silent for a lease (or went away before it was heard).
    std::vector<membership::Loss> losses;
    bool radar_changed = false;  // radar_live() changed
    // Samples drained, valid or not, of every topic but radar_track (the radar writes its last
    // frame again while it waits: that is no sign of the swarm's progress).
    std::size_t received = 0;
  };
  // Drains every reader through the gate; feeds the PeerWatch with the accepted states and the
  // readers' liveliness events (self_late: this process's last step was late, so an expired
  // lease is only suspected; a suspect still silent a lease later is lost; the same after this
  // process did not pump for half a lease: PeerWatch::note_read). The result is valid until the
  // next call.
  // tick: this receiver's tick, where it has one (transport::GateTime::tick).
  const Pumped& pump(bool self_late = false, std::optional<std::uint64_t> tick = std::nullopt);
  // A rejection the role found (transport::ReceiveGate::count_reject).
  void count_reject(transport::TopicId s, transport::RejectReason r, const std::string& message) {
    gate_.count_reject(s, r, message);
  }
  void set_ahead_policy(std::uint64_t max_ticks, bool hold) {
    gate_.set_ahead_policy(max_ticks, hold);
  }
  // Peers still at tick 0 whose lease expires are declared lost only this much later if still
  // silent (PeerWatch::on_writer_lost); 0, the default: at their lease like any other.
  void set_start_grace(double s) { start_grace_ns_ = static_cast<std::int64_t>(s * 1e9); }
  // Lockstep agents: a peer's accepted rejoin request is its loss (PeerWatch::on_rejoin_request),
  // in Pumped::losses. Off by default.
  void set_lost_on_rejoin_request(bool on) { lost_on_rejoin_request_ = on; }

  // Sleeps until `samples` samples or any status event came since generation seen (remember
  // generation() before pump()), or timeout.
  std::uint64_t generation() const { return wake_->generation(); }
  void wait(std::uint64_t seen, std::chrono::milliseconds timeout, std::uint64_t samples = 1) {
    wake_->wait_for_change(seen, timeout, samples);
  }
  // Waits (for the participant's discovery) until ready() or timeout_s; false on timeout.
  template <class Ready>
  bool wait_until(double timeout_s, Ready ready) {
    const Clock::time_point t0 = Clock::now();
    for (;;) {
      const std::uint64_t gen = generation();
      if (ready()) {
        return true;
      }
      if (seconds_since(t0) > timeout_s) {
        return false;
      }
      wait(gen, std::chrono::milliseconds(20));
    }
  }

  membership::PeerWatch& watch() { return watch_; }
  const membership::PeerWatch& watch() const { return watch_; }
  bool radar_live() const { return radar_.live(); }
  const membership::RadarWatch& radar_watch() const { return radar_; }
  const transport::ReceiveGate& gate() const { return gate_; }
  const ReaderTally& tally() const { return tally_; }
  int states_matched() const { return states_.matched(); }
  int tracks_matched() const { return tracks_ ? tracks_->matched() : 0; }

  // For a start the swarm flew on from (the agent's discovery), before anything is pumped:
  // the agents of the scenario whose state writer the states reader has not matched (by its
  // owner: ReceiveGate::agent_of), and the newest tick of each agent whose states wait in the
  // reader, not taken yet. Only states of this scenario from a writer of their agent's own
  // participant count (what the gate checks first), so no other writer can claim that the swarm
  // is ahead.
  std::set<guidance::AgentId> agents_unmatched() const;
  std::map<guidance::AgentId, std::uint64_t> newest_waiting_ticks() const;
  // Agents this process stops waiting for at its start: each is suspected as never heard
  // (PeerWatch::give_up) and declared lost a lease later unless a sample of it is accepted
  // first.
  void give_up_on(const std::vector<guidance::AgentId>& ids);
  // The agent a writer or participant GUID speaks for (ReceiveGate::agent_of).
  std::optional<std::uint32_t> agent_of(const std::string& guid) const {
    return gate_.agent_of(guid);
  }

 private:
  // A state writer that went away (its liveliness lost, or unmatched) of an agent never heard
  // here: suspected by the agent it belongs to (PeerWatch::on_unheard_writer_lost).
  void suspect_unheard(const std::string& writer, std::int64_t now_ns);

  Clock::time_point t_start_ = Clock::now();
  std::vector<guidance::AgentId> ids_;  // the scenario's agents
  std::uint64_t hash_;                  // the scenario's, on the wire
  std::shared_ptr<transport::WakeSignal> wake_;
  transport::Reader<msg::AgentState> states_;
  std::optional<transport::Reader<msg::RadarTrack>> tracks_;
  std::optional<transport::Reader<msg::GroupDecision>> decisions_;
  std::optional<transport::Reader<msg::Event>> events_;
  transport::ReceiveGate gate_;
  membership::PeerWatch watch_;
  std::int64_t lease_ns_;  // the grace of a suspected loss
  std::int64_t start_grace_ns_ = 0;
  bool lost_on_rejoin_request_ = false;
  ReaderTally tally_;
  membership::RadarWatch radar_;  // the radar's liveliness (its writer's lease)
  Pumped pumped_;
  std::vector<transport::Sample<msg::AgentState>> state_samples_;
  std::vector<transport::Sample<msg::RadarTrack>> track_samples_;
  std::vector<transport::Sample<msg::GroupDecision>> decision_samples_;
  std::vector<transport::Sample<msg::Event>> event_samples_;
  std::vector<transport::ReaderEvent> reader_events_;  // the agent_state reader's
  std::vector<transport::ReaderEvent> track_events_;   // the radar_track reader's
};

// True when agents is not empty and each one's participants were discovered by this process
// (transport::PeerDirectory; a participant's agent is what in's gate makes of its GUID prefix:
// the port plan's participant id, or the authenticated identity, never the name it announces),
// and none is there now, the last having gone gone_s or more ago (left, or its 4 s lease
// expired). An agent never discovered is not gone: it may not have started yet (a container
// started late).
bool all_gone(const transport::Participant& part, const Inbox& in,
              const std::vector<guidance::AgentId>& agents, double gone_s);
// The gone_s of a swarm with this setup: kGoneS, or StuckDiscovery's grace where that is longer
// (from 19 participants: 16 agents). In a large swarm a rebuilt participant takes longer to be
// discovered again (64 agents: about 50 s of discovery), and before GoneLook a role looked only
// once its counts had stood for that grace.
double gone_s(const StuckDiscovery::Setup& setup);
// When a role's start looks for agents whose participants are gone (all_gone), while it waits
// for its matches: at most every kEveryS. Without --secure, whether or not the other match counts
// moved, and ahead of a rebuild StuckDiscovery asks for: no rebuild brings a gone participant
// back, and under load the peers' own rebuilds kept the counts moving, and this process
// rebuilding, until the startup timeout (docs/known-problems.md#dies-during-discovery). With
// --secure, a gone agent's new participant may be held in a handshake with this one, which a
// rebuild repairs: there a role looks only once the counts stood for the stuck grace and no
// rebuild is due.
class GoneLook {
 public:
  static constexpr double kEveryS = 0.2;
  explicit GoneLook(const StuckDiscovery::Setup& setup) : rebuild_first_(setup.secure) {}
  // rebuild_due: what StuckDiscovery::stuck() just said; settled: its counts stood for its grace
  // (StuckDiscovery::unchanged_s() > stuck_s()).
  bool due(bool rebuild_due, bool settled, Clock::time_point now = Clock::now());

 private:
  bool rebuild_first_;
  std::optional<Clock::time_point> last_;
};
// What this process knows of each agent's participant, for a discovery that timed out: "agent
// 3's participant: gone 4.2 s ago; agent 5's: there; agent 6's: never discovered" ("" for none).
std::string participants_of(const transport::Participant& part, const Inbox& in,
                            const std::set<guidance::AgentId>& agents);
// The agents a discovery still waits for when that is all it waits for, each on both sides: the
// agents' seats of `seats` that matched_readers leaves empty (a writer's readers), exactly the
// agents whose state writers in has not matched. nullopt otherwise: something else is missing
// (a seat that is no agent's), or an agent on one side only (a live peer's one-sided match,
// docs/known-problems.md#one-sided-matches, which a rebuild repairs).
std::optional<std::vector<guidance::AgentId>> missing_on_both_sides(
    const ReaderSeats& seats, const std::vector<std::string>& matched_readers, const Inbox& in);

}  // namespace skein::app
