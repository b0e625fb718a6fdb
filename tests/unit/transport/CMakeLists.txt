# Transport tests. transport_test: no network (the wire mapping through CDR, the receive gate, the
# mailbox, profile lookup). transport_dds_test: in-process DDS (two participants, loopback
# profile, PID-derived domain), labelled "dds"; each test runs as its own process under ctest.
add_executable(transport_test
  wire_test.cpp
  receive_gate_test.cpp
  mailbox_test.cpp
  profiles_test.cpp
  journal_test.cpp)
target_link_libraries(transport_test PRIVATE skein_transport GTest::gtest_main skein_warnings)
target_compile_definitions(transport_test PRIVATE SKEIN_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")
gtest_discover_tests(transport_test PROPERTIES LABELS "unit" TIMEOUT 60 DISCOVERY_TIMEOUT 60)

add_executable(transport_dds_test dds_test.cpp)
target_link_libraries(transport_dds_test PRIVATE skein_transport GTest::gtest_main skein_warnings)
gtest_discover_tests(transport_dds_test PROPERTIES LABELS "dds" TIMEOUT 60 DISCOVERY_TIMEOUT 60)
