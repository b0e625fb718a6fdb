#include "skein/transport/participant.hpp"

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fastdds/rtps/common/PortParameters.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastrtps/utils/IPLocator.h>

#include "skein/transport/checked_type.hpp"
#include "skein/transport/static_edp.hpp"
#include "skein/transport/topic_traits.hpp"

namespace skein::transport {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string participant_name(const std::string& role, std::uint32_t id) {
  return "skein/" + role + "/" + std::to_string(id);
}

namespace {

// The domain's user multicast port under these port parameters (RTPS: PB + DG·domain + d2).
int user_multicast_port(const eprosima::fastrtps::rtps::PortParameters& p, int domain) {
  return p.portBase + p.domainIDGain * domain + p.offsetd2;
}

}  // namespace

PortPlan port_plan(int domain, int participant_id) {
  if (participant_id < 0 || participant_id > kMaxParticipantId) {
    throw std::invalid_argument("participant id must be in 0.." +
                                std::to_string(kMaxParticipantId) + ", got " +
                                std::to_string(participant_id));
  }
  const eprosima::fastrtps::rtps::PortParameters p;  // the RTPS defaults the profiles keep
  const int base = p.portBase + p.domainIDGain * domain;
  PortPlan plan;
  plan.discovery_multicast = base + p.offsetd0;
  plan.user_multicast = user_multicast_port(p, domain);
  plan.discovery_unicast = base + p.offsetd1 + p.participantIDGain * participant_id;
  plan.user_unicast = base + p.offsetd3 + p.participantIDGain * participant_id;
  if (plan.user_unicast >= kFirstEphemeralPort) {
    throw std::invalid_argument(
        "participant id " + std::to_string(participant_id) + " on domain " +
        std::to_string(domain) + " would listen on UDP port " + std::to_string(plan.user_unicast) +
        ", among the kernel's ephemeral ports (from " + std::to_string(kFirstEphemeralPort) +
        "): use a lower domain id or fewer processes");
  }
  return plan;
}

namespace detail {

namespace {

bool ok(const ReturnCode_t& rc) { return rc == ReturnCode_t::RETCODE_OK; }

template <class Msg>
void register_type(dds::DomainParticipant* p, std::string& type_name) {
  dds::TypeSupport type(new CheckedPubSubType<typename TopicTraits<Msg>::PubSubType>());
  type_name = type.get_type_name();
  const ReturnCode_t rc = type.register_type(p);
  if (!ok(rc)) {
    throw std::runtime_error("cannot register type " + type_name + ": " + to_string(rc));
  }
}

template <class Qos>
void apply_timing(Qos& qos, const std::optional<double>& lease_s,
                  const std::optional<double>& deadline_s) {
  if (lease_s) {
    if (!(*lease_s > 0.0)) {
      throw std::invalid_argument("liveliness_lease_s must be > 0, got " +
                                  std::to_string(*lease_s));
    }
    qos.liveliness().lease_duration = duration_from_seconds(*lease_s);
  }
  if (deadline_s) {
    qos.deadline().period = duration_from_seconds(*deadline_s);  // ≤ 0: none
  }
}

void check_instances(TopicId topic, bool keyed, std::size_t max_instances) {
  if (!keyed) {
    return;
  }
  if (max_instances == 0 || max_instances > kMaxInstancesLimit) {
    throw std::invalid_argument(std::string(transport::topic_name(topic)) +
                                ": max_instances must be in 1.." +
                                std::to_string(kMaxInstancesLimit) +
                                " (set it from the swarm size: Fast DDS keeps only "
                                "10 instances by default and silently drops the rest), got " +
                                std::to_string(max_instances));
  }
}

// The explicit participant ids in use in this process, per domain, with the participant's name.
// Fast DDS 2.9 refuses a second participant with the same id, but the failed creation leaves the
// factory so that deleting the first one crashes (seen: a segfault in delete_contained_entities).
class ExplicitIds {
 public:
  static void claim(int domain, int id, const std::string& name) {
    const std::lock_guard<std::mutex> lock(mutex());
    const auto [it, inserted] = in_use().try_emplace({domain, id}, name);
    if (!inserted) {
      throw std::runtime_error("cannot create participant " + name + ": participant id " +
                               std::to_string(id) + " on domain " + std::to_string(domain) +
                               " is already " + it->second + "'s in this process");
    }
  }
  static void release(int domain, int id) {
    const std::lock_guard<std::mutex> lock(mutex());
    in_use().erase({domain, id});
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<std::pair<int, int>, std::string>& in_use() {
    static std::map<std::pair<int, int>, std::string> m;
    return m;
  }
};

}  // namespace

// Only participant discovery: with StatusMask::none() every endpoint status still goes to the
// endpoint's own listener.
struct ParticipantCore::DirectoryListener : dds::DomainParticipantListener {
  explicit DirectoryListener(std::shared_ptr<PeerDirectory> d)
      : dir(std::move(d)), self(dir->join()) {}
  void on_participant_discovery(
      dds::DomainParticipant* /*participant*/,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string guid = to_string(info.info.m_guid);
    if (info.status == Info::DISCOVERED_PARTICIPANT) {
      dir->discovered(self, guid);
    } else if (info.status == Info::REMOVED_PARTICIPANT ||
               info.status == Info::DROPPED_PARTICIPANT) {
      dir->removed(self, guid, PeerDirectory::Clock::now());
    }
  }
  std::shared_ptr<PeerDirectory> dir;
  PeerDirectory::Observer self;
};

ParticipantCore::ParticipantCore(ParticipantOptions options) : options_(std::move(options)) {
  if (options_.domain_id < kMinDomainId || options_.domain_id > kMaxDomainId) {
    throw std::invalid_argument("domain id must be in " + std::to_string(kMinDomainId) + ".." +
                                std::to_string(kMaxDomainId) + " (from ~102 Fast DDS ports " +
                                "collide with ephemeral ones), got " +
                                std::to_string(options_.domain_id));
  }
  if (options_.role.empty()) {
    throw std::invalid_argument("participant role must not be empty");
  }
  name_ = participant_name(options_.role, options_.id);
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    topic_names_[i] =
        std::string(transport::topic_name(static_cast<TopicId>(i))) + options_.topic_suffix;
  }
  profiles_ = load_profiles(options_.profiles_file);

  dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pqos;
  ReturnCode_t rc = factory->get_participant_qos_from_profile(options_.profile, pqos);
  if (!ok(rc)) {
    throw std::runtime_error("no participant profile '" + options_.profile + "' in " +
                             profiles_.file + " (" + to_string(rc) + ")");
  }
  pqos.name(name_);
  if (options_.participant_id) {
    (void)port_plan(options_.domain_id, *options_.participant_id);  // throws when out of range
    pqos.wire_protocol().participant_id = *options_.participant_id;
  }
  // A profile that sends user data to a multicast group gives each reader that group as its
  // only locator, and each writer the participant's unicast locator as well. So a writer sends
  // one datagram to all its readers, while a reader's acknowledgements go to the writer alone:
  // with the group as the writer's only locator too, every participant received every reader's
  // ACKNACK to every writer (80 % of all receptions with 16 agents, growing as N³). Readers
  // cannot keep a unicast locator beside the group: a Fast DDS 2.9 writer sends its first
  // heartbeat to a new reader's unicast locator without opening a channel to it first, and
  // Debian's build (with the statistics module and assertions) aborts there
  // (OutputTrafficManager.hpp:87, `it != collection_.end()`).
  for (eprosima::fastrtps::rtps::Locator_t loc :
       pqos.wire_protocol().default_multicast_locator_list) {
    if (loc.port == 0) {  // as Fast DDS fills it in: the profile's port parameters
      loc.port = static_cast<std::uint32_t>(
          user_multicast_port(pqos.wire_protocol().port, options_.domain_id));
    }
    reader_multicast_.push_back(loc);
  }
  if (options_.discovery_server) {
    detail::make_client(pqos, *options_.discovery_server);  // Fast DDS then ignores the variable
  } else if (pqos.wire_protocol().builtin.discovery_config.discoveryProtocol ==
             eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE) {
    check_no_ros_discovery_server();
  }
  if (options_.datagram_draw) {
    // The DDS-level link: each of the profile's transports under a shim with the draws.
    for (auto& t : pqos.transport().user_transports) {
      auto shim = std::make_shared<DatagramShimDescriptor>(t, options_.datagram_draw);
      shims_.push_back(shim);
      t = shim;
    }
    if (shims_.empty()) {
      throw std::invalid_argument("participant profile '" + options_.profile +
                                  "' has no user transport for the DDS-level link to wrap");
    }
  }
  if (options_.unicast_discovery_ids > 0) {
    // No multicast discovery locator, one unicast one (port 0: Fast DDS gives it the participant
    // id's discovery port), and the port plan's discovery ports as the initial peers.
    auto& b = pqos.wire_protocol().builtin;
    b.metatrafficMulticastLocatorList.clear();
    b.metatrafficUnicastLocatorList.clear();
    b.initialPeersList.clear();
    eprosima::fastrtps::rtps::Locator_t own;
    own.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(own, 127, 0, 0, 1);
    own.port = 0;
    b.metatrafficUnicastLocatorList.push_back(own);
    for (int i = 0; i < options_.unicast_discovery_ids; ++i) {
      eprosima::fastrtps::rtps::Locator_t peer = own;
      peer.port = static_cast<std::uint32_t>(port_plan(options_.domain_id, i).discovery_unicast);
      b.initialPeersList.push_back(peer);
    }
  }
  if (!options_.static_edp_file.empty()) {
    if (!options_.participant_id || options_.discovery_server ||
        !options_.security_properties.empty()) {
      throw std::invalid_argument("static endpoint discovery (" + options_.static_edp_file +
                                  ") needs a fixed participant "
                                  "id, and works with neither a Discovery Server nor DDS Security");
    }
    // One receive thread for discovery: Fast DDS 2.9.1's EDPStatic reads a remote participant's
    // endpoint list while another receive thread replaces it with a newer announcement's, and
    // crashes (strlen in EDPStatic::assignRemoteEndpoints: 2 of 12 runs of 8 processes with
    // multicast and unicast discovery, none in 12 with unicast alone).
    if (options_.unicast_discovery_ids == 0) {
      throw std::invalid_argument("static endpoint discovery (" + options_.static_edp_file +
                                  ") needs discovery by unicast (unicast_discovery_ids > 0)");
    }
    described_ = described_user_ids(options_.static_edp_file, name_);  // throws
    auto& d = pqos.wire_protocol().builtin.discovery_config;
    d.use_SIMPLE_EndpointDiscoveryProtocol = false;
    d.use_STATIC_EndpointDiscoveryProtocol = true;
    d.static_edp_xml_config(("file://" + options_.static_edp_file).c_str());
    // Announcements list each endpoint as "EDS_WA_<user id>" instead of
    // "eProsimaEDPStatic_Writer_ALIVE_ID_<user id>": smaller participant announcements.
    pqos.properties().properties().emplace_back("dds.discovery.static_edp.exchange_format",
                                                "v1_Reduced");
  }
  for (const auto& [name, value] : options_.security_properties) {
    pqos.properties().properties().emplace_back(name, value);
  }
  if (options_.participant_id) {
    ExplicitIds::claim(options_.domain_id, *options_.participant_id, name_);
  }
  peers_ = options_.peers ? options_.peers : std::make_shared<PeerDirectory>();
  listener_ = std::make_unique<DirectoryListener>(peers_);
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(options_.domain_id), pqos,
                                             listener_.get(), dds::StatusMask::none());
  if (participant_ == nullptr) {
    if (options_.participant_id) {
      ExplicitIds::release(options_.domain_id, *options_.participant_id);
    }
    throw std::runtime_error("cannot create participant " + name_ + " on domain " +
                             std::to_string(options_.domain_id) + " with profile '" +
                             options_.profile + "'" +
                             (options_.security_properties.empty()
                                  ? std::string()
                                  : ": DDS Security refused its identity, governance or "
                                    "permissions (Fast DDS's log above says which)"));
  }
  try {
    guid_ = to_string(participant_->guid());
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT, nullptr,
                                                dds::StatusMask::none());
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT, nullptr,
                                                  dds::StatusMask::none());
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw std::runtime_error("cannot create the publisher and subscriber of " + name_);
    }
    std::array<std::string, kTopicCount> type_names;
    register_type<msg::AgentState>(participant_, type_names[index(TopicId::kAgentState)]);
    register_type<msg::RadarTrack>(participant_, type_names[index(TopicId::kRadarTrack)]);
    register_type<msg::GroupDecision>(participant_, type_names[index(TopicId::kGroupDecision)]);
    register_type<msg::Event>(participant_, type_names[index(TopicId::kEvent)]);
    for (std::size_t i = 0; i < kTopicCount; ++i) {
      topics_[i] = participant_->create_topic(
          topic_names_[i], type_names[i], dds::TOPIC_QOS_DEFAULT, nullptr, dds::StatusMask::none());
      if (topics_[i] == nullptr) {
        throw std::runtime_error("cannot create topic '" + topic_names_[i] + "' of type " +
                                 type_names[i]);
      }
    }
  } catch (...) {
    destroy();
    throw;
  }
}

