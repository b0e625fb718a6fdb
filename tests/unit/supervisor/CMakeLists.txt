add_executable(supervisor_core_test timing_report_test.cpp resume_test.cpp record_assembler_test.cpp)
target_link_libraries(supervisor_core_test PRIVATE skein_supervisor_core skein_agent_core
                      skein_simulator GTest::gtest_main skein_warnings)
target_compile_definitions(supervisor_core_test PRIVATE
                           SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(supervisor_core_test PROPERTIES LABELS "unit" TIMEOUT 300 DISCOVERY_TIMEOUT 60)
