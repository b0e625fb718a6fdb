skein_add_test_executable(app_test
  SOURCES options_test.cpp secure_start_test.cpp
  LINK skein_role CLI11::CLI11
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)
