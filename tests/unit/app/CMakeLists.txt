add_executable(app_test options_test.cpp)
target_link_libraries(app_test PRIVATE skein_role CLI11::CLI11 GTest::gtest_main skein_warnings)
gtest_discover_tests(app_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)
