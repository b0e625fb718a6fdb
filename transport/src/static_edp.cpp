#include "skein/transport/static_edp.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <fastrtps/attributes/ParticipantAttributes.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "skein/transport/participant.hpp"
#include "skein/transport/participant_core.hpp"
#include "skein/transport/qos_profiles.hpp"
#include "skein/transport/topic_traits.hpp"

namespace skein::transport {

namespace {

namespace rtps = eprosima::fastrtps::rtps;
namespace xml = eprosima::fastrtps::xmlparser;

// Slots per participant: a writer and a reader per topic.
constexpr int kSlots = 2 * static_cast<int>(kTopicCount);

// A topic's type name and key, from its TopicTraits.
struct TopicFacts {
  std::string type;
  bool keyed = false;
};

template <class Msg>
TopicFacts facts_of() {
  return {typename TopicTraits<Msg>::PubSubType().getName(), TopicTraits<Msg>::kKeyed};
}

TopicFacts topic_facts(TopicId t) {
  switch (t) {
    case TopicId::kAgentState:
      return facts_of<msg::AgentState>();
    case TopicId::kRadarTrack:
      return facts_of<msg::RadarTrack>();
    case TopicId::kGroupDecision:
      return facts_of<msg::GroupDecision>();
    case TopicId::kEvent:
      return facts_of<msg::Event>();
  }
  throw std::invalid_argument("unknown topic");
}

// What the file can say about an endpoint, from its profile.
struct Described {
  bool reliable = true;
  std::string durability;
  std::string liveliness_kind;
  std::optional<double> lease_s;  // nullopt: infinite
};

const char* durability_name(eprosima::fastrtps::DurabilityQosPolicyKind k) {
  switch (k) {
    case eprosima::fastrtps::VOLATILE_DURABILITY_QOS:
      return "VOLATILE_DURABILITY_QOS";
    case eprosima::fastrtps::TRANSIENT_LOCAL_DURABILITY_QOS:
      return "TRANSIENT_LOCAL_DURABILITY_QOS";
    case eprosima::fastrtps::TRANSIENT_DURABILITY_QOS:
      return "TRANSIENT_DURABILITY_QOS";
    case eprosima::fastrtps::PERSISTENT_DURABILITY_QOS:
      return "PERSISTENT_DURABILITY_QOS";
  }
  return "VOLATILE_DURABILITY_QOS";
}

const char* liveliness_name(eprosima::fastrtps::LivelinessQosPolicyKind k) {
  switch (k) {
    case eprosima::fastrtps::AUTOMATIC_LIVELINESS_QOS:
      return "AUTOMATIC_LIVELINESS_QOS";
    case eprosima::fastrtps::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      return "MANUAL_BY_PARTICIPANT_LIVELINESS_QOS";
    case eprosima::fastrtps::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      return "MANUAL_BY_TOPIC_LIVELINESS_QOS";
  }
  return "AUTOMATIC_LIVELINESS_QOS";
}

template <class Qos>
Described describe(const Qos& q, const StaticEdpOptions& o, const std::string& profile) {
  if (q.m_deadline.period != eprosima::fastrtps::c_TimeInfinite) {
    // The file has no deadline: a reader with one would refuse every writer it describes.
    throw std::invalid_argument("profile '" + profile +
                                "' has a deadline, which STATIC endpoint discovery cannot "
                                "describe (docs/distributed.md#static-endpoint-discovery)");
  }
  Described d;
  d.reliable = q.m_reliability.kind == eprosima::fastrtps::RELIABLE_RELIABILITY_QOS;
  d.durability = durability_name(q.m_durability.kind);
  d.liveliness_kind = liveliness_name(q.m_liveliness.kind);
  if (q.m_liveliness.kind == eprosima::fastrtps::MANUAL_BY_TOPIC_LIVELINESS_QOS &&
      o.liveliness_lease_s) {
    d.lease_s = *o.liveliness_lease_s;  // as ParticipantCore::lease_for
  } else if (q.m_liveliness.lease_duration != eprosima::fastrtps::c_TimeInfinite) {
    d.lease_s = static_cast<double>(q.m_liveliness.lease_duration.to_ns()) * 1e-9;
  }
  return d;
}

Described described(StaticEndpoint e, const StaticEdpOptions& o) {
  const std::string profile(e.writer ? writer_profile(e.topic) : reader_profile(e.topic));
  if (e.writer) {
    eprosima::fastrtps::PublisherAttributes a;
    if (xml::XMLProfileManager::fillPublisherAttributes(profile, a, false) !=
        xml::XMLP_ret::XML_OK) {
      throw std::runtime_error("no data writer profile '" + profile + "'");
    }
    return describe(a.qos, o, profile);
  }
  eprosima::fastrtps::SubscriberAttributes a;
  if (xml::XMLProfileManager::fillSubscriberAttributes(profile, a, false) !=
      xml::XMLP_ret::XML_OK) {
    throw std::runtime_error("no data reader profile '" + profile + "'");
  }
  return describe(a.qos, o, profile);
}

void text_element(tinyxml2::XMLPrinter& p, const char* name, const std::string& text) {
  p.OpenElement(name);
  p.PushText(text.c_str());
  p.CloseElement();
}

void locator_element(tinyxml2::XMLPrinter& p, const char* name, const rtps::Locator_t& l) {
  p.OpenElement(name);
  p.PushAttribute("address", rtps::IPLocator::ip_to_string(l).c_str());
  p.PushAttribute("port", static_cast<int>(l.port));
  p.CloseElement();
}

}  // namespace

std::int16_t static_user_id(int participant_id, StaticEndpoint e) {
  (void)port_plan(0, participant_id);  // throws out of range
  return static_cast<std::int16_t>(1 + participant_id * kSlots + 2 * static_cast<int>(e.topic) +
                                   (e.writer ? 0 : 1));
}

std::string static_edp_xml(const std::vector<StaticParticipant>& participants,
                           const StaticEdpOptions& o) {
  if (participants.empty()) {
    throw std::invalid_argument("static endpoint discovery: no participant to describe");
  }
  (void)load_profiles(o.profiles_file);
  eprosima::fastrtps::ParticipantAttributes pa;
  if (xml::XMLProfileManager::fillParticipantAttributes(o.profile, pa, false) !=
      xml::XMLP_ret::XML_OK) {
    throw std::runtime_error("no participant profile '" + o.profile + "'");
  }
  // Readers listen on the profile's multicast group alone, when it has one (participant.cpp).
  std::vector<rtps::Locator_t> group;
  for (rtps::Locator_t l : pa.rtps.defaultMulticastLocatorList) {
    if (l.port == 0) {
      l.port = static_cast<std::uint32_t>(port_plan(o.domain_id, 0).user_multicast);
    }
    group.push_back(l);
  }
  std::map<std::pair<TopicId, bool>, Described> cache;  // one profile lookup per endpoint kind
  std::set<int> ids;
  std::set<std::string> names;
  tinyxml2::XMLPrinter p(nullptr, /*compact=*/false);
  p.PushHeader(false, true);
  p.OpenElement("staticdiscovery");
  for (const StaticParticipant& sp : participants) {
    const std::string name = participant_name(sp.role, sp.id);
    if (!ids.insert(sp.participant_id).second || !names.insert(name).second) {
      throw std::invalid_argument("static endpoint discovery: participant " + name +
                                  " (participant id " + std::to_string(sp.participant_id) +
                                  ") is described twice");
    }
    const PortPlan plan = port_plan(o.domain_id, sp.participant_id);
    p.OpenElement("participant");
    text_element(p, "name", name);
    std::set<std::pair<TopicId, bool>> seen;
    for (const StaticEndpoint e : sp.endpoints) {
      const std::pair<TopicId, bool> kind{e.topic, e.writer};
      if (!seen.insert(kind).second) {
        throw std::invalid_argument("static endpoint discovery: " + name + " has two " +
                                    (e.writer ? "writers" : "readers") + " on " +
                                    std::string(topic_name(e.topic)));
      }
      auto it = cache.find(kind);
      if (it == cache.end()) {
        it = cache.emplace(kind, described(e, o)).first;
      }
      const Described& d = it->second;
      p.OpenElement(e.writer ? "writer" : "reader");
      text_element(p, "userId", std::to_string(static_user_id(sp.participant_id, e)));
      text_element(p, "topicName", std::string(topic_name(e.topic)) + o.topic_suffix);
      const TopicFacts facts = topic_facts(e.topic);
      text_element(p, "topicDataType", facts.type);
      text_element(p, "topicKind", facts.keyed ? "WITH_KEY" : "NO_KEY");
      text_element(p, "reliabilityQos",
                   d.reliable ? "RELIABLE_RELIABILITY_QOS" : "BEST_EFFORT_RELIABILITY_QOS");
      text_element(p, "durabilityQos", d.durability);
      p.OpenElement("livelinessQos");
      p.PushAttribute("kind", d.liveliness_kind.c_str());
      p.PushAttribute(
          "leaseDuration_ms",
          d.lease_s ? std::to_string(static_cast<long long>(std::llround(*d.lease_s * 1e3))).c_str()
                    : "INF");
      p.CloseElement();
      if (!group.empty()) {  // else: the participant's own locators, as without the file
        if (e.writer) {
          for (rtps::Locator_t l : pa.rtps.defaultUnicastLocatorList) {
            if (l.port == 0) {
              l.port = static_cast<std::uint32_t>(plan.user_unicast);
            }
            locator_element(p, "unicastLocator", l);
          }
        } else {
          for (const rtps::Locator_t& l : group) {
            locator_element(p, "multicastLocator", l);
          }
        }
      }
      p.CloseElement();
    }
    p.CloseElement();
  }
  p.CloseElement();
  return p.CStr();
}

std::set<std::int16_t> described_user_ids(const std::string& file, const std::string& name) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error("cannot read the static endpoint discovery file " + file + ": " +
                             doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("staticdiscovery");
  if (root == nullptr) {
    throw std::runtime_error(file + " is no static endpoint discovery file (no <staticdiscovery>)");
  }
  for (const auto* p = root->FirstChildElement("participant"); p != nullptr;
       p = p->NextSiblingElement("participant")) {
    const tinyxml2::XMLElement* n = p->FirstChildElement("name");
    if (n == nullptr || n->GetText() == nullptr || name != n->GetText()) {
      continue;
    }
    std::set<std::int16_t> ids;
    for (const auto* e = p->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      const tinyxml2::XMLElement* u = e->FirstChildElement("userId");
      int id = 0;
      if (u != nullptr && u->QueryIntText(&id) == tinyxml2::XML_SUCCESS) {
        ids.insert(static_cast<std::int16_t>(id));
      }
    }
    return ids;
  }
  throw std::runtime_error("the static endpoint discovery file " + file +
                           " does not describe participant " + name);
}

}  // namespace skein::transport
