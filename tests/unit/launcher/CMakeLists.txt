# ProcessGroup only (launcher/src/processes.cpp): not the whole launcher.
skein_add_test_executable(launcher_test
  SOURCES process_group_test.cpp
  LINK skein_processes
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)
