# The supervisor's bookkeeping without DDS: rebuilds the simulator's RunRecord from samples.
add_library(skein_supervisor_core src/record_assembler.cpp src/resume.cpp src/timing_report.cpp)
target_include_directories(skein_supervisor_core PUBLIC include)
target_link_libraries(skein_supervisor_core PUBLIC skein_membership skein_record PRIVATE skein_warnings)

# The supervisor process.
add_library(skein_supervisor_app src/supervisor_app.cpp)
target_include_directories(skein_supervisor_app PUBLIC include)
target_link_libraries(skein_supervisor_app PUBLIC skein_supervisor_core skein_role
                      PRIVATE skein_warnings)
