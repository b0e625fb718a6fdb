add_executable(membership_test peer_watch_test.cpp decision_check_test.cpp)
target_link_libraries(membership_test PRIVATE skein_membership GTest::gtest_main skein_warnings)
gtest_discover_tests(membership_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)
