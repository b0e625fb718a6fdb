add_executable(sim_test
  scenarios_test.cpp
  single_uav_test.cpp
  montecarlo_test.cpp
  event_record_test.cpp)
target_link_libraries(sim_test PRIVATE skein_simulator skein_record skein_scenario GTest::gtest_main
                      skein_warnings)
target_compile_definitions(sim_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(sim_test PROPERTIES LABELS "unit" TIMEOUT 300 DISCOVERY_TIMEOUT 60)
