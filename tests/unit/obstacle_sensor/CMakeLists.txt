skein_add_test_executable(frame_assembler_test
  SOURCES frame_assembler_test.cpp
  LINK skein_radar_core
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)
