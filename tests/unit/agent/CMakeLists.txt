skein_add_test_executable(agent_core_test
  SOURCES agent_core_test.cpp rejoin_tracker_test.cpp
  LINK skein_agent_core skein_simulator
  TIMEOUT 300 DISCOVERY_TIMEOUT 60)
target_compile_definitions(agent_core_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
