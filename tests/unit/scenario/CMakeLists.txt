# Unit tests of skein_scenario (label "unit").
add_executable(scenario_test
  test_support.cpp
  load_test.cpp
  errors_test.cpp
  overrides_test.cpp
  canonical_test.cpp
  feasibility_test.cpp
  faults_test.cpp
  network_test.cpp
  reference_doc_test.cpp)
target_link_libraries(scenario_test PRIVATE skein_scenario yaml-cpp GTest::gtest_main skein_warnings)
# reference_doc_test checks the key table of the reference against the loader.
target_compile_definitions(scenario_test PRIVATE
  SKEIN_SCENARIO_REFERENCE_MD="${PROJECT_SOURCE_DIR}/docs/scenario-reference.md")
gtest_discover_tests(scenario_test PROPERTIES LABELS "unit")