ParticipantCore::~ParticipantCore() { close(); }

std::int16_t ParticipantCore::described_user_id(TopicId topic, bool writer) const {
  const std::int16_t id = static_user_id(*options_.participant_id, {topic, writer});
  if (described_.count(id) == 0) {
    throw std::runtime_error(
        name_ + ": its " + (writer ? "writer" : "reader") + " on " + topic_names_[index(topic)] +
        " is not in the static endpoint discovery file " + options_.static_edp_file +
        ", so no other participant would ever match it");
  }
  return id;
}

std::optional<DatagramCounts> ParticipantCore::datagram_counts() const {
  if (shims_.empty()) {
    return std::nullopt;
  }
  DatagramCounts sum;
  for (const auto& shim : shims_) {
    const DatagramCounts c = shim->counts();
    sum.received += c.received;
    sum.dropped += c.dropped;
    sum.delayed += c.delayed;
  }
  return sum;
}

dds::DomainParticipantQos ParticipantCore::participant_qos() const {
  const std::shared_lock<std::shared_mutex> lock(mutex_);
  dds::DomainParticipantQos qos;
  if (participant_ != nullptr) {
    const ReturnCode_t rc = participant_->get_qos(qos);
    if (!ok(rc)) {
      throw std::runtime_error(name_ + ": get_qos failed: " + to_string(rc));
    }
  }
  return qos;
}

