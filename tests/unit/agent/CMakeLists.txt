add_executable(agent_core_test agent_core_test.cpp)
target_link_libraries(agent_core_test PRIVATE skein_agent_core skein_supervisor_core skein_simulator
                      GTest::gtest_main skein_warnings)
target_compile_definitions(agent_core_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(agent_core_test PROPERTIES LABELS "unit" TIMEOUT 300 DISCOVERY_TIMEOUT 60)

add_executable(decision_check_test decision_check_test.cpp)
target_link_libraries(decision_check_test PRIVATE skein_agent_core GTest::gtest_main skein_warnings)
gtest_discover_tests(decision_check_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)

add_executable(timing_report_test timing_report_test.cpp)
target_link_libraries(timing_report_test PRIVATE skein_supervisor_core GTest::gtest_main
                      skein_warnings)
gtest_discover_tests(timing_report_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)

add_executable(peer_watch_test peer_watch_test.cpp)
target_link_libraries(peer_watch_test PRIVATE skein_agent_core GTest::gtest_main skein_warnings)
gtest_discover_tests(peer_watch_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)
