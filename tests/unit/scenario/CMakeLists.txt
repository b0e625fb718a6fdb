# Unit tests of skein_scenario (label "unit").
add_executable(scenario_test
  test_support.cpp
  load_test.cpp
  errors_test.cpp
  overrides_test.cpp
  canonical_test.cpp
  feasibility_test.cpp
  faults_test.cpp)
target_link_libraries(scenario_test PRIVATE skein_scenario GTest::gtest_main skein_warnings)
gtest_discover_tests(scenario_test PROPERTIES LABELS "unit")
