// STATIC endpoint discovery (Fast DDS 2.9's EDPStatic;
// docs/distributed.md#static-endpoint-discovery).
//
// With simple discovery every participant sends every other one a reliable description of each
// of its endpoints (EDP), and keeps heartbeating them: traffic and matching work that grow as
// N² and, on these 2-core machines, kept 110 idle processes at 1.8 cores. With STATIC endpoint
// discovery the endpoints are known before anyone starts: every participant reads one XML file
// that describes every participant of the swarm (by name) and each of its endpoints (by a user
// id unique in the file), and its participant announcement only lists which of them are alive.
// Participants still find each other by simple participant discovery (SPDP).
//
// The file says, per endpoint: topic, type, key, reliability, durability, liveliness (kind and
// lease), and its locators. It cannot say anything else (XMLEndpointParser.cpp): no deadline,
// no history, no heartbeat period. The endpoints' QoS in it come from the same profiles the
// endpoints are made from (skein_profiles.xml), with the swarm's liveliness lease; a reader
// that requested a deadline would refuse every writer the file describes, which is why no
// profile has one. The locators are the ones the participant gives its own endpoints: a
// reader the profile's multicast group alone, a writer its participant's user unicast port
// (port_plan), so that ACKNACKs go to one writer, not to the group (participant.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "skein/transport/topic_names.hpp"

namespace skein::transport {

// One endpoint of a participant in the file.
struct StaticEndpoint {
  TopicId topic = TopicId::kAgentState;
  bool writer = true;
};

// One participant of the swarm: the role and id it is created with (its name is
// participant_name(role, id)), its RTPS participant id (port_plan), and its endpoints.
struct StaticParticipant {
  std::string role;
  std::uint32_t id = 0;
  int participant_id = 0;
  std::vector<StaticEndpoint> endpoints;
};

// The user id of an endpoint in the file: unique in the whole file, as Fast DDS's parser
// requires (it refuses a file that repeats one). Derived from the RTPS participant id, so every
// participant knows its own without reading the file. Throws std::invalid_argument when the
// participant id is out of 0..kMaxParticipantId.
std::int16_t static_user_id(int participant_id, StaticEndpoint e);

struct StaticEdpOptions {
  int domain_id = 0;
  std::string profile{kLoopbackProfile};       // the participant profile every participant uses
  std::string topic_suffix;                    // as ParticipantOptions::topic_suffix
  std::string profiles_file;                   // as ParticipantOptions::profiles_file
  std::optional<double> liveliness_lease_s{};  // as ParticipantOptions::liveliness_lease_s
};

// The XML file describing `participants`. Throws std::invalid_argument (two participants with
// one participant id or name, one endpoint twice, no participant) or std::runtime_error (a
// profile is missing).
std::string static_edp_xml(const std::vector<StaticParticipant>& participants,
                           const StaticEdpOptions& options);

// The user ids `file` describes for the participant named `name`. Throws std::runtime_error
// naming the file when it cannot be read or parsed, or does not describe `name`.
std::set<std::int16_t> described_user_ids(const std::string& file, const std::string& name);

}  // namespace skein::transport
