# Unit tests of skein_record: separations, violation monitor, summary, run folders, plots, compare.
add_executable(record_test
  separations_test.cpp
  summary_test.cpp
  run_folder_test.cpp
  compare_test.cpp
  plots_test.cpp
  output_paths_test.cpp)
target_include_directories(record_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(record_test PRIVATE skein_record GTest::gtest GTest::gtest_main skein_warnings)
gtest_discover_tests(record_test PROPERTIES LABELS "unit")
