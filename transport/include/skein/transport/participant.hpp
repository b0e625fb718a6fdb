// One DDS domain participant of a Skein process, with the four topics registered, and the
// Writers and Readers made from it.
//
//   Participant p({.domain_id = 7, .profile = std::string(kLoopbackProfile), .role = "agent",
//                  .id = 3});
//   auto states = p.make_writer<msg::AgentState>({.max_instances = 1});
//   auto peers = p.make_reader<msg::AgentState>({.max_instances = n_agents});
//
// RAII, construct or throw (std::invalid_argument for bad options, std::runtime_error when DDS
// refuses). The destructor (or close()) deletes every Writer's and Reader's DDS entity and the
// participant, so its shared-memory segments are released; Writers and Readers that outlive it
// become inert (write() returns false, readers get nothing more).
#pragma once

#include <memory>
#include <string>

#include "skein/transport/endpoint_options.hpp"
#include "skein/transport/participant_core.hpp"
#include "skein/transport/reader.hpp"
#include "skein/transport/topic_names.hpp"
#include "skein/transport/writer.hpp"

namespace skein::transport {

// "skein/<role>/<id>": the participant name other tools (fastdds discovery, Wireshark) show.
std::string participant_name(const std::string& role, std::uint32_t id);

class Participant {
 public:
  explicit Participant(ParticipantOptions options)
      : core_(std::make_shared<detail::ParticipantCore>(std::move(options))) {}
  ~Participant() { close(); }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) = delete;  // moved into place, never reassigned

  template <class Msg>
  Writer<Msg> make_writer(const WriterOptions& options = {}) const {
    return Writer<Msg>(core_, options);
  }
  template <class Msg>
  Reader<Msg> make_reader(const ReaderOptions& options = {}) const {
    return Reader<Msg>(core_, options);
  }

  // The QoS a writer / reader of Msg with these options would get (profile + sizing + overrides),
  // e.g. to log it. Throws like make_writer / make_reader.
  template <class Msg>
  eprosima::fastdds::dds::DataWriterQos writer_qos(const WriterOptions& options = {}) const {
    return core_->writer_qos(TopicTraits<Msg>::kTopic, TopicTraits<Msg>::kKeyed, options);
  }
  template <class Msg>
  eprosima::fastdds::dds::DataReaderQos reader_qos(const ReaderOptions& options = {}) const {
    return core_->reader_qos(TopicTraits<Msg>::kTopic, TopicTraits<Msg>::kKeyed, options);
  }
  eprosima::fastdds::dds::DomainParticipantQos participant_qos() const {
    return core_->participant_qos();
  }

  // Deletes every entity and the participant now (the destructor does it too). Idempotent.
  void close() noexcept {
    if (core_) {
      core_->close();
    }
  }

  const std::string& name() const { return core_->name(); }  // "skein/<role>/<id>"
  bool secure() const { return core_->secure(); }            // DDS Security on
  int domain_id() const { return core_->domain_id(); }
  std::string guid() const { return core_->guid(); }  // the participant's GUID
  // The topic's name on the wire: topic_name(id) plus the suffix of the options.
  const std::string& topic_name(TopicId id) const { return core_->topic_name(id); }
  const LoadedProfiles& profiles() const { return core_->profiles(); }
  std::optional<DatagramCounts> datagram_counts() const { return core_->datagram_counts(); }
  // The participants it discovered, and those gone since (ParticipantOptions::peers).
  const PeerDirectory& peers() const { return core_->peers(); }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace skein::transport
