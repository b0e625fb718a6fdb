// The DDS entities behind a Participant, shared with the Writers and Readers made from it.
// Not for direct use by applications: use Participant, Writer and Reader.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <set>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/common/LocatorList.hpp>

#include "skein/transport/datagram_shim.hpp"
#include "skein/transport/dds_util.hpp"
#include "skein/transport/discovery.hpp"
#include "skein/transport/endpoint_options.hpp"
#include "skein/transport/peer_directory.hpp"
#include "skein/transport/qos_profiles.hpp"
#include "skein/transport/topic_names.hpp"

namespace skein::transport {

inline constexpr int kMinDomainId = 0;
inline constexpr int kMaxDomainId = 101;  // from ~102 the ports collide with ephemeral ones

struct ParticipantOptions {
  int domain_id = 0;  // DDS domain, kMinDomainId..kMaxDomainId (DESIGN.md §5)
  std::string profile{kParticipantProfile};  // participant profile: kParticipantProfile or
                                             // kLoopbackProfile (tests)
  std::string role = "process";  // "agent", "radar", "supervisor", "launcher", "test", ...
  std::uint32_t id = 0;          // the process's number within its role (an agent's id)
  std::string topic_suffix;      // appended to every topic name (tests: per-PID topics)
  std::string profiles_file;     // empty: profiles_path(); ignored when
                                 // FASTRTPS_DEFAULT_PROFILES_FILE is set
  ErrorSink on_error;            // errors that cannot be thrown; empty: error_to_stderr
  // The liveliness lease [s] of every writer and reader whose profile has MANUAL_BY_TOPIC
  // liveliness (agent_state, radar_track): set once here, so no endpoint can miss it; unset:
  // the profiles' (0.5 s). Leases under ~0.25 s gave false losses under CPU load (DESIGN.md §4).
  std::optional<double> liveliness_lease_s{};
  // The DDS-level link (datagram_shim.hpp): every datagram this participant receives passes
  // through these draws. Empty: off.
  DatagramDraw datagram_draw;
  // Discovery (discovery.hpp): unset, the profile's (simple discovery; refused while
  // ROS_DISCOVERY_SERVER is set); set, a Discovery Server CLIENT of the server at this address.
  std::optional<ServerAddress> discovery_server{};
  // Where this participant reports the participants it discovers and loses (shared by the
  // participants a process builds in turn, so that a rebuild remembers who went); empty: its own.
  std::shared_ptr<PeerDirectory> peers{};
  // The RTPS participant id, which fixes the participant's unicast ports (port_plan below).
  // Unset: Fast DDS's automatic id, which starts at 0 in every process and walks the ports up
  // to 100 times: 110 such processes on one host never discovered each other
  // (docs/distributed.md#port-plan).
  std::optional<int> participant_id{};
  // DDS Security: the participant's dds.sec.* properties (security::dds_properties). Empty: off.
  std::vector<std::pair<std::string, std::string>> security_properties{};
  // Discovery by unicast on 127.0.0.1 only (> 0): the participant's discovery traffic comes in
  // on one socket, so one receive thread handles it all, and it announces itself to the
  // discovery ports (port_plan) of participant ids 0..unicast_discovery_ids - 1, which learn its
  // own port from that. 0: the profile's discovery (multicast and unicast, two receive threads).
  // With DDS Security, Fast DDS 2.9.1's SecurityManager is not safe against two receive threads
  // discovering participants at once (docs/known-problems.md#secure-discovery-stalls).
  int unicast_discovery_ids = 0;
  // STATIC endpoint discovery (static_edp.hpp): the XML file describing every participant of the
  // swarm, this one by its name and participant_id (which must be set). Every endpoint then
  // gets its user id in the file (static_user_id). Needs unicast_discovery_ids > 0 (Fast DDS
  // 2.9.1 crashes otherwise: participant.cpp) and no server or security. Empty: simple endpoint
  // discovery.
  std::string static_edp_file;
};

// The ports of participant `participant_id` on `domain` (RTPS defaults: PB 7400, DG 250, PG 2):
// discovery multicast 7400 + 250·domain, user multicast + 1, the participant's discovery unicast
// 7410 + 250·domain + 2·id and user unicast one above. Ids from 120 up take ports of the next
// domain's range. Throws std::invalid_argument, naming the port, when the user unicast port
// reaches kFirstEphemeralPort (Linux's ephemeral ports: a port the kernel lends out may be taken).
inline constexpr int kFirstEphemeralPort = 32768;
inline constexpr int kMaxParticipantId = 1000;
struct PortPlan {
  int discovery_multicast = 0;
  int user_multicast = 0;
  int discovery_unicast = 0;
  int user_unicast = 0;
};
PortPlan port_plan(int domain, int participant_id);

namespace detail {

class ParticipantCore {
 public:
  // Loads the profiles, creates the participant, a publisher, a subscriber and the four topics.
  // Throws std::invalid_argument (bad options) or std::runtime_error (DDS refused).
  explicit ParticipantCore(ParticipantOptions options);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;
  ParticipantCore(ParticipantCore&&) = delete;
  ParticipantCore& operator=(ParticipantCore&&) = delete;

