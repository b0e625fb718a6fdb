add_executable(launcher_test process_group_test.cpp linked_sim_test.cpp)
target_link_libraries(launcher_test PRIVATE skein_launcher GTest::gtest_main skein_warnings)
target_compile_definitions(launcher_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(launcher_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)
