add_executable(agent_core_test agent_core_test.cpp rejoin_tracker_test.cpp)
target_link_libraries(agent_core_test PRIVATE skein_agent_core skein_simulator
                      GTest::gtest_main skein_warnings)
target_compile_definitions(agent_core_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(agent_core_test PROPERTIES LABELS "unit" TIMEOUT 300 DISCOVERY_TIMEOUT 60)