  // Deletes every entity and the participant; afterwards endpoints are inert. Idempotent.
  void close() noexcept;

  // Create an endpoint on a topic with its profile and the options applied. Throw
  // std::invalid_argument / std::runtime_error. The listener must outlive the endpoint.
  eprosima::fastdds::dds::DataWriter* create_writer(
      TopicId topic, bool keyed, const WriterOptions& options,
      eprosima::fastdds::dds::DataWriterListener* listener,
      const eprosima::fastdds::dds::StatusMask& mask);
  eprosima::fastdds::dds::DataReader* create_reader(
      TopicId topic, bool keyed, const ReaderOptions& options,
      eprosima::fastdds::dds::DataReaderListener* listener,
      const eprosima::fastdds::dds::StatusMask& mask);
  // The QoS such an endpoint gets: its profile with the options applied (resource limits sized
  // for max_instances, lease and deadline overrides). Throws like create_*.
  eprosima::fastdds::dds::DataWriterQos writer_qos(TopicId topic, bool keyed,
                                                   const WriterOptions& options) const;
  eprosima::fastdds::dds::DataReaderQos reader_qos(TopicId topic, bool keyed,
                                                   const ReaderOptions& options) const;
  // Delete one endpoint (nothing when already closed). Errors go to the error sink.
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer) noexcept;
  void delete_reader(eprosima::fastdds::dds::DataReader* reader) noexcept;

  // Shared while an endpoint is used, exclusive while entities are created or deleted.
  std::shared_mutex& mutex() const { return mutex_; }
  bool closed() const { return closed_; }  // read under mutex()

  const std::string& name() const { return name_; }
  bool secure() const { return !options_.security_properties.empty(); }
  int domain_id() const { return options_.domain_id; }
  std::string guid() const { return guid_; }
  const std::string& topic_name(TopicId t) const { return topic_names_[index(t)]; }
  const LoadedProfiles& profiles() const { return profiles_; }
  const ErrorSink& error_sink() const { return options_.on_error; }
  // The participant's QoS as created (profile plus name).
  eprosima::fastdds::dds::DomainParticipantQos participant_qos() const;
  // With ParticipantOptions::datagram_draw: what the DDS-level link did so far.
  std::optional<DatagramCounts> datagram_counts() const;
  // The participants discovered and lost (ParticipantOptions::peers).
  const PeerDirectory& peers() const { return *peers_; }

 private:
  static std::size_t index(TopicId t) { return static_cast<std::size_t>(t); }
  void destroy() noexcept;  // with mutex_ held exclusively (or during construction)

  // The participant's lease for an endpoint with this liveliness (MANUAL_BY_TOPIC only).
  std::optional<double> lease_for(const eprosima::fastdds::dds::LivelinessQosPolicy& l) const {
    return l.kind == eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS
               ? options_.liveliness_lease_s
               : std::nullopt;
  }
  // With static endpoint discovery: the user id of an endpoint on topic, after checking that
  // the file describes it (throws std::runtime_error naming the endpoint otherwise).
  std::int16_t described_user_id(TopicId topic, bool writer) const;
  struct DirectoryListener;  // feeds peers_ from Fast DDS's participant discovery
  ParticipantOptions options_;
  std::shared_ptr<PeerDirectory> peers_;
  std::unique_ptr<DirectoryListener> listener_;  // outlives participant_ (deleted in destroy())
  std::set<std::int16_t> described_;  // the user ids the static file gives this participant
  std::vector<std::shared_ptr<DatagramShimDescriptor>> shims_;
  LoadedProfiles profiles_;
  std::string name_;
  std::string guid_;
  mutable std::shared_mutex mutex_;
  bool closed_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::array<eprosima::fastdds::dds::Topic*, kTopicCount> topics_{};
  std::array<std::string, kTopicCount> topic_names_;
  // With a profile whose user traffic goes to a multicast group (kLoopbackProfile): that group,
  // port filled in, for every reader; empty otherwise (see reader_qos in participant.cpp).
  eprosima::fastdds::rtps::LocatorList reader_multicast_;
};

}  // namespace detail
}  // namespace skein::transport