void ParticipantCore::close() noexcept {
  const std::unique_lock<std::shared_mutex> lock(mutex_);
  destroy();
}

void ParticipantCore::destroy() noexcept {
  if (closed_) {
    return;
  }
  closed_ = true;
  if (participant_ == nullptr) {
    return;
  }
  ReturnCode_t rc = participant_->delete_contained_entities();
  if (!ok(rc)) {
    report(options_.on_error, name_ + ": delete_contained_entities failed: " + to_string(rc));
  }
  rc = dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  if (!ok(rc)) {
    report(options_.on_error, name_ + ": delete_participant failed: " + to_string(rc));
    // Still alive, it may call its listener: leave it to the process's end, and what it
    // discovered in the directory.
    static_cast<void>(listener_.release());
  } else if (listener_) {  // no callback comes any more
    peers_->closed(listener_->self, PeerDirectory::Clock::now());
  }
  participant_ = nullptr;
  if (options_.participant_id) {
    ExplicitIds::release(options_.domain_id, *options_.participant_id);
  }
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.fill(nullptr);
}

dds::DataWriterQos ParticipantCore::writer_qos(TopicId topic, bool keyed,
                                               const WriterOptions& options) const {
  check_instances(topic, keyed, options.max_instances);
  const std::string profile =
      options.profile.empty() ? std::string(writer_profile(topic)) : options.profile;
  const std::shared_lock<std::shared_mutex> lock(mutex_);
  if (closed_) {
    throw std::runtime_error(name_ + " is closed: no writer on " + topic_name(topic));
  }
  dds::DataWriterQos qos;
  const ReturnCode_t rc = publisher_->get_datawriter_qos_from_profile(profile, qos);
  if (!ok(rc)) {
    throw std::runtime_error("no data writer profile '" + profile + "' in " + profiles_.file +
                             " (" + to_string(rc) + ")");
  }
  apply_timing(qos, lease_for(qos.liveliness()), options.deadline_s);
  if (options.heartbeat_period_s) {
    if (!(*options.heartbeat_period_s > 0.0)) {
      throw std::invalid_argument("heartbeat_period_s must be > 0, got " +
                                  std::to_string(*options.heartbeat_period_s));
    }
    qos.reliable_writer_qos().times.heartbeatPeriod =
        duration_from_seconds(*options.heartbeat_period_s);
  }
  if (keyed) {
    size_resource_limits(qos.history(), qos.resource_limits(), options.max_instances);
  }
  if (!options_.static_edp_file.empty()) {
    qos.endpoint().user_defined_id = described_user_id(topic, true);
  }
  return qos;
}

