# Transport tests. transport_test: no network (the wire mapping through CDR, the receive gate, the
# mailbox, profile lookup). transport_dds_test: in-process DDS (two participants, loopback
# profile, PID-derived domain), labelled "dds"; each test runs as its own process under ctest.
find_package(tinyxml2 CONFIG REQUIRED)  # static_edp_test parses the generated file
skein_add_test_executable(transport_test
  SOURCES
    wire_test.cpp
    receive_gate_test.cpp
    mailbox_test.cpp
    profiles_test.cpp
    datagram_shim_test.cpp
    discovery_test.cpp
    checked_type_test.cpp
    static_edp_test.cpp
    peer_directory_test.cpp
  OWN_UNIT journal_test.cpp  # its state() is receive_gate_test's
  LINK skein_transport tinyxml2::tinyxml2
  TIMEOUT 60 DISCOVERY_TIMEOUT 60)
target_compile_definitions(transport_test PRIVATE SKEIN_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")

skein_add_test_executable(transport_dds_test
  SOURCES dds_test.cpp discovery_dds_test.cpp static_edp_dds_test.cpp
  LINK skein_transport
  LABEL dds TIMEOUT 60 DISCOVERY_TIMEOUT 60)
