skein_add_test_executable(sim_test
  SOURCES
    scenarios_test.cpp
    single_uav_test.cpp
    montecarlo_test.cpp
    event_record_test.cpp
    scenario_files_test.cpp
  LINK skein_simulator skein_record skein_scenario
  TIMEOUT 300 DISCOVERY_TIMEOUT 60)
target_compile_definitions(sim_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
