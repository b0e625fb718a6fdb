// The mutex-guarded hand-over between DDS listener threads and the application's loop thread.
//
// A Reader's listener only copies samples and status changes in here (no guidance, no blocking,
// no exception escapes); the application takes them out on its own thread. Nothing here knows
// about DDS, so it is unit-tested without a network.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "skein/transport/wake_signal.hpp"

namespace skein::transport {

using SteadyTime = std::chrono::steady_clock::time_point;

// One received sample and where it came from.
template <class Msg>
struct Sample {
  Msg msg;
  // The writer that wrote it (DDS GUID, Fast DDS notation). A restarted process has a new GUID,
  // so it is told apart from its dead predecessor even while discovery still lists that one.
  std::string writer_guid;
  std::int64_t source_timestamp_ns = 0;  // the writer's clock at write [ns since the Unix epoch]
  SteadyTime received{};                 // this process's steady clock when the listener got it
};

// A change of status a Reader reports beside its samples.
enum class ReaderEventKind : std::uint8_t {
  kWriterAlive,        // a writer's liveliness was (re)gained
  kWriterLost,         // a writer's liveliness was lost (its lease expired)
  kDeadlineMissed,     // an instance got no sample within the deadline period
  kInstanceDisposed,   // an instance was disposed by its writer
  kInstanceNoWriters,  // no live writer is left for an instance
  kWriterMatched,      // a writer matched this reader
  kWriterUnmatched,    // a matched writer went away
  kSampleLost,         // samples were lost (count in ReaderEvent::count)
  kSampleRejected,     // samples were rejected (resource limits: raise max_instances)
  kIncompatibleQos,    // a writer on the topic offers QoS this reader cannot accept
  kListenerError,      // the listener caught an exception (detail in ReaderEvent::detail)
};

const char* to_string(ReaderEventKind k);

struct ReaderEvent {
  ReaderEventKind kind = ReaderEventKind::kWriterAlive;
  std::optional<std::uint32_t> key{};  // the instance's key (agent id, group id) when known
  std::string writer_guid{};           // the writer concerned, when known
  bool alive = false;                  // kWriter*: the writer counts as alive after this change
  std::int32_t count = 0;  // alive writers / matched writers / missed deadlines / lost samples
  std::string detail{};    // what happened: the error, the policy, the rejection reason,
                           // the liveliness counts ("alive 0 (-1), not alive 1 (1)")
  SteadyTime when{};       // this process's steady clock when the listener got it
};

// What a wait_for() predicate sees (under the mailbox's lock: look, do not keep references).
template <class Msg>
struct MailboxView {
  const std::deque<Sample<Msg>>& samples;
  const std::deque<ReaderEvent>& events;
  int matched_writers;
};

template <class Msg>
class Mailbox {
 public:
  // capacity: most samples held; when full the oldest is dropped and counted (overflow()).
  explicit Mailbox(std::size_t capacity, std::shared_ptr<WakeSignal> wake = nullptr)
      : capacity_(capacity == 0 ? 1 : capacity), wake_(std::move(wake)) {}

  // --- producer side (listener threads) ---
  void push(Sample<Msg> s) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (samples_.size() >= capacity_) {
        samples_.pop_front();
        ++overflow_;
      }
      samples_.push_back(std::move(s));
      ++received_;
    }
    signal(false);
  }

  void push_event(ReaderEvent e) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (events_.size() >= capacity_) {
        events_.pop_front();
        ++overflow_;
      }
      if (e.kind == ReaderEventKind::kWriterMatched) {
        matched_ = e.count;
        matched_guids_.insert(e.writer_guid);
      } else if (e.kind == ReaderEventKind::kWriterUnmatched) {
        matched_ = e.count;
        matched_guids_.erase(e.writer_guid);
      }
      events_.push_back(std::move(e));
    }
    signal(true);
  }

  // --- consumer side (the application's thread) ---

  // The oldest sample, waiting up to timeout for one; nullopt on timeout.
  std::optional<Sample<Msg>> take(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return !samples_.empty(); })) {
      return std::nullopt;
    }
    Sample<Msg> s = std::move(samples_.front());
    samples_.pop_front();
    return s;
  }

  // Appends every sample held to out (oldest first) without waiting; returns how many.
  std::size_t drain(std::vector<Sample<Msg>>& out) {
    return take_all(samples_, out, [](Sample<Msg>& s) -> Sample<Msg>&& { return std::move(s); });
  }

  // Same, the messages only.
  std::size_t drain(std::vector<Msg>& out) {
    return take_all(samples_, out, [](Sample<Msg>& s) -> Msg&& { return std::move(s.msg); });
  }

  // Appends every status event held to out (oldest first); returns how many.
  std::size_t drain_events(std::vector<ReaderEvent>& out) {
    return take_all(events_, out, [](ReaderEvent& e) -> ReaderEvent&& { return std::move(e); });
  }

  // Waits until pred(view) holds (checked now and after every new sample or event), or timeout.
  // Returns pred's last value. pred runs under the lock: keep it short, do not call back in.
  bool wait_for(const std::function<bool(const MailboxView<Msg>&)>& pred,
                std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      return pred(MailboxView<Msg>{samples_, events_, matched_});
    });
  }

  // Calls f(view) once over what is held now, without taking it (under the lock, as above).
  template <class F>
  void look(F&& f) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::forward<F>(f)(MailboxView<Msg>{samples_, events_, matched_});
  }

  std::size_t size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }
  int matched_writers() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }
  // The GUIDs of the writers matched now, sorted (from the match events pushed, drained or not).
  std::vector<std::string> matched_writer_guids() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return {matched_guids_.begin(), matched_guids_.end()};
  }
  std::uint64_t received() const {  // samples pushed so far
    const std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  std::uint64_t overflow() const {  // samples and events dropped because the mailbox was full
    const std::lock_guard<std::mutex> lock(mutex_);
    return overflow_;
  }

 private:
  // Moves what `from` holds into out, each element through pick, and empties it.
  template <class T, class Out, class Pick>
  std::size_t take_all(std::deque<T>& from, std::vector<Out>& out, Pick pick) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::size_t n = from.size();
    for (T& x : from) {
      out.push_back(pick(x));
    }
    from.clear();
    return n;
  }

  void signal(bool event) {
    cv_.notify_all();
    if (wake_ && event) {
      wake_->notify_now();
    } else if (wake_) {
      wake_->notify();
    }
  }

  const std::size_t capacity_;
  const std::shared_ptr<WakeSignal> wake_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Sample<Msg>> samples_;
  std::deque<ReaderEvent> events_;
  int matched_ = 0;
  std::set<std::string> matched_guids_;
  std::uint64_t received_ = 0;
  std::uint64_t overflow_ = 0;
};

}  // namespace skein::transport
