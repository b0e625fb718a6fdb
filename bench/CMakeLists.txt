# Benchmarks (Google Benchmark). Not tests: they print figures, they assert nothing.
find_package(benchmark REQUIRED)
add_executable(bench_guidance bench_guidance.cpp)
target_link_libraries(bench_guidance PRIVATE skein_simulator skein_scenario benchmark::benchmark
                      skein_warnings)
target_compile_definitions(bench_guidance PRIVATE SKEIN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
