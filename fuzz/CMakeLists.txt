# Fuzzing (docs/development.md, "Fuzzing"). The targets' bodies are plain functions in
# skein_fuzz_targets: the regression test of the ordinary build (tests/unit/fuzz) links them and
# replays tests/fuzz_regressions/<target>/ and fuzz/corpus/<target>/. The libFuzzer executables
# fuzz_<target> exist only with SKEIN_BUILD_FUZZ (the fuzz preset: clang, -fsanitize=fuzzer,
# address,undefined); the target skein_fuzz builds them all and nothing else.
add_library(skein_fuzz_targets STATIC
  src/targets.cpp
  src/fuzz_fail.cpp
  src/scenario_targets.cpp
  src/transport_targets.cpp)
target_include_directories(skein_fuzz_targets PUBLIC include)
target_link_libraries(skein_fuzz_targets PUBLIC skein_scenario skein_transport PRIVATE skein_warnings)

if(SKEIN_BUILD_FUZZ)
  add_custom_target(skein_fuzz COMMENT "every libFuzzer target")
  foreach(target IN ITEMS scenario_loader set_and_faults journal wire_gate)
    add_executable(fuzz_${target} main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE SKEIN_FUZZ_ONE=skein::fuzz::${target}_one)
    target_link_libraries(fuzz_${target} PRIVATE skein_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(skein_fuzz fuzz_${target})
  endforeach()
endif()
