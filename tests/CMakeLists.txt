find_package(GTest REQUIRED)
include(SkeinTests)  # skein_add_test_executable, the target skein_unit_tests

# Each unit-test folder owns its CMakeLists.txt.
add_subdirectory(unit/guidance)
add_subdirectory(unit/scenario)
add_subdirectory(unit/record)
add_subdirectory(unit/sim)
add_subdirectory(unit/membership)
add_subdirectory(unit/security)
add_subdirectory(unit/transport)
add_subdirectory(unit/app)
add_subdirectory(unit/agent)
add_subdirectory(unit/supervisor)
add_subdirectory(unit/launcher)
add_subdirectory(unit/obstacle_sensor)
add_subdirectory(unit/fuzz)

# guidance/ is pure: only the standard library, Eigen and its own headers.
add_test(NAME guidance.purity
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/guidance
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_purity.cmake)
set_tests_properties(guidance.purity PROPERTIES LABELS "unit")
# The purity check itself must be able to fail: run it on a fixture that includes DDS and <chrono>.
add_test(NAME guidance.purity_check_rejects_impure
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/impure
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_purity.cmake)
set_tests_properties(guidance.purity_check_rejects_impure PROPERTIES WILL_FAIL TRUE LABELS "unit")

# The command line end to end: exit codes, error messages, nothing written on bad input.
add_test(NAME layering
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering PROPERTIES LABELS "unit")
add_test(NAME layering_check_rejects_upward_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/layering
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering_check_rejects_upward_includes PROPERTIES WILL_FAIL TRUE LABELS "unit")
add_test(NAME cli.end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:skein>
                 ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(cli.end_to_end PROPERTIES LABELS "cli" TIMEOUT 120)
add_subdirectory(lint)
add_subdirectory(process)

skein_check_test_executables(${CMAKE_CURRENT_SOURCE_DIR})
