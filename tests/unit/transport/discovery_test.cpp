// The Discovery Server settings without DDS entities: the address a user gives, the port a run's
// own server takes, and the refusal of a stray ROS_DISCOVERY_SERVER.
#include "skein/transport/discovery.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace skein::transport {
namespace {

// Sets (or, with nullopt, unsets) a variable for the scope; restores what was there.
class DiscoveryEnv {
 public:
  DiscoveryEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name); old != nullptr) {
      old_ = old;
    }
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~DiscoveryEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  DiscoveryEnv(const DiscoveryEnv&) = delete;
  DiscoveryEnv& operator=(const DiscoveryEnv&) = delete;
  DiscoveryEnv(DiscoveryEnv&&) = delete;
  DiscoveryEnv& operator=(DiscoveryEnv&&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string message_of(const std::string& text) {
  try {
    parse_server_address(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ServerAddress, GivenIpv4AndPortWhenParsedThenBothKept) {
  const ServerAddress a = parse_server_address("10.77.118.9:7405");
  EXPECT_EQ(a.ip, "10.77.118.9");
  EXPECT_EQ(a.port, 7405);
  EXPECT_EQ(a.text(), "10.77.118.9:7405");
  EXPECT_EQ(parse_server_address("127.0.0.1:65535").port, 65535);
}

TEST(ServerAddress, GivenIllFormedTextWhenParsedThenRefusedNamingWhatIsWrong) {
  EXPECT_NE(message_of("127.0.0.1").find("no port"), std::string::npos);
  EXPECT_NE(message_of("127.0.0.1:").find("port '' is not in 1..65535"), std::string::npos);
  EXPECT_NE(message_of("127.0.0.1:0").find("port '0'"), std::string::npos);
  EXPECT_NE(message_of("127.0.0.1:65536").find("port '65536'"), std::string::npos);
  EXPECT_NE(message_of("127.0.0.1:80x").find("port '80x'"), std::string::npos);
  for (const char* ip : {"localhost:11811", "10.0.0:11811", "10.0.0.256:11811", "10.0.0.1.2:1",
                         ":11811", "10..0.1:11811", "[::1]:11811"}) {
    const std::string m = message_of(ip);
    EXPECT_NE(m.find("not an IPv4 address"), std::string::npos) << ip << ": " << m;
    EXPECT_NE(m.find(ip), std::string::npos) << "the message names the text: " << m;
  }
}

TEST(ServerAddress, GivenADomainThenItsServerPortIsInTheGapOfItsPortBlock) {
  for (int d = 0; d <= 101; ++d) {
    const int port = default_server_port(d);
    EXPECT_EQ(port, 7405 + 250 * d);
    // Never a port of a participant of any domain: multicast 7400/7401 + 250·D, unicast from
    // 7410 + 250·D up, two per participant id (ids < 100).
    EXPECT_GT(port, 7401 + 250 * d);
    EXPECT_LT(port, 7410 + 250 * d);
    EXPECT_GT(port, 7411 + 250 * (d - 1) + 2 * 99);
  }
}

TEST(RosDiscoveryServer, GivenItIsSetWhenCheckedThenRefusedNamingTheValue) {
  const DiscoveryEnv file("FASTDDS_ENVIRONMENT_FILE", std::nullopt);
  {
    const DiscoveryEnv unset("ROS_DISCOVERY_SERVER", std::nullopt);
    EXPECT_NO_THROW(check_no_ros_discovery_server());
  }
  {
    const DiscoveryEnv empty("ROS_DISCOVERY_SERVER", "");
    EXPECT_NO_THROW(check_no_ros_discovery_server());
  }
  const DiscoveryEnv set("ROS_DISCOVERY_SERVER", "192.168.1.2:11811");
  try {
    check_no_ros_discovery_server();
    ADD_FAILURE() << "a set ROS_DISCOVERY_SERVER was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ROS_DISCOVERY_SERVER=192.168.1.2:11811"), std::string::npos) << m;
    EXPECT_NE(m.find("--discovery server=IP:PORT"), std::string::npos) << m;
  }
}

TEST(RosDiscoveryServer, GivenItInTheFastddsEnvironmentFileWhenCheckedThenRefused) {
  const DiscoveryEnv unset("ROS_DISCOVERY_SERVER", std::nullopt);
  const std::string path =
      ::testing::TempDir() + "skein_env_" + std::to_string(::getpid()) + ".json";
  {
    std::ofstream(path) << R"({"ROS_DISCOVERY_SERVER": "10.0.0.1:11811"})";
    const DiscoveryEnv file("FASTDDS_ENVIRONMENT_FILE", path);
    EXPECT_THROW(check_no_ros_discovery_server(), std::invalid_argument);
  }
  {
    std::ofstream(path) << R"({"OTHER": "1"})";
    const DiscoveryEnv file("FASTDDS_ENVIRONMENT_FILE", path);
    EXPECT_NO_THROW(check_no_ros_discovery_server());
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace skein::transport
