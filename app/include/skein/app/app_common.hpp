// What every Skein process shares: its command-line options, the scenario it flies, its DDS
// participant and the one receive path (ReceiveGate) every sample passes before guidance or the
// supervisor sees it. Thin wiring only: no guidance maths here.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "skein/agent/agent_core.hpp"
#include "skein/agent/peer_watch.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/sim/run_record.hpp"
#include "skein/transport/convert.hpp"
#include "skein/transport/participant.hpp"
#include "skein/transport/receive_gate.hpp"

namespace skein::app {

// Keyed readers keep this many instances beyond the swarm, so that samples with unknown agent
// ids reach the receive gate (and are rejected and counted there) instead of being dropped
// silently by DDS resource limits.
inline constexpr std::size_t kUnknownInstanceHeadroom = 8;

// Event.index_in_tick of fault events (agent_lost, radar_silent): after every group event of the
// tick (those count from 0), ordered by detector.
inline constexpr std::uint32_t kFaultEventIndexBase = 1U << 20U;
// The group events of an agent that rejoined (it knows only its own group, so its list of a
// tick's events is not the swarm's): after the swarm's, before the fault events.
inline constexpr std::uint32_t kRejoinedEventIndexBase = 1U << 16U;

// Shortest text of a number ("0.5", "2").
std::string number_text(double x);

enum class TimeMode { kLockstep, kRealtime };
const char* to_string(TimeMode m);

struct CommonOptions {
  std::string scenario_path;
  std::vector<std::string> sets;  // --set overrides
  TimeMode mode = TimeMode::kLockstep;
  double rate_hz = 0.0;          // > 0: step at this rate (sets time.dt_s = 1/rate for everyone)
  double speedup = 1.0;          // real time: wall clock runs this many times faster than sim time
  std::int64_t start_at_ns = 0;  // real time: tick 0 at this CLOCK_REALTIME instant; 0: agreed
  int domain_id = 0;
  bool loopback = false;            // the loopback-only participant profile (tests)
  bool shm = false;                 // shared memory as well as UDP (the *_shm profiles)
  double startup_timeout_s = 30.0;  // discovery wait before tick 0
  double stall_timeout_s = 20.0;    // a lockstep tick that waits longer is an error
};

// The resolved scenario, its hash as text and as the number on the wire.
struct LoadedScenario {
  scenario::Scenario s;
  std::string hash_text;
  std::uint64_t hash = 0;
};
LoadedScenario load(const CommonOptions& o);

transport::Participant make_participant(const CommonOptions& o, const std::string& role,
                                        std::uint32_t id);
transport::GateConfig gate_config(const LoadedScenario& ls);

// The agents' ids in scenario order.
std::vector<guidance::AgentId> agent_ids(const scenario::Scenario& s);
// The skein/agent_state reader of every role: sized from the swarm (with headroom for unknown
// ids), with the scenario's liveliness lease.
transport::Reader<msg::AgentState> make_state_reader(
    const transport::Participant& part, const LoadedScenario& ls,
    std::shared_ptr<transport::WakeSignal> wake = nullptr);
// What a reader reported beside its samples, counted (for diagnosing a stall).
struct ReaderTally {
  int writers_matched = 0;  // current count, from the last match event
  int samples_lost = 0;     // total, from the last kSampleLost
  int samples_rejected = 0;
  int incompatible_qos = 0;
  std::string describe() const;  // "5 writers matched, 0 samples lost, 0 rejected, 0 bad QoS"
};
// The losses among the reader's liveliness events since the last call, as watch decides them;
// the other events are counted into *tally when given.
std::vector<agent::Loss> take_losses(transport::Reader<msg::AgentState>& r, agent::PeerWatch& watch,
                                     ReaderTally* tally = nullptr);

// Logs a rejected sample on stderr: "<role>: rejected <stream> (<reason>, n so far): message".
transport::RejectLog reject_logger(const std::string& who);

// The timing of one tick as the agent saw it (the AgentState timing fields).
struct TickTiming {
  std::vector<std::uint32_t> state_age_us;  // publish → use of every peer state used [µs]
  std::uint32_t track_age_us = msg::AGENT_STATE_NO_AGE;
  std::uint32_t stale_states = 0;
  std::int64_t lateness_us = 0;
  bool deadline_missed = false;
  std::uint32_t decision_mismatches = 0;  // cumulative
};
// Ages and staleness of what a step used, measured at now_ns (CLOCK_REALTIME).
TickTiming timing_of(const agent::StepResult& r, std::int64_t now_ns, std::uint64_t tick);

// AgentState ⇄ the agent core's PeerState.
msg::AgentState to_msg(const agent::PeerState& p, const LoadedScenario& ls,
                       std::uint64_t incarnation, const TickTiming& timing = {});
agent::PeerState peer_from_msg(const msg::AgentState& m);

// Event ⇄ the run folder's EventRecord (index: position within its tick's list).
msg::Event to_msg(const sim::EventRecord& e, const LoadedScenario& ls, const std::string& source,
                  std::uint32_t index);
sim::EventRecord event_from_msg(const msg::Event& m, std::uint32_t* index);

// Writes msg, retrying while the writer's history is full of samples a slow reliable reader
// (typically the supervisor) has not acknowledged yet: lockstep samples must never be lost, so a
// slow reader slows the writer down instead. false after timeout_s.
template <class Msg>
bool write_reliably(transport::Writer<Msg>& w, const Msg& m, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  while (!w.write(m)) {
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
  }
  return true;
}

std::uint64_t random_incarnation();
std::int64_t realtime_ns();

}  // namespace skein::app
