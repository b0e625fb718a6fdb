// A wake-up shared by several readers, so that an application loop can sleep until any of them
// has something new (a lockstep barrier waits on peer states, radar tracks and liveliness at
// once). Readers call notify() after every new sample and notify_now() after every status event;
// the loop remembers generation() before it looks at its readers and then waits for a change of
// it.
//
// A loop that knows it needs at least n more samples before it can go on (a barrier missing n
// inputs) waits with wait_for_change(seen, timeout, n): samples wake it only once n of them have
// come since seen, while a status event (a lost writer, a match) still wakes it at once. Each
// wake-up costs two context switches; on the 2-core machines a lockstep tick otherwise woke an
// agent once per sample (about 10 per tick). n must not overstate what is missing: a loop that
// asks for more than will come sleeps until its timeout.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace skein::transport {

class WakeSignal {
 public:
  // A new sample: wakes a waiter once it has had as many as it asked for.
  void notify() {
    bool wake = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
      wake = generation_ >= wake_at_;
    }
    if (wake) {
      cv_.notify_all();
    }
  }

  // A status event: wakes a waiter at once.
  void notify_now() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
      last_event_ = generation_;
    }
    cv_.notify_all();
  }

  std::uint64_t generation() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }

  // Waits until at least `samples` (≥ 1) notifications came since generation seen, an event came
  // since seen (notify_now, also one that came before the call), or timeout. Returns false on
  // timeout. One waiter at a time.
  bool wait_for_change(std::uint64_t seen, std::chrono::nanoseconds timeout,
                       std::uint64_t samples = 1) const {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_at_ = seen + (samples == 0 ? 1 : samples);
    const bool woken =
        cv_.wait_for(lock, timeout, [&] { return generation_ >= wake_at_ || last_event_ > seen; });
    wake_at_ = 0;
    return woken;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::uint64_t generation_ = 0;
  std::uint64_t last_event_ = 0;       // the generation of the newest status event
  mutable std::uint64_t wake_at_ = 0;  // the generation the waiter waits for; 0: none waiting
};

}  // namespace skein::transport