dds::DataWriter* ParticipantCore::create_writer(TopicId topic, bool keyed,
                                                const WriterOptions& options,
                                                dds::DataWriterListener* listener,
                                                const dds::StatusMask& mask) {
  const dds::DataWriterQos qos = writer_qos(topic, keyed, options);
  const std::unique_lock<std::shared_mutex> lock(mutex_);
  if (closed_) {
    throw std::runtime_error(name_ + " is closed: cannot create a writer on " + topic_name(topic));
  }
  dds::DataWriter* w = publisher_->create_datawriter(topics_[index(topic)], qos, listener, mask);
  if (w == nullptr) {
    throw std::runtime_error(
        "cannot create a writer on " + topic_name(topic) + " (inconsistent QoS? profile '" +
        (options.profile.empty() ? std::string(writer_profile(topic)) : options.profile) + "')");
  }
  return w;
}

dds::DataReaderQos ParticipantCore::reader_qos(TopicId topic, bool keyed,
                                               const ReaderOptions& options) const {
  check_instances(topic, keyed, options.max_instances);
  const std::string profile =
      options.profile.empty() ? std::string(reader_profile(topic)) : options.profile;
  const std::shared_lock<std::shared_mutex> lock(mutex_);
  if (closed_) {
    throw std::runtime_error(name_ + " is closed: no reader on " + topic_name(topic));
  }
  dds::DataReaderQos qos;
  const ReturnCode_t rc = subscriber_->get_datareader_qos_from_profile(profile, qos);
  if (!ok(rc)) {
    throw std::runtime_error("no data reader profile '" + profile + "' in " + profiles_.file +
                             " (" + to_string(rc) + ")");
  }
  apply_timing(qos, lease_for(qos.liveliness()), options.deadline_s);
  if (keyed) {
    size_resource_limits(qos.history(), qos.resource_limits(), options.max_instances);
  }
  if (!reader_multicast_.empty() && qos.endpoint().unicast_locator_list.empty() &&
      qos.endpoint().multicast_locator_list.empty()) {
    qos.endpoint().multicast_locator_list = reader_multicast_;  // see the constructor
  }
  if (!options_.static_edp_file.empty()) {
    qos.endpoint().user_defined_id = described_user_id(topic, false);
  }
  return qos;
}

dds::DataReader* ParticipantCore::create_reader(TopicId topic, bool keyed,
                                                const ReaderOptions& options,
                                                dds::DataReaderListener* listener,
                                                const dds::StatusMask& mask) {
  const dds::DataReaderQos qos = reader_qos(topic, keyed, options);
  const std::unique_lock<std::shared_mutex> lock(mutex_);
  if (closed_) {
    throw std::runtime_error(name_ + " is closed: cannot create a reader on " + topic_name(topic));
  }
  dds::DataReader* r = subscriber_->create_datareader(topics_[index(topic)], qos, listener, mask);
  if (r == nullptr) {
    throw std::runtime_error(
        "cannot create a reader on " + topic_name(topic) + " (inconsistent QoS? profile '" +
        (options.profile.empty() ? std::string(reader_profile(topic)) : options.profile) + "')");
  }
  return r;
}

void ParticipantCore::delete_writer(dds::DataWriter* writer) noexcept {
  const std::unique_lock<std::shared_mutex> lock(mutex_);
  if (closed_ || writer == nullptr) {
    return;  // close() deleted it with everything else
  }
  const ReturnCode_t rc = publisher_->delete_datawriter(writer);
  if (!ok(rc)) {
    report(options_.on_error, name_ + ": delete_datawriter failed: " + to_string(rc));
  }
}

void ParticipantCore::delete_reader(dds::DataReader* reader) noexcept {
  const std::unique_lock<std::shared_mutex> lock(mutex_);
  if (closed_ || reader == nullptr) {
    return;
  }
  const ReturnCode_t rc = subscriber_->delete_datareader(reader);
  if (!ok(rc)) {
    report(options_.on_error, name_ + ": delete_datareader failed: " + to_string(rc));
  }
}

}  // namespace detail
}  // namespace skein::transport
