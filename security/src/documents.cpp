// The governance and permissions documents of a Skein PKI (DDS Security 1.1, §9.4.1.2 and
// §9.4.1.3, in the element order Fast DDS 2.9's parsers require).
#include <string>
#include <string_view>
#include <vector>

#include "skein/security/pki.hpp"

namespace skein::security {

namespace {

// Every domain Skein may use (0..101) and the rest of DDS's range: the PKI is not tied to one.
constexpr std::string_view kDomains =
    "      <domains><id_range><min>0</min><max>232</max></id_range></domains>\n";

// The topics of a Skein swarm. Patterns: tests append a suffix to every topic name.
constexpr std::string_view kAgentState = "skein/agent_state*";
constexpr std::string_view kRadarTrack = "skein/radar_track*";
constexpr std::string_view kGroupDecision = "skein/group_decision*";
constexpr std::string_view kEvent = "skein/event*";

struct Grant {
  std::vector<std::string_view> publish;
  std::vector<std::string_view> subscribe;
};

// Least privilege: what each role's process writes and reads (app/, launcher/), nothing more.
Grant grant_of(std::string_view identity) {
  if (identity == kRadar) {
    return {{kRadarTrack}, {kAgentState}};
  }
  if (identity == kSupervisor) {
    return {{}, {kAgentState, kRadarTrack, kGroupDecision, kEvent}};
  }
  if (identity == kWatcher) {
    return {{}, {kAgentState, kEvent}};
  }
  return {{kAgentState, kGroupDecision, kEvent},
          {kAgentState, kRadarTrack, kGroupDecision, kEvent}};
}

void add_topics(std::string& out, std::string_view what, const std::vector<std::string_view>& ts) {
  if (ts.empty()) {
    return;
  }
  out += "        <" + std::string(what) + "><topics>";
  for (std::string_view t : ts) {
    out += "<topic>" + std::string(t) + "</topic>";
  }
  out += "</topics></" + std::string(what) + ">\n";
}

}  // namespace

std::string governance_xml() {
  // Nobody without a certificate of the CA joins; discovery, liveliness, every submessage and
  // every payload are authenticated (AES-GCM) and encrypted. RTPS message protection stays off:
  // with submessages and payloads protected it would encrypt the same bytes a third time.
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_governance.xsd\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n";
  out += kDomains;
  out +=
      "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      "      <enable_join_access_control>true</enable_join_access_control>\n"
      "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      "      <topic_access_rules>\n"
      "        <topic_rule>\n"
      "          <topic_expression>*</topic_expression>\n"
      "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      "          <enable_read_access_control>true</enable_read_access_control>\n"
      "          <enable_write_access_control>true</enable_write_access_control>\n"
      "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
      "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
      "        </topic_rule>\n"
      "      </topic_access_rules>\n"
      "    </domain_rule>\n"
      "  </domain_access_rules>\n"
      "</dds>\n";
  return out;
}

std::string permissions_xml(std::string_view identity, const std::string& not_before,
                            const std::string& not_after) {
  check_identity_name(identity);
  const Grant g = grant_of(identity);
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n"
      "    <grant name=\"" +
      std::string(identity) + "\">\n      <subject_name>" + subject_rfc2253(identity) +
      "</subject_name>\n      <validity><not_before>" + not_before + "</not_before><not_after>" +
      not_after + "</not_after></validity>\n      <allow_rule>\n  ";
  out += kDomains;
  add_topics(out, "publish", g.publish);
  add_topics(out, "subscribe", g.subscribe);
  out +=
      "      </allow_rule>\n"
      "      <default>DENY</default>\n"
      "    </grant>\n"
      "  </permissions>\n"
      "</dds>\n";
  return out;
}

}  // namespace skein::security
