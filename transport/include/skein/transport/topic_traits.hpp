// Compile-time facts about each wire type: its topic, its generated PubSubType and its key.
#pragma once

#include <cstdint>
#include <optional>

#include "skein/msg/AgentState.h"
#include "skein/msg/AgentStatePubSubTypes.h"
#include "skein/msg/Event.h"
#include "skein/msg/EventPubSubTypes.h"
#include "skein/msg/GroupDecision.h"
#include "skein/msg/GroupDecisionPubSubTypes.h"
#include "skein/msg/RadarTrack.h"
#include "skein/msg/RadarTrackPubSubTypes.h"
#include "skein/transport/topic_names.hpp"

namespace skein::transport {

template <class Msg>
struct TopicTraits;  // specialised for the four wire types below only

template <>
struct TopicTraits<msg::AgentState> {
  using PubSubType = msg::AgentStatePubSubType;
  static constexpr TopicId kTopic = TopicId::kAgentState;
  static constexpr bool kKeyed = true;  // one instance per agent
  static std::optional<std::uint32_t> key(const msg::AgentState& m) { return m.agent_id(); }
};

template <>
struct TopicTraits<msg::RadarTrack> {
  using PubSubType = msg::RadarTrackPubSubType;
  static constexpr TopicId kTopic = TopicId::kRadarTrack;
  static constexpr bool kKeyed = false;  // one frame per tick, for many agents
  static std::optional<std::uint32_t> key(const msg::RadarTrack& /*m*/) { return std::nullopt; }
};

template <>
struct TopicTraits<msg::GroupDecision> {
  using PubSubType = msg::GroupDecisionPubSubType;
  static constexpr TopicId kTopic = TopicId::kGroupDecision;
  static constexpr bool kKeyed = true;  // one instance per group
  static std::optional<std::uint32_t> key(const msg::GroupDecision& m) { return m.group_id(); }
};

template <>
struct TopicTraits<msg::Event> {
  using PubSubType = msg::EventPubSubType;
  static constexpr TopicId kTopic = TopicId::kEvent;
  static constexpr bool kKeyed = false;
  static std::optional<std::uint32_t> key(const msg::Event& /*m*/) { return std::nullopt; }
};

}  // namespace skein::transport
