// In-process DDS tests of STATIC endpoint discovery (static_edp.hpp) on the UDP loopback
// profile: participants described in one file match each other's endpoints and a sample goes
// through; an endpoint or a participant the file does not describe is refused by name, since
// no other participant would ever match it.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dds_test_util.hpp"

#include "skein/transport/participant.hpp"
#include "skein/transport/static_edp.hpp"

namespace skein::transport {
namespace {

using namespace std::chrono_literals;
using test::loopback;
using test::test_domain;

// Participant ids of this test (its domain is its own: test_domain()).
constexpr int kFirstId = 3;

class StaticEdpDds : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove(file_); }

  // The file for test participants 1..n (ids kFirstId..), each with `endpoints`.
  void describe(int n, const std::vector<StaticEndpoint>& endpoints) {
    std::vector<StaticParticipant> ps;
    for (int k = 1; k <= n; ++k) {
      ps.push_back({.role = "test",
                    .id = static_cast<std::uint32_t>(k),
                    .participant_id = kFirstId + k - 1,
                    .endpoints = endpoints});
    }
    StaticEdpOptions o;
    o.domain_id = test_domain();
    o.profile = std::string(kLoopbackProfile);
    o.topic_suffix = suffix_;
    std::ofstream(file_) << static_edp_xml(ps, o);
  }

  ParticipantOptions member(std::uint32_t k) const {
    ParticipantOptions o = loopback("test", k, "static");
    o.profile = std::string(kLoopbackProfile);
    o.topic_suffix = suffix_;
    o.participant_id = kFirstId + static_cast<int>(k) - 1;
    o.static_edp_file = file_.string();
    o.unicast_discovery_ids = kFirstId + 4;
    return o;
  }

  std::string suffix_ = "_" + std::to_string(::getpid()) + "_static";
  std::filesystem::path file_ = std::filesystem::temp_directory_path() /
                                ("skein-static-edp-" + std::to_string(::getpid()) + ".xml");
};

TEST_F(StaticEdpDds, GivenParticipantsInTheFileWhenOneWritesThenTheOtherMatchesAndReceives) {
  describe(2, {{TopicId::kAgentState, true}, {TopicId::kAgentState, false}});
  Participant a(member(1));
  Participant b(member(2));
  auto aw = a.make_writer<msg::AgentState>({.max_instances = 1});
  auto ar = a.make_reader<msg::AgentState>({.max_instances = 4});
  auto bw = b.make_writer<msg::AgentState>({.max_instances = 1});
  auto br = b.make_reader<msg::AgentState>({.max_instances = 4});
  // Each writer: both readers (its own participant's too); each reader: both writers.
  ASSERT_TRUE(aw.wait_matched(2, 10s)) << aw.matched();
  ASSERT_TRUE(bw.wait_matched(2, 10s)) << bw.matched();
  ASSERT_TRUE(br.wait_matched(2, 10s)) << br.matched();
  msg::AgentState m;
  m.version(msg::AGENT_STATE_VERSION);
  m.agent_id(1);
  m.tick(42);
  ASSERT_TRUE(aw.write(m));
  for (;;) {
    const auto got = br.take(5s);
    ASSERT_TRUE(got.has_value()) << "agent 1's state never reached participant 2";
    if (got->msg.agent_id() == 1) {
      EXPECT_EQ(got->msg.tick(), 42U);
      break;
    }
  }
}

TEST_F(StaticEdpDds, GivenAnEndpointTheFileDoesNotDescribeThenItIsRefusedByName) {
  // The file gives the participants an event writer and reader, and no agent_state reader:
  // nobody would ever match one, so making it is an error that names it.
  describe(2, {{TopicId::kEvent, true}, {TopicId::kEvent, false}});
  Participant a(member(1));
  Participant b(member(2));
  auto ew = a.make_writer<msg::Event>({});
  auto er = b.make_reader<msg::Event>({});
  ASSERT_TRUE(er.wait_matched(1, 10s)) << "the described endpoints did not match";
  try {
    auto r = b.make_reader<msg::AgentState>({.max_instances = 4});
    FAIL() << "made an agent_state reader the file does not describe";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("skein/test/2: its reader on skein/agent_state" + suffix_ +
                                         " is not in the static endpoint discovery file"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(StaticEdpDds, GivenAParticipantTheFileDoesNotDescribeThenItIsRefusedByName) {
  describe(1, {{TopicId::kEvent, true}});
  try {
    const Participant p(member(2));
    FAIL() << "created a participant the file does not describe";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not describe participant skein/test/2"),
              std::string::npos)
        << e.what();
  }
}

TEST(StaticEdpOptions, GivenNoUnicastDiscoveryOrNoFixedIdThenTheParticipantIsRefused) {
  ParticipantOptions o = loopback("test", 1, "static_refused");
  o.profile = std::string(kLoopbackProfile);
  o.static_edp_file = "/nonexistent/static.xml";
  o.participant_id = kFirstId;
  try {
    const Participant p(o);
    FAIL() << "created without unicast discovery";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unicast_discovery_ids"), std::string::npos) << e.what();
  }
  o.participant_id.reset();
  o.unicast_discovery_ids = 8;
  EXPECT_THROW((Participant{o}), std::invalid_argument);
}

}  // namespace
}  // namespace skein::transport
