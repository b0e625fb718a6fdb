#include "skein/transport/reader.hpp"

#include <array>
#include <map>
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
  static const std::map<dds::QosPolicyId_t, std::string> kNames{
      {dds::DURABILITY_QOS_POLICY_ID, "durability"},
      {dds::DEADLINE_QOS_POLICY_ID, "deadline"},
      {dds::LIVELINESS_QOS_POLICY_ID, "liveliness"},
      {dds::RELIABILITY_QOS_POLICY_ID, "reliability"},
      {dds::OWNERSHIP_QOS_POLICY_ID, "ownership"},
      {dds::DATAREPRESENTATION_QOS_POLICY_ID, "data representation"}};
  const auto it = kNames.find(s.last_policy_id);
  const std::string name = it != kNames.end()
                               ? it->second
                               : "policy " + std::to_string(static_cast<int>(s.last_policy_id));
  return "a writer offers an incompatible " + name + " QoS";
}

}  // namespace detail
}  // namespace skein::transport
