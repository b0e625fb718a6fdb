# The launcher's children (ProcessGroup) and their hosts (NetHosts): a library of its own, so that its unit test does not need
# the rest of the launcher (and, through it, the role apps).
add_library(skein_processes src/processes.cpp src/net_hosts.cpp)
target_include_directories(skein_processes PUBLIC include)
target_link_libraries(skein_processes PUBLIC skein_role PRIVATE skein_warnings)

include(GNUInstallDirs)

# skein sim with a link model (one AgentCore per agent, the record as the supervisor builds it):
# its own library, for the same reason.
add_library(skein_linked_sim src/linked_sim.cpp)
target_include_directories(skein_linked_sim PUBLIC include)
target_link_libraries(skein_linked_sim PUBLIC skein_agent_core skein_supervisor_core skein_record
                      PRIVATE skein_warnings)
# The launcher (skein run) and the command line of every role.
add_library(skein_launcher src/run.cpp src/inject.cpp src/bench.cpp src/discovery_bench.cpp src/raw_bench.cpp
            src/fault_injector.cpp src/faults_matrix.cpp src/json_files.cpp src/sweep.cpp)
# Outside the unity batch (SKEIN_UNITY_BUILD): its num() is bench.cpp's; sweep.cpp has many
# small file-local helpers of common names.
set_source_files_properties(src/faults_matrix.cpp src/sweep.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(skein_launcher PUBLIC include)
# skein swarm-bench finds the project's scenarios from anywhere (installed, else the source tree).
target_compile_definitions(skein_launcher PRIVATE
  SKEIN_SCENARIOS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/skein/scenarios"
  SKEIN_SCENARIOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(skein_launcher PUBLIC skein_processes skein_linked_sim skein_role skein_supervisor_core skein_supervisor_app skein_simulator
                      PRIVATE skein_warnings)

add_executable(skein src/main.cpp)
target_link_libraries(skein PRIVATE skein_launcher skein_agent_app skein_radar_app
                      skein_supervisor_app skein_simulator skein_record skein_scenario skein_security CLI11::CLI11
                      skein_warnings)
