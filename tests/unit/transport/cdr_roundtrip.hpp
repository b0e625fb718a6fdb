// Serialises a message with its generated PubSubType and back, exactly as DDS does on the wire
// (CDR, no network).
#pragma once

#include <cstdint>
#include <optional>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "skein/transport/topic_traits.hpp"

namespace skein::transport::test {

template <class Msg>
std::optional<Msg> cdr_roundtrip(const Msg& in) {
  typename TopicTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  Msg copy = in;  // serialize() takes void*
  if (!type.serialize(&copy, &payload)) {
    return std::nullopt;
  }
  Msg out;
  if (!type.deserialize(&payload, &out)) {
    return std::nullopt;
  }
  return out;
}

}  // namespace skein::transport::test
