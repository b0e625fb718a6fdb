# The wire contract: one topic type per .idl (module skein::msg), generated into C++ by
# fastddsgen at BUILD time and compiled into skein_idl. Generated code is never committed.
# fastddsgen 2.3.0 writes four files per IDL:
#   <Name>.h  <Name>.cxx  <Name>PubSubTypes.h  <Name>PubSubTypes.cxx
# (no TypeObject files without -typeobject), and needs the output directory to exist.
# They go to ${CMAKE_CURRENT_BINARY_DIR}/gen/skein/msg, so that users write
# #include "skein/msg/Event.h" and names as generic as Event.h cannot collide.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(SKEIN_FASTDDSGEN fastddsgen REQUIRED DOC "eProsima fastddsgen (Debian package fastddsgen)")

set(SKEIN_IDL_TYPES AgentState RadarTrack GroupDecision Event)
set(SKEIN_IDL_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(SKEIN_IDL_GEN_DIR ${SKEIN_IDL_INCLUDE_DIR}/skein/msg)

# One command for every type: fastddsgen generates an included IDL (AgentState.idl includes
# GroupDecision.idl) again beside its includer, so a command per type would have two commands
# write the same files in a parallel build.
set(SKEIN_IDL_SOURCES)
set(SKEIN_IDL_FILES)
foreach(type IN LISTS SKEIN_IDL_TYPES)
  list(APPEND SKEIN_IDL_FILES ${CMAKE_CURRENT_SOURCE_DIR}/${type}.idl)
  list(APPEND SKEIN_IDL_SOURCES
    ${SKEIN_IDL_GEN_DIR}/${type}.h
    ${SKEIN_IDL_GEN_DIR}/${type}.cxx
    ${SKEIN_IDL_GEN_DIR}/${type}PubSubTypes.h
    ${SKEIN_IDL_GEN_DIR}/${type}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${SKEIN_IDL_SOURCES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SKEIN_IDL_GEN_DIR}
  COMMAND ${SKEIN_FASTDDSGEN} -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${SKEIN_IDL_GEN_DIR}
          ${SKEIN_IDL_FILES}
  DEPENDS ${SKEIN_IDL_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "fastddsgen ${SKEIN_IDL_TYPES}"
  VERBATIM)

add_library(skein_idl STATIC ${SKEIN_IDL_SOURCES})
add_library(skein::idl ALIAS skein_idl)
# The generated code is not warnings-clean: SYSTEM include directory, no skein_warnings.
target_include_directories(skein_idl SYSTEM PUBLIC ${SKEIN_IDL_INCLUDE_DIR})
target_link_libraries(skein_idl PUBLIC fastrtps fastcdr)
# Never in a unity build: generated code, its file-local names are not ours to keep unique.
set_target_properties(skein_idl PROPERTIES POSITION_INDEPENDENT_CODE ON UNITY_BUILD OFF)
