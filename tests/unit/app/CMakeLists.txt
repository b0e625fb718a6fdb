skein_add_test_executable(app_test
  SOURCES options_test.cpp secure_start_test.cpp reader_seats_test.cpp
  LINK skein_role CLI11::CLI11
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)

# The receive path against a real DDS writer, in process (labelled "dds").
skein_add_test_executable(app_dds_test
  SOURCES inbox_dds_test.cpp
  LINK skein_role
  LABEL dds TIMEOUT 60 DISCOVERY_TIMEOUT 60)
target_compile_definitions(app_dds_test PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
