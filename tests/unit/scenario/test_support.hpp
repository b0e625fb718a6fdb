// Helpers shared by the scenario tests.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/scenario/scenario.hpp"

namespace skein::scenario::testing {

// Text of an inline YAML raw string: drops the first character when it is a newline, so that
// R"(\nschema_version: 1\n...)" has schema_version on line 1.
std::string yaml(const char* text);

// The smallest valid file.
std::string minimal_yaml();

// A file that sets every key to a value other than its default (and has two obstacles, two
// agents: entries and a fault plan of five faults, not in time order).
std::string full_yaml();

// A fixture with a fresh temporary directory per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  std::filesystem::path write_file(const std::string& name, const std::string& contents) const;
  std::filesystem::path dir_;
};

// The ScenarioError thrown by f; fails the test (and returns an empty error) when f does not
// throw one.
ScenarioError error_of(const std::function<void()>& f);

// Loads text as "test.yaml", expecting an error.
ScenarioError load_error(const std::string& text, const std::vector<std::string>& overrides = {});

// Every field of a and b is equal (doubles exactly); source_path is not compared.
void expect_same(const Scenario& a, const Scenario& b);

}  // namespace skein::scenario::testing
