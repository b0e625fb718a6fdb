// A typed DDS data writer on one of Skein's topics (RAII: construct or throw; the destructor
// deletes the DataWriter). Made by Participant::make_writer<Msg>().
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <shared_mutex>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "skein/transport/dds_util.hpp"
#include "skein/transport/endpoint_options.hpp"
#include "skein/transport/participant_core.hpp"
#include "skein/transport/topic_traits.hpp"

namespace skein::transport {

namespace detail {

// Counts matched readers for Writer::matched() / wait_matched(), and keeps their GUIDs
// (matched_readers()). Never throws out of the callback (an allocation failure only loses a
// GUID: the count stays right).
class WriterListener final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter* /*writer*/,
      const eprosima::fastdds::dds::PublicationMatchedStatus& info) noexcept override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      matched_ = info.current_count;
      try {
        std::string reader = guid_string(info.last_subscription_handle);
        if (info.current_count_change > 0) {
          readers_.insert(std::move(reader));
        } else if (info.current_count_change < 0) {
          readers_.erase(reader);
        }
      } catch (...) {  // NOLINT(bugprone-empty-catch): see above
      }
    }
    cv_.notify_all();
  }

  int matched() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }

  std::vector<std::string> readers() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return {readers_.begin(), readers_.end()};
  }

  bool wait_matched(int n, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_ >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  int matched_ = 0;
  std::set<std::string> readers_;
};

}  // namespace detail

template <class Msg>
class Writer {
 public:
  using Traits = TopicTraits<Msg>;

  // Throws std::invalid_argument (bad options, e.g. max_instances 0 on a keyed topic) or
  // std::runtime_error (the profile is missing or DDS refused the QoS).
  Writer(std::shared_ptr<detail::ParticipantCore> core, const WriterOptions& options)
      : core_(std::move(core)),
        listener_(std::make_unique<detail::WriterListener>()),
        writer_(core_->create_writer(Traits::kTopic, Traits::kKeyed, options, listener_.get(),
                                     eprosima::fastdds::dds::StatusMask::publication_matched())),
        guid_(detail::to_string(writer_->guid())) {}

  ~Writer() { reset(); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&& o) noexcept
      : core_(std::move(o.core_)),
        listener_(std::move(o.listener_)),
        writer_(std::exchange(o.writer_, nullptr)),
        guid_(std::move(o.guid_)) {}
  Writer& operator=(Writer&&) = delete;  // moved into place, never reassigned

  // Publishes msg. false: not written (the participant was closed, the history was full past
  // max_blocking_time, or a key beyond max_instances); the reason goes to the error sink.
  bool write(const Msg& msg) { return write_sample(msg, nullptr); }

  // As write(), but a history still full of unacknowledged samples after max_blocking_time
  // (RETCODE_TIMEOUT: a slow reliable reader) is kTimedOut, and not reported: the caller retries
  // (app::write_reliably) and says so only if it gives up. Every other failure is reported.
  enum class Outcome { kWritten, kTimedOut, kFailed };
  Outcome try_write(const Msg& msg) {
    bool timed_out = false;
    const bool ok = write_sample(msg, &timed_out);
    return ok ? Outcome::kWritten : timed_out ? Outcome::kTimedOut : Outcome::kFailed;
  }

  // Disposes the instance with msg's key (keyed topics): readers see kInstanceDisposed.
  bool dispose(const Msg& key_holder) {
    return Traits::kKeyed && call("dispose", [&](eprosima::fastdds::dds::DataWriter* w) {
             return w->dispose(
                 const_cast<Msg*>(&key_holder),  // NOLINT(cppcoreguidelines-pro-type-const-cast)
                 eprosima::fastrtps::rtps::InstanceHandle_t{});
           });
  }

  // Asserts liveliness without writing (MANUAL_BY_TOPIC: e.g. while a lockstep barrier waits
  // longer than the lease). A write asserts it too.
  bool assert_liveliness() {
    return call("assert_liveliness",
                [](eprosima::fastdds::dds::DataWriter* w) { return w->assert_liveliness(); });
  }

