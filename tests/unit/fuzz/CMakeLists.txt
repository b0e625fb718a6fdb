# The fuzz targets' regression inputs and seeds replayed in the ordinary build (no libFuzzer).
skein_add_test_executable(fuzz_regression_test
  SOURCES regression_test.cpp
  LINK skein_fuzz_targets
  TIMEOUT 120)
target_compile_definitions(fuzz_regression_test PRIVATE
  SKEIN_FUZZ_REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz_regressions"
  SKEIN_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")
