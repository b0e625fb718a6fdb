// How Skein's participants find each other (docs/distributed.md#discovery---discovery).
//
//   simple   Fast DDS's simple discovery: every participant announces itself by multicast
//            (the default; nothing to run).
//   server   every participant is a Fast DDS Discovery Server CLIENT of one SERVER at IP:PORT,
//            the only one it sends discovery traffic to. The server is either DiscoveryServer
//            below (what `skein run --discovery server` starts inside the launcher) or Fast DDS's
//            own `fast-discovery-server -i 0 -l IP -p PORT` (Debian's fastdds-tools): Skein's
//            clients expect the GUID prefix of server id 0, the tool's default
//            (44.53.00.5f.45.50.52.4f.53.49.4d.41).
//
// Fast DDS 2.9 turns a SIMPLE participant into a client of the servers in the environment
// variable ROS_DISCOVERY_SERVER (also read from the JSON file FASTDDS_ENVIRONMENT_FILE names).
// Skein never lets it: a participant built for simple discovery while it is set is refused
// (check_no_ros_discovery_server), and clients and servers are configured in code, which Fast DDS
// gives priority over the variable.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantQos;
}  // namespace eprosima::fastdds::dds

namespace skein::transport {

// A Discovery Server's IPv4 address and UDP port.
struct ServerAddress {
  std::string ip;  // dotted quad, "10.77.118.9"
  std::uint16_t port = 0;
  std::string text() const { return ip + ":" + std::to_string(port); }
  bool operator==(const ServerAddress&) const = default;
};

// "IP:PORT": an IPv4 address in dotted-quad form (no host names: each process would resolve them
// on its own) and a port in 1..65535. Throws std::invalid_argument naming the text and what is
// wrong with it.
ServerAddress parse_server_address(const std::string& text);

// The port of the server `skein run --discovery server` starts for domain D: 7405 + 250·D, in the
// gap of domain D's RTPS port block that no participant of any domain uses (multicast ports are
// 7400/7401 + 250·D, unicast ones 7410/7411 + 250·D + 2·participant id).
std::uint16_t default_server_port(int domain);

// Throws std::invalid_argument when ROS_DISCOVERY_SERVER is set and not empty (in the
// environment, or in the file FASTDDS_ENVIRONMENT_FILE names): Fast DDS 2.9 would make a
// participant meant for simple discovery a client of those servers. The message names the value
// and what to do instead.
void check_no_ros_discovery_server();

namespace detail {
// Makes qos a CLIENT of the server at `server` (server id 0's GUID prefix).
void make_client(eprosima::fastdds::dds::DomainParticipantQos& qos, const ServerAddress& server);
}  // namespace detail

// A Discovery Server SERVER participant on `domain` (RAII, construct or throw), listening for its
// clients at `address`, with the transports of the participant profile `profile` (so the
// loopback profile keeps it on 127.0.0.1). It relays every client's participant and endpoint
// announcements to the clients that need them; it has no topics of its own.
class DiscoveryServer {
 public:
  // Throws std::runtime_error when Fast DDS cannot create it (the port is taken, say), naming the
  // address.
  DiscoveryServer(int domain, const std::string& profile, const ServerAddress& address);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;
  DiscoveryServer(DiscoveryServer&&) = delete;
  DiscoveryServer& operator=(DiscoveryServer&&) = delete;

  const ServerAddress& address() const { return address_; }
  // Participants it has discovered so far (its clients), counted by its listener.
  int clients() const;

 private:
  struct Listener;
  ServerAddress address_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

// Whether a Discovery Server with server id 0's GUID prefix answers at `address` on `domain`
// within `timeout`: a short-lived client participant (profile `profile`) waits to discover it.
// false when nothing answered. Throws std::runtime_error when the client cannot be created.
bool discovery_server_answers(int domain, const std::string& profile, const ServerAddress& address,
                              std::chrono::milliseconds timeout);

}  // namespace skein::transport
