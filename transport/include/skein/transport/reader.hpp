// A typed DDS data reader on one of Skein's topics (RAII: construct or throw; the destructor
// deletes the DataReader). Made by Participant::make_reader<Msg>().
//
// Its listener does nothing but copy: every valid sample goes into a mutex-guarded Mailbox with
// its writer's GUID, and every status change (liveliness, deadline, match, instance state,
// rejected or lost samples) into the mailbox's event side channel. No exception leaves a
// listener (it becomes a kListenerError event). The application takes both out on its own
// thread: take(timeout), drain(), drain_events(), wait_for(predicate, timeout).
#pragma once

#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "skein/transport/dds_util.hpp"
#include "skein/transport/endpoint_options.hpp"
#include "skein/transport/mailbox.hpp"
#include "skein/transport/participant_core.hpp"
#include "skein/transport/topic_traits.hpp"

namespace skein::transport {

namespace detail {

// "sample rejected: instances limit", "incompatible QoS: policy 23 (…)": see reader.cpp.
std::string describe_rejection(const eprosima::fastdds::dds::SampleRejectedStatus& s);
std::string describe_incompatible_qos(
    const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s);

template <class Msg>
class ReaderListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Traits = TopicTraits<Msg>;

  explicit ReaderListener(std::shared_ptr<Mailbox<Msg>> mailbox) : mailbox_(std::move(mailbox)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    guarded([&] {
      Msg msg;
      eprosima::fastdds::dds::SampleInfo info;
      for (;;) {
        const auto rc = reader->take_next_sample(&msg, &info);
        static_assert(std::is_same_v<std::remove_const_t<decltype(rc)>,
                                     eprosima::fastrtps::types::ReturnCode_t>);
        if (rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_NO_DATA) {
          return;
        }
        if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
          error_event("take_next_sample failed: " + to_string(rc));
          return;
        }
        const SteadyTime now = std::chrono::steady_clock::now();
        if (info.valid_data) {
          std::string guid =
              remember(info.instance_handle, info.sample_identity.writer_guid(), Traits::key(msg));
          mailbox_->push(
              Sample<Msg>{msg, std::move(guid), to_nanoseconds(info.source_timestamp), now});
        } else {
          push({.kind =
                    info.instance_state == eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                        ? ReaderEventKind::kInstanceDisposed
                        : ReaderEventKind::kInstanceNoWriters,
                .key = instance_key(info.instance_handle),
                .writer_guid = guid_string(info.publication_handle)},
               now);
        }
      }
    });
  }

  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* /*reader*/,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
    guarded([&] {
      if (s.alive_count_change == 0) {
        return;  // only a not-alive writer went away: nothing changed for the application
      }
      std::string guid = guid_string(s.last_publication_handle);
      push({.kind = s.alive_count_change > 0 ? ReaderEventKind::kWriterAlive
                                             : ReaderEventKind::kWriterLost,
            .key = writer_key(guid),
            .writer_guid = std::move(guid),
            .alive = s.alive_count_change > 0,
            .count = s.alive_count,
            .detail = "alive " + std::to_string(s.alive_count) + " (" +
                      std::to_string(s.alive_count_change) + "), not alive " +
                      std::to_string(s.not_alive_count) + " (" +
                      std::to_string(s.not_alive_count_change) + ")"});
    });
  }

  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* /*reader*/,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override {
    guarded([&] {
      push({.kind = ReaderEventKind::kDeadlineMissed,
            .key = instance_key(s.last_instance_handle),
            .count = static_cast<std::int32_t>(s.total_count)});
    });
  }

  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* /*reader*/,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    guarded([&] {
      std::string guid = guid_string(s.last_publication_handle);
      push({.kind = s.current_count_change >= 0 ? ReaderEventKind::kWriterMatched
                                                : ReaderEventKind::kWriterUnmatched,
            .key = writer_key(guid),
            .writer_guid = std::move(guid),
            .alive = s.current_count_change >= 0,
            .count = s.current_count});
    });
  }

  void on_sample_lost(eprosima::fastdds::dds::DataReader* /*reader*/,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override {
    guarded([&] { push({.kind = ReaderEventKind::kSampleLost, .count = s.total_count}); });
  }

  void on_sample_rejected(eprosima::fastdds::dds::DataReader* /*reader*/,
                          const eprosima::fastdds::dds::SampleRejectedStatus& s) override {
    guarded([&] {
      push({.kind = ReaderEventKind::kSampleRejected,
            .key = instance_key(s.last_instance_handle),
            .count = static_cast<std::int32_t>(s.total_count),
            .detail = describe_rejection(s)});
    });
  }

  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* /*reader*/,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override {
    guarded([&] {
      push({.kind = ReaderEventKind::kIncompatibleQos,
            .count = static_cast<std::int32_t>(s.total_count),
            .detail = describe_incompatible_qos(s)});
    });
  }

 private:
  // Runs f; anything it throws becomes a kListenerError event (and if even that fails, nothing
  // escapes: a listener must never throw into Fast DDS).
  template <class F>
  void guarded(F&& f) noexcept {
    try {
      std::forward<F>(f)();
    } catch (const std::exception& ex) {
      error_event(ex.what());
    } catch (...) {
      error_event("unknown exception");
    }
  }

  void error_event(const std::string& what) noexcept {
    try {
      push({.kind = ReaderEventKind::kListenerError, .detail = what});
    } catch (...) {  // NOLINT(bugprone-empty-catch): out of memory in a listener; drop it
    }
  }

  // Stamps e with when (the listener's now) and hands it to the mailbox.
  void push(ReaderEvent e, SteadyTime when = std::chrono::steady_clock::now()) {
    e.when = when;
    mailbox_->push_event(std::move(e));
  }

  // The writer's GUID as text (formatted once per writer: an ostringstream per sample cost 4 % of
  // a lockstep agent's CPU), remembering the keys it wrote.
  std::string remember(const eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                       const eprosima::fastrtps::rtps::GUID_t& writer,
                       std::optional<std::uint32_t> key) {
    const std::lock_guard<std::mutex> lock(keys_mutex_);
    auto it = guid_texts_.find(writer);
    if (it == guid_texts_.end()) {
      it = guid_texts_.emplace(writer, to_string(writer)).first;
    }
    if (key) {
      instance_keys_[handle] = *key;
      writer_keys_[it->second] = *key;
    }
    return it->second;
  }

  std::optional<std::uint32_t> instance_key(
      const eprosima::fastrtps::rtps::InstanceHandle_t& handle) const {
    const std::lock_guard<std::mutex> lock(keys_mutex_);
    const auto it = instance_keys_.find(handle);
    return it == instance_keys_.end() ? std::nullopt : std::optional<std::uint32_t>(it->second);
  }

  std::optional<std::uint32_t> writer_key(const std::string& guid) const {
    const std::lock_guard<std::mutex> lock(keys_mutex_);
    const auto it = writer_keys_.find(guid);
    return it == writer_keys_.end() ? std::nullopt : std::optional<std::uint32_t>(it->second);
  }

  std::shared_ptr<Mailbox<Msg>> mailbox_;
  mutable std::mutex keys_mutex_;
  // Instance handle → key (deadline, instance-state events) and writer GUID → the last key it
  // wrote (liveliness, match events): DataReader::get_key_value is unsupported in 2.9.
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::uint32_t> instance_keys_;
  std::map<std::string, std::uint32_t> writer_keys_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::string> guid_texts_;
};

}  // namespace detail

