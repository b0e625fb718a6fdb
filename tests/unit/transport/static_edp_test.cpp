// static_edp_xml (static_edp.hpp): the file describes each participant by name and each of its
// endpoints by a user id unique in the file, with the profiles' QoS and the locators the
// participant gives its endpoints. No network: the file is parsed back with tinyxml2.
#include "skein/transport/static_edp.hpp"

#include <tinyxml2.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/transport/participant.hpp"

namespace skein::transport {
namespace {

std::vector<StaticParticipant> two_agents() {
  return {{.role = "agent",
           .id = 1,
           .participant_id = 2,
           .endpoints = {{TopicId::kAgentState, true},
                         {TopicId::kAgentState, false},
                         {TopicId::kEvent, true}}},
          {.role = "radar",
           .id = 0,
           .participant_id = 1,
           .endpoints = {{TopicId::kRadarTrack, true}, {TopicId::kAgentState, false}}}};
}

StaticEdpOptions options(int domain) {
  StaticEdpOptions o;
  o.domain_id = domain;
  o.profile = std::string(kLoopbackProfile);
  o.liveliness_lease_s = 0.7;
  return o;
}

std::string child_text(const tinyxml2::XMLElement* e, const char* name) {
  const tinyxml2::XMLElement* c = e->FirstChildElement(name);
  return c != nullptr && c->GetText() != nullptr ? c->GetText() : "";
}

TEST(StaticEdp, GivenTwoParticipantsThenEachEndpointIsDescribedWithItsUserIdQosAndLocators) {
  const std::string text = static_edp_xml(two_agents(), options(7));
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << text;
  const tinyxml2::XMLElement* root = doc.FirstChildElement("staticdiscovery");
  ASSERT_NE(root, nullptr) << text;
  std::map<std::string, int> endpoints;  // participant name → endpoints described
  std::set<std::string> user_ids;
  int agent_state_writers = 0;
  for (const auto* p = root->FirstChildElement("participant"); p != nullptr;
       p = p->NextSiblingElement("participant")) {
    const std::string name = child_text(p, "name");
    for (const auto* e = p->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      const std::string kind = e->Name();
      if (kind == "name") {
        continue;
      }
      ++endpoints[name];
      const std::string uid = child_text(e, "userId");
      EXPECT_TRUE(user_ids.insert(uid).second) << "user id " << uid << " twice: " << text;
      EXPECT_EQ(child_text(e, "reliabilityQos"), "RELIABLE_RELIABILITY_QOS");
      EXPECT_EQ(child_text(e, "durabilityQos"), "TRANSIENT_LOCAL_DURABILITY_QOS");
      const std::string topic = child_text(e, "topicName");
      EXPECT_EQ(child_text(e, "topicKind"), topic == "skein/agent_state" ? "WITH_KEY" : "NO_KEY");
      const tinyxml2::XMLElement* live = e->FirstChildElement("livelinessQos");
      ASSERT_NE(live, nullptr);
      if (topic == "skein/agent_state" || topic == "skein/radar_track") {
        // MANUAL_BY_TOPIC with the swarm's lease, as the participant sets it.
        EXPECT_STREQ(live->Attribute("kind"), "MANUAL_BY_TOPIC_LIVELINESS_QOS");
        EXPECT_STREQ(live->Attribute("leaseDuration_ms"), "700");
      } else {
        EXPECT_STREQ(live->Attribute("leaseDuration_ms"), "INF");
      }
      if (kind == "writer") {
        // The writer's own unicast port (its ACKNACKs come back there), not the group.
        const tinyxml2::XMLElement* l = e->FirstChildElement("unicastLocator");
        ASSERT_NE(l, nullptr) << text;
        EXPECT_STREQ(l->Attribute("address"), "127.0.0.1");
        const int pid = name == "skein/agent/1" ? 2 : 1;
        EXPECT_EQ(l->IntAttribute("port"), port_plan(7, pid).user_unicast);
        EXPECT_EQ(e->FirstChildElement("multicastLocator"), nullptr);
        if (topic == "skein/agent_state") {
          ++agent_state_writers;
          EXPECT_EQ(uid, std::to_string(static_user_id(2, {TopicId::kAgentState, true})));
          EXPECT_EQ(child_text(e, "topicDataType"), "skein::msg::AgentState");
        }
      } else {
        ASSERT_EQ(kind, "reader");
        // The group alone, at the domain's user multicast port.
        const tinyxml2::XMLElement* l = e->FirstChildElement("multicastLocator");
        ASSERT_NE(l, nullptr) << text;
        EXPECT_STREQ(l->Attribute("address"), "239.255.0.1");
        EXPECT_EQ(l->IntAttribute("port"), port_plan(7, 0).user_multicast);
        EXPECT_EQ(e->FirstChildElement("unicastLocator"), nullptr);
      }
    }
  }
  EXPECT_EQ(endpoints, (std::map<std::string, int>{{"skein/agent/1", 3}, {"skein/radar/0", 2}}));
  EXPECT_EQ(agent_state_writers, 1);
}

TEST(StaticEdp, GivenATopicSuffixThenEveryTopicNameCarriesIt) {
  StaticEdpOptions o = options(7);
  o.topic_suffix = "_42_x";
  const std::string text = static_edp_xml(two_agents(), o);
  EXPECT_NE(text.find("<topicName>skein/agent_state_42_x</topicName>"), std::string::npos) << text;
  EXPECT_EQ(text.find("<topicName>skein/agent_state</topicName>"), std::string::npos) << text;
}

TEST(StaticEdp, UserIdsDifferPerParticipantTopicAndDirection) {
  std::set<int> seen;
  for (int p = 0; p <= 300; ++p) {
    for (std::size_t t = 0; t < kTopicCount; ++t) {
      for (const bool w : {true, false}) {
        const int id = static_user_id(p, {static_cast<TopicId>(t), w});
        EXPECT_GT(id, 0);
        EXPECT_TRUE(seen.insert(id).second) << "participant " << p << " topic " << t;
      }
    }
  }
  EXPECT_GT(static_user_id(kMaxParticipantId, {TopicId::kEvent, false}), 0);  // fits int16
  EXPECT_THROW((void)static_user_id(kMaxParticipantId + 1, {TopicId::kEvent, false}),
               std::invalid_argument);
}

TEST(StaticEdp, GivenAParticipantOrEndpointTwiceThenItIsRefusedByName) {
  std::vector<StaticParticipant> ps = two_agents();
  ps[1].participant_id = 2;  // the agent's
  try {
    (void)static_edp_xml(ps, options(7));
    FAIL() << "accepted two participants with participant id 2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("participant id 2"), std::string::npos) << e.what();
  }
  ps = two_agents();
  ps[0].endpoints.push_back({TopicId::kAgentState, true});
  try {
    (void)static_edp_xml(ps, options(7));
    FAIL() << "accepted two agent_state writers in one participant";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("skein/agent/1 has two writers on skein/agent_state"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)static_edp_xml({}, options(7)), std::invalid_argument);
}

}  // namespace
}  // namespace skein::transport
