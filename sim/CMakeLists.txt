# Run folders: separations, summary.json, CSVs, gnuplot plots, comparison. Shared by the
# reference simulator and (later) the supervisor.
add_library(skein_record
  src/run_folder.cpp
  src/run_record.cpp
  src/separations.cpp
  src/summary.cpp
  src/plots.cpp
  src/compare.cpp
  src/output_paths.cpp)
# Outside the unity batch (SKEIN_UNITY_BUILD): its kInf is summary.cpp's.
set_source_files_properties(src/plots.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_library(skein::record ALIAS skein_record)
target_include_directories(skein_record PUBLIC include)
target_link_libraries(skein_record PUBLIC skein_scenario skein_guidance nlohmann_json::nlohmann_json
                      PRIVATE skein_warnings)

# The single-process reference simulator and the Monte-Carlo driver. Never links DDS.
add_library(skein_simulator
  src/simulator.cpp
  src/montecarlo.cpp)
add_library(skein::simulator ALIAS skein_simulator)
target_include_directories(skein_simulator PUBLIC include)
target_link_libraries(skein_simulator PUBLIC skein_record skein_scenario skein_guidance
                      PRIVATE skein_warnings)
