# ProcessGroup only (launcher/src/processes.cpp): not the whole launcher.
skein_add_test_executable(launcher_test
  SOURCES process_group_test.cpp
  LINK skein_processes
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)
# skein sim with a link model (launcher/src/linked_sim.cpp).
skein_add_test_executable(linked_sim_test
  SOURCES linked_sim_test.cpp
  LINK skein_linked_sim skein_simulator
  TIMEOUT 120)
target_compile_definitions(linked_sim_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
