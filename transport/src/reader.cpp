#include "skein/transport/reader.hpp"

#include <array>
#include <string>

#include <fastdds/dds/core/policy/QosPolicies.hpp>

namespace skein::transport {

const char* to_string(ReaderEventKind k) {
  static constexpr std::array<const char*, 11> kNames{
      "writer_alive",        "writer_lost",      "deadline_missed",  "instance_disposed",
      "instance_no_writers", "writer_matched",   "writer_unmatched", "sample_lost",
      "sample_rejected",     "incompatible_qos", "listener_error"};
  static_assert(static_cast<std::size_t>(ReaderEventKind::kListenerError) + 1 == kNames.size());
  const auto i = static_cast<std::size_t>(k);
  return i < kNames.size() ? kNames[i] : "unknown";
}

namespace detail {

std::string describe_rejection(const eprosima::fastdds::dds::SampleRejectedStatus& s) {
  namespace dds = eprosima::fastdds::dds;
  switch (s.last_reason) {
    case dds::REJECTED_BY_INSTANCES_LIMIT:
      return "rejected by the instances limit (raise max_instances)";
    case dds::REJECTED_BY_SAMPLES_LIMIT:
      return "rejected by the samples limit";
    case dds::REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT:
      return "rejected by the samples-per-instance limit";
    case dds::NOT_REJECTED:
      return "not rejected";
  }
  return "rejected";
}

std::string describe_incompatible_qos(
    const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) {
  namespace dds = eprosima::fastdds::dds;
  std::string name;
  switch (s.last_policy_id) {
    case dds::DURABILITY_QOS_POLICY_ID:
      name = "durability";
      break;
    case dds::DEADLINE_QOS_POLICY_ID:
      name = "deadline";
      break;
    case dds::LIVELINESS_QOS_POLICY_ID:
      name = "liveliness";
      break;
    case dds::RELIABILITY_QOS_POLICY_ID:
      name = "reliability";
      break;
    case dds::OWNERSHIP_QOS_POLICY_ID:
      name = "ownership";
      break;
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      name = "data representation";
      break;
    default:
      name = "policy " + std::to_string(static_cast<int>(s.last_policy_id));
      break;
  }
  return "a writer offers an incompatible " + name + " QoS";
}

}  // namespace detail
}  // namespace skein::transport
