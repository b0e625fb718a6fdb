# The DDS adapters (Fast DDS 2.9): IDL ⇄ core conversion (pure), the receive gate (pure), RAII
# participant / writer / reader with mailboxes, topic names, and the QoS XML profiles.
find_package(fastrtps REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)  # libtinyxml2-dev, which Fast DDS uses too
include(GNUInstallDirs)

add_library(skein_transport
  src/datagram_shim.cpp
  src/dds_util.cpp
  src/discovery.cpp
  src/guid_identity.cpp
  src/journal.cpp
  src/peer_directory.cpp
  src/participant.cpp
  src/qos_profiles.cpp
  src/reader.cpp
  src/receive_gate.cpp
  src/static_edp.cpp
  src/wire.cpp)
add_library(skein::transport ALIAS skein_transport)
target_include_directories(skein_transport PUBLIC include)
target_compile_features(skein_transport PUBLIC cxx_std_20)
target_link_libraries(skein_transport PUBLIC skein_idl skein_guidance skein_membership skein_record fastrtps
                      PRIVATE tinyxml2::tinyxml2
                      PRIVATE skein_warnings)

# Where profiles_path() looks for the XML (after $SKEIN_QOS_FILE): the installed copy, then the
# source tree's.
set(SKEIN_QOS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/skein/qos)
target_compile_definitions(skein_transport PRIVATE
  SKEIN_QOS_INSTALL_FILE="${CMAKE_INSTALL_FULL_DATADIR}/skein/qos/skein_profiles.xml"
  SKEIN_QOS_SOURCE_FILE="${CMAKE_CURRENT_SOURCE_DIR}/qos/skein_profiles.xml")
install(FILES qos/skein_profiles.xml DESTINATION ${SKEIN_QOS_INSTALL_DIR})
