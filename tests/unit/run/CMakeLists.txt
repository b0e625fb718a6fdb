# Unit tests of skein_run: separations, violation monitor, summary, run folders, plots, compare.
add_executable(run_test
  separations_test.cpp
  summary_test.cpp
  run_folder_test.cpp
  compare_test.cpp
  plots_test.cpp
  output_paths_test.cpp)
target_include_directories(run_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(run_test PRIVATE skein_run GTest::gtest GTest::gtest_main skein_warnings)
gtest_discover_tests(run_test PROPERTIES LABELS "unit")
