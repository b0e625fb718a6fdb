skein_add_test_executable(supervisor_core_test
  SOURCES timing_report_test.cpp resume_test.cpp record_assembler_test.cpp
  LINK skein_supervisor_core skein_agent_core skein_simulator
  TIMEOUT 300 DISCOVERY_TIMEOUT 60)
target_compile_definitions(supervisor_core_test PRIVATE
                           SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
