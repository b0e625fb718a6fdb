cmake_minimum_required(VERSION 3.25)  # Debian 12
project(skein VERSION 0.1.0 LANGUAGES CXX)

option(SKEIN_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(SKEIN_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SKEIN_WERROR "Treat warnings as errors" OFF)
# The libFuzzer executables (clang; the fuzz preset). Their bodies, fuzz/src, are built with the
# tests too: the regression test replays the inputs fuzzing found.
option(SKEIN_BUILD_FUZZ "Build the libFuzzer targets (clang, -fsanitize=fuzzer)" OFF)
# Unity builds (several sources per translation unit): much less compile time for a full build
# (the ci, asan and tsan presets), more for an edit-compile cycle (the dev preset keeps it off).
option(SKEIN_UNITY_BUILD "Compile each target's sources in unity batches" OFF)
set(CMAKE_UNITY_BUILD ${SKEIN_UNITY_BUILD})
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings: linked PRIVATE into our own targets only, never leaked to consumers.
add_library(skein_warnings INTERFACE)
target_compile_options(skein_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  $<$<BOOL:${SKEIN_WERROR}>:-Werror>)

add_subdirectory(guidance)
add_subdirectory(scenario)
add_subdirectory(sim)
# The distributed system (Fast DDS 2.9): wire types, adapters, the processes.
add_subdirectory(membership)
add_subdirectory(security)
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(agent)
add_subdirectory(app)
add_subdirectory(obstacle_sensor)
add_subdirectory(supervisor)
add_subdirectory(launcher)

if(SKEIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SKEIN_BUILD_TESTS OR SKEIN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SKEIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
