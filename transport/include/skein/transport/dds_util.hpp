// Small helpers shared by the DDS adapters (not part of the application-facing API).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/Time_t.h>
#include <fastrtps/types/TypesBase.h>

namespace skein::transport {

// Where errors go that cannot be thrown: failures in destructors and inside DDS listeners.
// Called from any thread; must not throw.
using ErrorSink = std::function<void(const std::string& message)>;

// The default ErrorSink: one line on stderr prefixed "skein transport: ".
void error_to_stderr(const std::string& message);

namespace detail {

// "RETCODE_OK", "RETCODE_BAD_PARAMETER", ...
std::string to_string(const eprosima::fastrtps::types::ReturnCode_t& rc);

// A GUID as Fast DDS prints it: "01.0f.a3.5b.2c.41.00.00.01.00.00.00|0.0.1.3".
std::string to_string(const eprosima::fastrtps::rtps::GUID_t& guid);
std::string guid_string(const eprosima::fastrtps::rtps::InstanceHandle_t& handle);

// [s] → Duration_t; a value ≤ 0, NaN or infinite gives c_TimeInfinite.
eprosima::fastrtps::Duration_t duration_from_seconds(double seconds);

// Time_t → nanoseconds.
std::int64_t to_nanoseconds(const eprosima::fastrtps::rtps::Time_t& t);

// Resource limits of a keyed endpoint for max_instances keys: KEEP_LAST depth d per key (KEEP_ALL
// keeps the profile's per-instance limit), max_samples = max_instances · per instance.
void size_resource_limits(const eprosima::fastdds::dds::HistoryQosPolicy& history,
                          eprosima::fastdds::dds::ResourceLimitsQosPolicy& limits,
                          std::size_t max_instances);

// Calls sink(message), swallowing anything it throws (listeners and destructors).
void report(const ErrorSink& sink, const std::string& message) noexcept;

}  // namespace detail
}  // namespace skein::transport
