// Finding the QoS XML (no DDS entities).
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "skein/transport/qos_profiles.hpp"

namespace skein::transport {
namespace {

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    const char* old = std::getenv(name);
    if (old != nullptr) {
      old_ = old;
    }
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(ProfilesPath, GivenNoOverrideWhenLookedUpThenTheShippedXmlIsFound) {
  if (std::getenv("SKEIN_QOS_FILE") != nullptr) {
    GTEST_SKIP() << "SKEIN_QOS_FILE is set";
  }
  const std::string path = profiles_path();
  EXPECT_TRUE(std::filesystem::is_regular_file(path)) << path;
  EXPECT_EQ(std::filesystem::path(path).filename(), "skein_profiles.xml");
}

TEST(ProfilesPath, GivenSkeinQosFileWhenSetThenItWinsAndAMissingOneIsAnError) {
  const std::string shipped = profiles_path();
  {
    const ScopedEnv env("SKEIN_QOS_FILE", shipped);
    EXPECT_EQ(profiles_path(), shipped);
  }
  {
    const ScopedEnv env("SKEIN_QOS_FILE", "/nonexistent/qos.xml");
    try {
      (void)profiles_path();
      ADD_FAILURE() << "a missing SKEIN_QOS_FILE was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/nonexistent/qos.xml"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace skein::transport
