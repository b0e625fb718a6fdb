// The type support Skein registers for each wire type: the generated one, whose deserialize()
// turns every Fast CDR exception into a refusal (false).
//
// Why: the generated deserialize() returns false only for a payload cut short; any other Fast
// CDR exception (a boolean byte other than 0 or 1: BadParamException, found by fuzzing) goes
// through. Fast DDS 2.9's take (ReadTakeCommand::add_sample) removes a change whose
// deserialize() returned false from the reader's history, but one whose deserialize() threw
// stays there, at the head of its instance, and every later take throws on it again: one
// malformed sample from anyone on the domain would silence that agent's stream in every reader
// for good (a lockstep swarm stops). Refused, it is dropped like any undecodable sample.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace skein::transport {

template <class Generated>
class CheckedPubSubType : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace skein::transport
