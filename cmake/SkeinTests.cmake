# Test executables (GoogleTest). Every test executable goes through skein_add_test_executable, so
# that the target skein_unit_tests lists every executable whose tests carry the label "unit": the
# asan and tsan presets build that target only (see CMakePresets.json, docs/development.md).
#
#   skein_add_test_executable(<name>
#     SOURCES <file>...                 # the test sources
#     [LINK <library>...]               # linked PRIVATE, besides GTest::gtest_main and skein_warnings
#     [LABEL <label>]                   # ctest label of every discovered test; default "unit"
#     [TIMEOUT <seconds>]               # per test; default: the test preset's (300 s)
#     [DISCOVERY_TIMEOUT <seconds>]     # of gtest_discover_tests; default: its own (5 s)
#     [OWN_UNIT <file>...])             # sources kept out of the unity batch (see below)
#
# Anything else (compile definitions, include directories) is set on <name> after the call.
# With SKEIN_UNITY_BUILD (the ci, asan and tsan presets) the sources of one executable are compiled
# as one translation unit (up to 8 per unit): names at namespace scope, also in anonymous
# namespaces and static ones, must be unique across the sources of one test executable. A source
# that defines such a name like another one (a helper `contains`, say) either renames it or is
# listed under OWN_UNIT: it is then compiled on its own, which costs its headers once more.
include_guard(GLOBAL)
include(GoogleTest)

if(NOT TARGET skein_unit_tests)
  add_custom_target(skein_unit_tests COMMENT "every executable of the tests labelled unit")
endif()

function(skein_add_test_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL;TIMEOUT;DISCOVERY_TIMEOUT"
                        "SOURCES;LINK;OWN_UNIT")
  if(arg_UNPARSED_ARGUMENTS OR NOT arg_SOURCES)
    message(FATAL_ERROR "skein_add_test_executable(${name}): SOURCES required; unknown: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_LABEL)
    set(arg_LABEL unit)
  endif()
  add_executable(${name} ${arg_SOURCES} ${arg_OWN_UNIT})
  if(arg_OWN_UNIT)
    set_source_files_properties(${arg_OWN_UNIT} TARGET_DIRECTORY ${name}
                                PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
  target_link_libraries(${name} PRIVATE ${arg_LINK} GTest::gtest_main skein_warnings)
  set_target_properties(${name} PROPERTIES SKEIN_TEST_LABEL "${arg_LABEL}")
  set(props LABELS "${arg_LABEL}")
  if(arg_TIMEOUT)
    list(APPEND props TIMEOUT ${arg_TIMEOUT})
  endif()
  set(discovery)
  if(arg_DISCOVERY_TIMEOUT)
    set(discovery DISCOVERY_TIMEOUT ${arg_DISCOVERY_TIMEOUT})
  endif()
  gtest_discover_tests(${name} PROPERTIES ${props} ${discovery})
  if(arg_LABEL STREQUAL "unit")
    add_dependencies(skein_unit_tests ${name})
  endif()
endfunction()

# Fails the configure if an executable under <dir> was not made by skein_add_test_executable: its
# tests could silently drop out of the asan run (not built there, hence not listed).
function(skein_check_test_executables dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    get_target_property(label ${t} SKEIN_TEST_LABEL)
    if(type STREQUAL "EXECUTABLE" AND NOT label)
      message(FATAL_ERROR "test executable ${t} (${dir}): make it with skein_add_test_executable "
                          "(cmake/SkeinTests.cmake), not add_executable")
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    skein_check_test_executables(${d})
  endforeach()
endfunction()
