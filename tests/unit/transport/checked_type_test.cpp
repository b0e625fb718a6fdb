// The type support Skein registers: a payload Fast CDR throws on is refused (false), never let
// through as an exception (which would leave the change at the head of the reader's history).
#include "skein/transport/checked_type.hpp"

#include <cstdint>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <gtest/gtest.h>

#include "skein/transport/topic_traits.hpp"

namespace skein::transport {
namespace {

using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

std::vector<std::uint8_t> cdr(msg::AgentState m) {
  msg::AgentStatePubSubType type;
  Payload p(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &p));
  return {p.data, p.data + p.length};
}

Payload payload_of(const std::vector<std::uint8_t>& bytes) {
  Payload p(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), p.data);
  p.length = static_cast<std::uint32_t>(bytes.size());
  return p;
}

TEST(CheckedPubSubType, GivenABooleanByteOfTwoThenRefusedWhereTheGeneratedTypeThrows) {
  msg::AgentState m;
  m.agent_id(3);
  m.tick(42);
  std::vector<std::uint8_t> bad = cdr(m);
  msg::AgentState arrived = m;
  arrived.arrived(true);
  const std::vector<std::uint8_t> other = cdr(arrived);
  ASSERT_EQ(bad.size(), other.size());
  std::size_t at = 0;
  while (at < bad.size() && bad[at] == other[at]) {
    ++at;
  }
  ASSERT_LT(at, bad.size()) << "the arrived flag's byte";
  bad[at] = 2;  // neither false nor true

  Payload p = payload_of(bad);
  msg::AgentState out;
  msg::AgentStatePubSubType generated;
  EXPECT_THROW(generated.deserialize(&p, &out), eprosima::fastcdr::exception::Exception)
      << "the generated type lets it through: the reason for the wrapper";
  Payload q = payload_of(bad);
  CheckedPubSubType<msg::AgentStatePubSubType> checked;
  EXPECT_FALSE(checked.deserialize(&q, &out));

  Payload good = payload_of(other);
  ASSERT_TRUE(checked.deserialize(&good, &out));
  EXPECT_EQ(out.tick(), 42U);
  EXPECT_TRUE(out.arrived());
}

}  // namespace
}  // namespace skein::transport
