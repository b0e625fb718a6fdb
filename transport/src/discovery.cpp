#include "skein/transport/discovery.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastrtps/utils/IPLocator.h>

#include "skein/transport/dds_util.hpp"
#include "skein/transport/qos_profiles.hpp"

namespace skein::transport {

namespace dds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Fast DDS's server id 0: the GUID prefix of `fast-discovery-server -i 0`.
frtps::GuidPrefix_t server_prefix() {
  frtps::GuidPrefix_t prefix;
  if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, prefix)) {
    throw std::runtime_error("Fast DDS gave no GUID prefix for Discovery Server id 0");
  }
  return prefix;
}

frtps::Locator_t locator_of(const ServerAddress& a) {
  frtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  if (!frtps::IPLocator::setIPv4(loc, a.ip) || !frtps::IPLocator::setPhysicalPort(loc, a.port)) {
    throw std::invalid_argument("Discovery Server address " + a.text() + ": not an IPv4 locator");
  }
  return loc;
}

dds::DomainParticipantQos profile_qos(const std::string& profile) {
  load_profiles();
  dds::DomainParticipantQos qos;
  const ReturnCode_t rc =
      dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(profile, qos);
  if (rc != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no participant profile '" + profile + "' (" + detail::to_string(rc) +
                             ")");
  }
  return qos;
}

std::string env_value(const char* name) {
  const char* v = std::getenv(name);  // NOLINT(concurrency-mt-unsafe): read at setup
  return v == nullptr ? std::string{} : std::string{v};
}

}  // namespace

ServerAddress parse_server_address(const std::string& text) {
  const auto bad = [&text](const std::string& why) {
    return std::invalid_argument("Discovery Server address '" + text + "': " + why +
                                 " (expected IPv4:PORT, e.g. 192.168.1.10:11811)");
  };
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) {
    throw bad("no port");
  }
  ServerAddress a;
  a.ip = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  int octets = 0;
  std::size_t at = 0;
  while (at <= a.ip.size()) {
    const std::size_t dot = std::min(a.ip.find('.', at), a.ip.size());
    const std::string part = a.ip.substr(at, dot - at);
    if (part.empty() || part.size() > 3 ||
        part.find_first_not_of("0123456789") != std::string::npos || std::stoi(part) > 255) {
      throw bad("'" + a.ip + "' is not an IPv4 address in dotted-quad form");
    }
    ++octets;
    at = dot + 1;
  }
  if (octets != 4) {
    throw bad("'" + a.ip + "' is not an IPv4 address in dotted-quad form");
  }
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) < 1 ||
      std::stoi(port) > 65535) {
    throw bad("port '" + port + "' is not in 1..65535");
  }
  a.port = static_cast<std::uint16_t>(std::stoi(port));
  return a;
}

std::uint16_t default_server_port(int domain) {
  return static_cast<std::uint16_t>(7405 + 250 * domain);
}

void check_no_ros_discovery_server() {
  const std::string value = env_value("ROS_DISCOVERY_SERVER");
  std::string where = "ROS_DISCOVERY_SERVER=" + value;
  bool set = !value.empty();
  const std::string file = env_value("FASTDDS_ENVIRONMENT_FILE");
  if (!set && !file.empty()) {
    std::ifstream in(file);
    const std::string content((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    set = content.find("ROS_DISCOVERY_SERVER") != std::string::npos;
    where = "ROS_DISCOVERY_SERVER in FASTDDS_ENVIRONMENT_FILE=" + file;
  }
  if (set) {
    throw std::invalid_argument(
        where +
        " would make Fast DDS turn this participant into a Discovery Server client instead of "
        "using simple discovery: Skein ignores no such setting silently. Unset it, or use "
        "--discovery server=IP:PORT (SKEIN_DISCOVERY)");
  }
}

namespace detail {

// Counts the participants discovered (a server's clients; a client's server).
struct DiscoveryCounter : dds::DomainParticipantListener {
  explicit DiscoveryCounter(frtps::GuidPrefix_t watch = frtps::GuidPrefix_t::unknown())
      : watch_(watch) {}
  void on_participant_discovery(dds::DomainParticipant* /*participant*/,
                                frtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      return;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    seen_watched_ = seen_watched_ || info.info.m_guid.guidPrefix == watch_;
    cv_.notify_all();
  }
  bool wait_for_watched(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [this] { return seen_watched_; });
  }
  int count() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  frtps::GuidPrefix_t watch_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  int count_ = 0;
  bool seen_watched_ = false;
};

void make_client(dds::DomainParticipantQos& qos, const ServerAddress& server) {
  auto& dc = qos.wire_protocol().builtin.discovery_config;
  dc.discoveryProtocol = frtps::DiscoveryProtocol_t::CLIENT;
  eprosima::fastdds::rtps::RemoteServerAttributes remote;
  remote.guidPrefix = server_prefix();
  remote.metatrafficUnicastLocatorList.push_back(locator_of(server));
  dc.m_DiscoveryServers.clear();
  dc.m_DiscoveryServers.push_back(remote);
}

}  // namespace detail

struct DiscoveryServer::Listener : detail::DiscoveryCounter {};

DiscoveryServer::DiscoveryServer(int domain, const std::string& profile,
                                 const ServerAddress& address)
    : address_(address), listener_(std::make_unique<Listener>()) {
  dds::DomainParticipantQos qos = profile_qos(profile);
  qos.name("skein/discovery-server/0");
  qos.wire_protocol().prefix = server_prefix();
  qos.wire_protocol().builtin.discovery_config.discoveryProtocol =
      frtps::DiscoveryProtocol_t::SERVER;
  qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers.clear();
  auto& meta = qos.wire_protocol().builtin.metatrafficUnicastLocatorList;
  meta.clear();
  meta.push_back(locator_of(address));
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(domain), qos, listener_.get(), dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot start the Discovery Server at " + address.text() +
                             " (domain " + std::to_string(domain) + ", profile '" + profile +
                             "'): is the port taken, or the address not this host's?");
  }
}

DiscoveryServer::~DiscoveryServer() {
  if (participant_ != nullptr) {
    const ReturnCode_t rc =
        dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    if (rc != ReturnCode_t::RETCODE_OK) {
      error_to_stderr("Discovery Server at " + address_.text() +
                      ": delete_participant failed: " + detail::to_string(rc));
    }
  }
}

int DiscoveryServer::clients() const { return listener_->count(); }

bool discovery_server_answers(int domain, const std::string& profile, const ServerAddress& address,
                              std::chrono::milliseconds timeout) {
  dds::DomainParticipantQos qos = profile_qos(profile);
  qos.name("skein/discovery-probe/0");
  detail::make_client(qos, address);
  detail::DiscoveryCounter listener(server_prefix());
  dds::DomainParticipant* p = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(domain), qos, &listener, dds::StatusMask::none());
  if (p == nullptr) {
    throw std::runtime_error(
        "cannot create a client participant to reach the Discovery Server at " + address.text());
  }
  const bool answered = listener.wait_for_watched(timeout);
  const ReturnCode_t rc = dds::DomainParticipantFactory::get_instance()->delete_participant(p);
  if (rc != ReturnCode_t::RETCODE_OK) {
    error_to_stderr("discovery probe: delete_participant failed: " + detail::to_string(rc));
  }
  return answered;
}

}  // namespace skein::transport
