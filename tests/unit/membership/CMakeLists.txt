skein_add_test_executable(membership_test
  SOURCES peer_watch_test.cpp decision_check_test.cpp
  LINK skein_membership
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)
