// Every DDS topic name and QoS profile name of Skein, in one place.
//
// Topic names are "skein/<topic>". Fast DDS 2.9 accepts '/' in topic names (ROS 2 maps its
// topics to "rt/..." names the same way); tests/unit/transport checks that it does.
// Tests append a suffix (ParticipantOptions::topic_suffix) so that parallel test runs on one
// machine never share a topic, as Fast DDS's own blackbox tests do.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace skein::transport {

enum class TopicId : std::size_t {
  kAgentState = 0,     // skein/agent_state    AgentState,    keyed by agent_id
  kRadarTrack = 1,     // skein/radar_track    RadarTrack,    one frame per tick, not keyed
  kGroupDecision = 2,  // skein/group_decision GroupDecision, keyed by group_id
  kEvent = 3,          // skein/event          Event,         no key
};
inline constexpr std::size_t kTopicCount = 4;

inline constexpr std::string_view kAgentStateTopic = "skein/agent_state";
inline constexpr std::string_view kRadarTrackTopic = "skein/radar_track";
inline constexpr std::string_view kGroupDecisionTopic = "skein/group_decision";
inline constexpr std::string_view kEventTopic = "skein/event";

// Participant profiles of transport/qos/skein_profiles.xml.
inline constexpr std::string_view kParticipantProfile = "skein_participant";  // UDPv4
inline constexpr std::string_view kLoopbackProfile = "skein_loopback";        // UDPv4 on 127.0.0.1
// The same with shared memory as well (faster on one host; see the XML for why not by default).
inline constexpr std::string_view kParticipantShmProfile = "skein_participant_shm";
inline constexpr std::string_view kLoopbackShmProfile = "skein_loopback_shm";

// The reader profile of skein/agent_state for real-time agents: the newest state only
// (best effort, depth 1; the XML says why).
inline constexpr std::string_view kAgentStateNewestReaderProfile =
    "skein_agent_state_reader_newest";

namespace detail {
struct TopicNames {
  std::string_view topic;
  std::string_view writer_profile;
  std::string_view reader_profile;
};
inline constexpr std::array<TopicNames, kTopicCount> kTopicNames{{
    {kAgentStateTopic, "skein_agent_state_writer", "skein_agent_state_reader"},
    {kRadarTrackTopic, "skein_radar_track_writer", "skein_radar_track_reader"},
    {kGroupDecisionTopic, "skein_group_decision_writer", "skein_group_decision_reader"},
    {kEventTopic, "skein_event_writer", "skein_event_reader"},
}};
}  // namespace detail

// "skein/agent_state", ...
constexpr std::string_view topic_name(TopicId id) {
  return detail::kTopicNames[static_cast<std::size_t>(id)].topic;
}
// "agent_state", ...: the name without "skein/" (the receive gate's counts and logs).
constexpr std::string_view short_name(TopicId id) { return topic_name(id).substr(6); }

// Data writer profile of a topic in skein_profiles.xml: "skein_agent_state_writer", ...
constexpr std::string_view writer_profile(TopicId id) {
  return detail::kTopicNames[static_cast<std::size_t>(id)].writer_profile;
}
// Data reader profile of a topic in skein_profiles.xml: "skein_agent_state_reader", ...
constexpr std::string_view reader_profile(TopicId id) {
  return detail::kTopicNames[static_cast<std::size_t>(id)].reader_profile;
}

}  // namespace skein::transport
