// The supervisor's bookkeeping, without DDS: rebuilds the reference simulator's RunRecord from
// the agents' samples so the distributed run folder has the same rows, columns and summary.
//
// Row k of agent i needs two samples: sample k (the state at tick k) and sample k + 1 (the
// command, mode and group computed at tick k). A tick is complete when every agent alive at that
// tick has both; complete ticks are appended in order, each exactly once. Separations and
// violations are measured as the simulator measures them; the agents' group events are put in
// the order in which every agent computed them (their index within the tick).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "skein/membership/peer_state.hpp"
#include "skein/sim/run_record.hpp"
#include "skein/sim/separations.hpp"

namespace skein::supervisor {

struct Gap {
  guidance::AgentId agent = guidance::kNoAgent;
  std::uint64_t from_tick = 0;  // first missing tick
  std::uint64_t to_tick = 0;    // last missing tick
};

class RecordAssembler {
 public:
  explicit RecordAssembler(const scenario::Scenario& s);

  // Real time: a sample that cannot come any more (that agent's samples went on a lease
  // further, or its final one came) makes its rows a hole instead of a tick to wait for. Off in
  // lockstep, where no sample is ever lost and a restarted supervisor's resume plan decides.
  void allow_holes() { holes_allowed_ = true; }
  // A validated agent sample (any order, duplicates ignored).
  void add_state(const membership::PeerState& p);
  // A group event of tick `tick`, `index` its position in that tick's list. A fault event
  // (keep_if_late) that comes after its tick was logged is appended where it is, not dropped.
  void add_event(std::uint64_t tick, std::uint32_t index, const sim::EventRecord& e,
                 bool keep_if_late = false);
  // The agent is no longer expected from tick `tick` on (lost, or its run ended).
  void mark_lost(guidance::AgentId id, std::uint64_t tick);
  // Ticks next_tick() .. tick − 1 will never come (nobody logged them: the supervisor was down):
  // records them as missing (RunRecord::missing and a supervisor_gap event, with why) and goes
  // on at `tick`. Nothing happens when tick <= next_tick().
  void skip_to(std::uint64_t tick, const std::string& why);

  // Appends every complete tick; returns how many were appended.
  std::size_t flush();
  // Ends the run: appends what is complete, reports the rest as gaps. A record that did not reach
  // the agents' final tick is incomplete: the ticks from where it stops to the last one the
  // scenario allows (time.duration_s) are named missing in it, with `why_unfinished`, so that
  // summary.json says complete: false.
  sim::RunRecord finish(const std::string& why_unfinished = "the supervisor stopped early");

  std::uint64_t next_tick() const { return next_tick_; }
  // Whether rows of the agent are still expected (it is not lost).
  bool expected(guidance::AgentId id) const;
  // A lost agent rejoined: its rows are expected again from tick `tick` on.
  void rejoin(guidance::AgentId id, std::uint64_t tick);
  const std::vector<Gap>& gaps() const { return gaps_; }
  const sim::RunRecord& record() const { return record_; }
  // Minimum distance so far (for live status) [m].
  double min_obstacle_distance() const { return min_obstacle_; }
  std::size_t violation_ticks() const { return violation_ticks_; }
  bool finished() const { return finished_; }

 private:
  bool complete(std::uint64_t k) const;
  void append(std::uint64_t k);
  // The record ends at the earliest final sample once every agent still expected has sent its
  // own (one agent's final sample alone ends nothing: the others fly on).
  void update_final_tick();
  // Ticks next_tick() .. last are not in the record, and why: RunRecord::missing and an event.
  void note_missing(std::uint64_t last, const char* type, const std::string& why);

  scenario::Scenario scenario_;
  std::vector<guidance::AgentId> ids_;
  std::map<std::uint64_t, std::map<guidance::AgentId, membership::PeerState>> samples_;
  // Per agent, the ticks of the oldest and the newest sample heard.
  std::map<guidance::AgentId, std::pair<std::uint64_t, std::uint64_t>> seen_of_;
  bool holes_allowed_ = false;
  std::map<std::uint64_t, std::map<std::uint32_t, sim::EventRecord>> events_;
  // Per agent, the ticks [first, end) it is not expected in: lost (end: max until it rejoins).
  std::map<guidance::AgentId, std::vector<std::pair<std::uint64_t, std::uint64_t>>> absent_;
  bool absent(guidance::AgentId id, std::uint64_t k) const;
  std::set<std::string> late_events_;  // fault events logged after their tick (deduplicated)
  std::uint64_t next_tick_ = 0;
  sim::RunRecord record_;
  sim::ViolationMonitor monitor_;
  std::vector<Gap> gaps_;
  double min_obstacle_ = 1e300;
  std::size_t violation_ticks_ = 0;
  bool finished_ = false;
  std::uint64_t final_tick_ = UINT64_MAX;                // tick of the agents' final samples
  std::map<guidance::AgentId, std::uint64_t> final_of_;  // per agent, the tick of its final sample
  std::uint64_t last_tick_ = 0;                          // the last tick time.duration_s allows
  std::uint64_t hole_after_ticks_;  // a missing sample is lost once the agent is this far ahead
};

}  // namespace skein::supervisor
