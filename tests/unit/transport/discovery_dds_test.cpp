// In-process DDS tests of the Discovery Server (discovery.hpp), on the UDP loopback profile:
// clients of a DiscoveryServer match through it; the probe tells a server from none; a stray
// ROS_DISCOVERY_SERVER refuses simple participants but not clients. Domain 59 (the discovery
// tests' own) with a server port no other test of it uses; clients talk to their server only.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "skein/transport/discovery.hpp"
#include "skein/transport/participant.hpp"
#include "skein/transport/wire.hpp"

namespace skein::transport {
namespace {

using namespace std::chrono_literals;

constexpr int kDiscoveryDomain = 59;
// 7409 and 7404 + 250·59: in domain 59's gap, beside the process test's 7405..7408.
const ServerAddress kServerAt{"127.0.0.1", static_cast<std::uint16_t>(7409 + 250 * 59)};
const ServerAddress kNobodyAt{"127.0.0.1", static_cast<std::uint16_t>(7404 + 250 * 59)};

ParticipantOptions client(std::uint32_t id, const std::string& tag) {
  ParticipantOptions o;
  o.domain_id = kDiscoveryDomain;
  o.profile = std::string(kLoopbackProfile);
  o.role = "test";
  o.id = id;
  o.topic_suffix = "_" + std::to_string(::getpid()) + "_" + tag;
  o.discovery_server = kServerAt;
  return o;
}

TEST(DiscoveryServerDds, GivenAServerWhenTwoClientsPublishThenTheyMatchThroughIt) {
  const DiscoveryServer server(kDiscoveryDomain, std::string(kLoopbackProfile), kServerAt);
  Participant pub(client(1, "match"));
  Participant sub(client(2, "match"));
  auto writer = pub.make_writer<msg::Event>({});
  auto reader = sub.make_reader<msg::Event>({});
  ASSERT_TRUE(writer.wait_matched(1, 10s));
  ASSERT_TRUE(reader.wait_matched(1, 10s));
  EXPECT_GE(server.clients(), 2) << "the clients matched, but not through this server";
  EXPECT_TRUE(
      discovery_server_answers(kDiscoveryDomain, std::string(kLoopbackProfile), kServerAt, 5000ms));
}

TEST(DiscoveryServerDds, GivenNoServerThereWhenProbedThenItDoesNotAnswer) {
  EXPECT_FALSE(
      discovery_server_answers(kDiscoveryDomain, std::string(kLoopbackProfile), kNobodyAt, 1000ms));
}

TEST(DiscoveryServerDds, GivenRosDiscoveryServerSetThenASimpleParticipantIsRefusedAClientIsNot) {
  ::setenv("ROS_DISCOVERY_SERVER", kServerAt.text().c_str(), 1);
  ParticipantOptions simple = client(3, "ros");
  simple.discovery_server.reset();
  EXPECT_THROW(Participant{simple}, std::invalid_argument);
  EXPECT_NO_THROW(Participant{client(4, "ros")});
  ::unsetenv("ROS_DISCOVERY_SERVER");
}

}  // namespace
}  // namespace skein::transport