template <class Msg>
class Reader {
 public:
  using Traits = TopicTraits<Msg>;

  // Throws std::invalid_argument (bad options, e.g. max_instances 0 on a keyed topic) or
  // std::runtime_error (the profile is missing or DDS refused the QoS).
  Reader(std::shared_ptr<detail::ParticipantCore> core, const ReaderOptions& options)
      : core_(std::move(core)),
        mailbox_(std::make_shared<Mailbox<Msg>>(options.mailbox_capacity, options.wake)),
        listener_(std::make_unique<detail::ReaderListener<Msg>>(mailbox_)),
        reader_(core_->create_reader(Traits::kTopic, Traits::kKeyed, options, listener_.get(),
                                     status_mask())),
        guid_(detail::to_string(reader_->guid())) {}

  ~Reader() { reset(); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  Reader(Reader&& o) noexcept
      : core_(std::move(o.core_)),
        mailbox_(std::move(o.mailbox_)),
        listener_(std::move(o.listener_)),
        reader_(std::exchange(o.reader_, nullptr)),
        guid_(std::move(o.guid_)) {}
  Reader& operator=(Reader&&) = delete;  // moved into place, never reassigned

  // The oldest sample not taken yet, waiting up to timeout for one; nullopt on timeout.
  std::optional<Sample<Msg>> take(std::chrono::nanoseconds timeout) {
    return mailbox_->take(timeout);
  }
  // Append every sample received so far (oldest first) without waiting; return how many.
  std::size_t drain(std::vector<Sample<Msg>>& out) { return mailbox_->drain(out); }
  std::size_t drain(std::vector<Msg>& out) { return mailbox_->drain(out); }
  // Append every status event so far (oldest first); return how many.
  std::size_t drain_events(std::vector<ReaderEvent>& out) { return mailbox_->drain_events(out); }
  // Wait until pred holds over the samples and events not taken yet, or timeout.
  bool wait_for(const std::function<bool(const MailboxView<Msg>&)>& pred,
                std::chrono::nanoseconds timeout) {
    return mailbox_->wait_for(pred, timeout);
  }
  // Call f(view) once over the samples and events not taken yet, leaving them there.
  template <class F>
  void look(F&& f) const {
    mailbox_->look(std::forward<F>(f));
  }
  // Wait until at least n writers are matched, or timeout.
  bool wait_matched(int n, std::chrono::nanoseconds timeout) {
    return mailbox_->wait_for([n](const MailboxView<Msg>& v) { return v.matched_writers >= n; },
                              timeout);
  }

  int matched() const { return mailbox_->matched_writers(); }
  // Their GUIDs (detail::guid_string notation), sorted: whose writers they are
  // (guid_identity.hpp, ReceiveGate::agent_of).
  std::vector<std::string> matched_writers() const { return mailbox_->matched_writer_guids(); }
  std::size_t pending() const { return mailbox_->size(); }         // samples not taken yet
  std::uint64_t received() const { return mailbox_->received(); }  // samples received in all
  std::uint64_t overflow() const { return mailbox_->overflow(); }  // dropped: mailbox full
  const std::string& guid() const { return guid_; }
  const std::string& topic_name() const { return core_->topic_name(Traits::kTopic); }

 private:
  // Everything the listener reports: data, liveliness, deadline, matches, lost / rejected
  // samples and incompatible QoS.
  static eprosima::fastdds::dds::StatusMask status_mask() {
    namespace dds = eprosima::fastdds::dds;
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::liveliness_changed() << dds::StatusMask::requested_deadline_missed()
         << dds::StatusMask::subscription_matched() << dds::StatusMask::sample_lost()
         << dds::StatusMask::sample_rejected() << dds::StatusMask::requested_incompatible_qos();
    return mask;
  }

  void reset() noexcept {
    if (core_ && reader_ != nullptr) {
      core_->delete_reader(reader_);
    }
    reader_ = nullptr;
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  std::shared_ptr<Mailbox<Msg>> mailbox_;
  std::unique_ptr<detail::ReaderListener<Msg>> listener_;  // outlives reader_
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::string guid_;
};

}  // namespace skein::transport