  // Blocks until every matched reliable reader has acknowledged every sample written, or
  // timeout; true if they have (e.g. before a process exits after its last sample).
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
    const std::chrono::nanoseconds t = std::max(timeout, std::chrono::nanoseconds::zero());
    const auto secs = std::chrono::duration_cast<std::chrono::seconds>(t);
    const auto nsec = std::chrono::duration_cast<std::chrono::nanoseconds>(t - secs);
    const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(secs.count()),
                                           static_cast<std::uint32_t>(nsec.count()));
    return call(nullptr, [&](eprosima::fastdds::dds::DataWriter* w) {
      return w->wait_for_acknowledgments(d);
    });
  }

  // Readers currently matched.
  int matched() const { return listener_ ? listener_->matched() : 0; }
  // Their GUIDs (detail::guid_string notation), sorted: whose readers they are
  // (guid_identity.hpp).
  std::vector<std::string> matched_readers() const {
    return listener_ ? listener_->readers() : std::vector<std::string>{};
  }
  // Waits until at least n readers are matched, or timeout; true if they are.
  bool wait_matched(int n, std::chrono::nanoseconds timeout) const {
    return listener_ && listener_->wait_matched(n, timeout);
  }

  const std::string& guid() const { return guid_; }  // this writer's GUID, Fast DDS notation
  const std::string& topic_name() const { return core_->topic_name(Traits::kTopic); }
  // Reports a failure of this writer to the participant's error sink (app::write_reliably: the
  // retries it gave up).
  void report(const std::string& message) const {
    if (core_) {
      detail::report(core_->error_sink(), message);
    }
  }

 private:
  // write() and try_write(); timed_out as in call().
  bool write_sample(const Msg& msg, bool* timed_out) {
    // DataWriter::write takes void*; it does not modify the sample. Careful: in Fast DDS 2.9
    // write(void*) returns bool, and ReturnCode_t converts implicitly from an integer, so
    // `ReturnCode_t rc = w->write(p)` compiles and turns success into RETCODE_ERROR (1). The
    // two-argument write returns a real ReturnCode_t (HANDLE_NIL: instance from the key).
    return call(
        "write",
        [&](eprosima::fastdds::dds::DataWriter* w) {
          return w->write(const_cast<Msg*>(&msg),  // NOLINT(cppcoreguidelines-pro-type-const-cast)
                          eprosima::fastrtps::rtps::InstanceHandle_t{});
        },
        timed_out);
  }

  // Runs f on the DataWriter under the participant's shared lock: false when the writer or the
  // participant is gone, or when f does not return OK (then, with a name, reported to the error
  // sink as "<what> on <topic> failed: <code>"). With timed_out, a RETCODE_TIMEOUT sets it
  // instead of being reported.
  template <class F>
  bool call(const char* what, F f, bool* timed_out = nullptr) {
    if (!core_) {
      return false;
    }
    const std::shared_lock<std::shared_mutex> lock(core_->mutex());
    if (writer_ == nullptr || core_->closed()) {
      return false;
    }
    const auto rc = f(writer_);
    static_assert(
        std::is_same_v<std::remove_const_t<decltype(rc)>, eprosima::fastrtps::types::ReturnCode_t>);
    if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (timed_out != nullptr && rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_TIMEOUT) {
        *timed_out = true;
      } else if (what != nullptr) {
        detail::report(core_->error_sink(), std::string(what) + " on " + topic_name() +
                                                " failed: " + detail::to_string(rc));
      }
      return false;
    }
    return true;
  }

  void reset() noexcept {
    if (core_ && writer_ != nullptr) {
      core_->delete_writer(writer_);
    }
    writer_ = nullptr;
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  std::unique_ptr<detail::WriterListener> listener_;  // outlives writer_
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::string guid_;
};

}  // namespace skein::transport
