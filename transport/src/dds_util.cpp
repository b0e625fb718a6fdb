#include "skein/transport/dds_util.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace skein::transport {

void error_to_stderr(const std::string& message) {
  std::fprintf(stderr, "skein transport: %s\n", message.c_str());
}

namespace detail {

std::string to_string(const eprosima::fastrtps::types::ReturnCode_t& rc) {
  using RC = eprosima::fastrtps::types::ReturnCode_t;
  // In ReturnCodeValue order: the DDS specification numbers the codes 0 (OK) to 13.
  static constexpr std::array<const char*, 14> kNames{"OK",
                                                      "ERROR",
                                                      "UNSUPPORTED",
                                                      "BAD_PARAMETER",
                                                      "PRECONDITION_NOT_MET",
                                                      "OUT_OF_RESOURCES",
                                                      "NOT_ENABLED",
                                                      "IMMUTABLE_POLICY",
                                                      "INCONSISTENT_POLICY",
                                                      "ALREADY_DELETED",
                                                      "TIMEOUT",
                                                      "NO_DATA",
                                                      "ILLEGAL_OPERATION",
                                                      "NOT_ALLOWED_BY_SECURITY"};
  static_assert(static_cast<int>(RC::RETCODE_OK) == 0 &&
                static_cast<std::size_t>(RC::RETCODE_NOT_ALLOWED_BY_SECURITY) + 1 == kNames.size());
  const std::uint32_t v = rc();
  return "RETCODE_" + (v < kNames.size() ? std::string(kNames[v]) : std::to_string(v));
}

std::string to_string(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream os;
  os << guid;
  return os.str();
}

std::string guid_string(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  return to_string(eprosima::fastrtps::rtps::iHandle2GUID(handle));
}

eprosima::fastrtps::Duration_t duration_from_seconds(double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0.0 ||
      seconds >= static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    return eprosima::fastrtps::c_TimeInfinite;
  }
  const double whole = std::floor(seconds);
  const auto sec = static_cast<std::int32_t>(whole);
  auto nsec = static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9));
  if (nsec >= 1000000000U) {
    return {sec + 1, 0U};
  }
  return {sec, nsec};
}

std::int64_t to_nanoseconds(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1000000000LL +
         static_cast<std::int64_t>(t.nanosec());
}

void size_resource_limits(const eprosima::fastdds::dds::HistoryQosPolicy& history,
                          eprosima::fastdds::dds::ResourceLimitsQosPolicy& limits,
                          std::size_t max_instances) {
  const auto n = static_cast<std::int32_t>(max_instances);
  const std::int32_t per_instance = history.kind == eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS
                                        ? history.depth
                                        : limits.max_samples_per_instance;
  limits.max_instances = n;
  limits.max_samples_per_instance = per_instance;
  limits.max_samples = n * per_instance;
  if (limits.allocated_samples > limits.max_samples) {
    limits.allocated_samples = limits.max_samples;
  }
}

void report(const ErrorSink& sink, const std::string& message) noexcept {
  try {
    if (sink) {
      sink(message);
    } else {
      error_to_stderr(message);
    }
  } catch (...) {  // NOLINT(bugprone-empty-catch): an error sink must never throw out of here
    std::fputs("skein transport: the error sink threw\n", stderr);
  }
}

}  // namespace detail
}  // namespace skein::transport
