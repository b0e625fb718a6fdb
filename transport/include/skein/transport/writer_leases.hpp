// Who of a reader's writers is alive, judged by their samples alone: a writer is alive from its
// first sample on, and lost once no sample of it came for a lease. Nothing here knows about DDS,
// so it is unit-tested without a network; the Reader's listener feeds it and runs its expiry.
//
// Why not DDS liveliness: Fast DDS 2.9 restarts its liveliness timer on every sample a
// MANUAL_BY_TOPIC reader receives and on every write (LivelinessManager::assert_liveliness:
// cancel_timer and restart_timer, each a hand-off to the event thread, after a scan of every
// writer under a lock per writer). 81 % of the event thread's wake-ups in a 16-agent lockstep
// flight came from there, and lockstep ran 13-26 % faster without them
// (docs/benchmarks.md#why-lockstep-stays-below-2000-tickss-here). Here a sample costs a map
// update under a mutex, and the expiry thread wakes only when a writer could have expired.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace skein::transport {

// The lease of writers whose topic is watched (agent_state, radar_track) when the participant
// sets none (ParticipantOptions::liveliness_lease_s). Leases under ~0.25 s gave false losses
// under CPU load.
inline constexpr double kDefaultLeaseS = 0.5;

class WriterLeases {
 public:
  using Time = std::chrono::steady_clock::time_point;
  // Throws std::invalid_argument unless lease > 0.
  explicit WriterLeases(std::chrono::nanoseconds lease);

  // A sample of writer `guid` came at `when`. True when that made the writer alive: its first
  // sample, or the first after it was lost.
  bool heard(const std::string& guid, Time when);
  // Marks lost, and returns, every alive writer whose last sample is a lease old or older at
  // `now`, each once per loss (oldest sample first).
  std::vector<std::string> expire(Time now);
  // When the first alive writer will have been silent for a lease; nullopt: none is alive.
  std::optional<Time> next_expiry() const;

  int alive() const { return alive_; }
  int lost() const { return static_cast<int>(writers_.size()) - alive_; }

 private:
  struct Writer {
    Time last{};
    bool alive = false;
  };
  std::chrono::nanoseconds lease_;
  std::unordered_map<std::string, Writer> writers_;
  int alive_ = 0;
};

}  // namespace skein::transport
