# Unit tests of skein_scenario (label "unit").
skein_add_test_executable(scenario_test
  SOURCES
    test_support.cpp
    errors_test.cpp
    canonical_test.cpp
    feasibility_test.cpp
    network_test.cpp
    reference_doc_test.cpp
    bounds_test.cpp
  # Each defines its own contains() (faults_test and overrides_test their own load() too).
  OWN_UNIT load_test.cpp faults_test.cpp overrides_test.cpp formations_test.cpp
  LINK skein_scenario yaml-cpp)
# reference_doc_test checks the key table of the reference against the loader.
target_compile_definitions(scenario_test PRIVATE
  SKEIN_SCENARIO_REFERENCE_MD="${PROJECT_SOURCE_DIR}/docs/scenario-reference.md")
