# The launcher's children (ProcessGroup): a library of its own, so that its unit test does not need
# the rest of the launcher (and, through it, the role apps).
add_library(skein_processes src/processes.cpp)
target_include_directories(skein_processes PUBLIC include)
target_link_libraries(skein_processes PUBLIC skein_role PRIVATE skein_warnings)

# The launcher (skein run) and the command line of every role.
add_library(skein_launcher src/run.cpp src/inject.cpp src/bench.cpp
            src/fault_injector.cpp src/faults_matrix.cpp src/json_files.cpp)
# Outside the unity batch (SKEIN_UNITY_BUILD): its num() is bench.cpp's.
set_source_files_properties(src/faults_matrix.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(skein_launcher PUBLIC include)
target_link_libraries(skein_launcher PUBLIC skein_processes skein_role skein_supervisor_core skein_supervisor_app skein_simulator
                      PRIVATE skein_warnings)

add_executable(skein src/main.cpp)
target_link_libraries(skein PRIVATE skein_launcher skein_agent_app skein_radar_app
                      skein_supervisor_app skein_simulator skein_record skein_scenario CLI11::CLI11
                      skein_warnings)
