# Unit tests of skein_record: separations, violation monitor, summary, run folders, plots, compare.
skein_add_test_executable(record_test
  SOURCES
    separations_test.cpp
    summary_test.cpp
    run_folder_test.cpp
    plots_test.cpp
    output_paths_test.cpp
  OWN_UNIT compare_test.cpp  # its no_plots() is run_folder_test's
  LINK skein_record GTest::gtest)
target_include_directories(record_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
