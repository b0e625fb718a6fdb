#include "skein/transport/qos_profiles.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "skein/transport/dds_util.hpp"

namespace skein::transport {

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);  // NOLINT(concurrency-mt-unsafe): read once at setup
  return v == nullptr ? std::string{} : std::string{v};
}

bool is_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

}  // namespace

std::string profiles_path() {
  std::string from_env = env("SKEIN_QOS_FILE");
  if (!from_env.empty()) {
    if (!is_file(from_env)) {
      throw std::runtime_error("SKEIN_QOS_FILE=" + from_env + ": no such file");
    }
    return from_env;
  }
  std::string installed = SKEIN_QOS_INSTALL_FILE;
  if (is_file(installed)) {
    return installed;
  }
  std::string source = SKEIN_QOS_SOURCE_FILE;
  if (is_file(source)) {
    return source;
  }
  throw std::runtime_error("skein_profiles.xml not found: tried " + installed + " and " + source +
                           " (set SKEIN_QOS_FILE)");
}

LoadedProfiles load_profiles(const std::string& file) {
  namespace dds = eprosima::fastdds::dds;
  dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
  if (factory == nullptr) {
    throw std::runtime_error("Fast DDS: no DomainParticipantFactory");
  }
  const std::string user_file = env("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (!user_file.empty()) {
    // Fast DDS loads this file itself (once) on its first participant; load_profiles() makes it
    // happen now so that a broken file is reported here, with its name.
    const eprosima::fastrtps::types::ReturnCode_t rc = factory->load_profiles();
    if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("FASTRTPS_DEFAULT_PROFILES_FILE=" + user_file +
                               ": Fast DDS could not load it (" + detail::to_string(rc) + ")");
    }
    return {user_file, true};
  }
  const std::string path = file.empty() ? profiles_path() : file;
  if (!is_file(path)) {
    throw std::runtime_error("QoS profiles " + path + ": no such file");
  }
  const eprosima::fastrtps::types::ReturnCode_t rc = factory->load_XML_profiles_file(path);
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("QoS profiles " + path + ": Fast DDS rejected the file (" +
                             detail::to_string(rc) + ")");
  }
  return {path, false};
}

}  // namespace skein::transport
