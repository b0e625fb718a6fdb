# Scenario files: YAML → plain structs (yaml-cpp), validation with file/line/key, canonical form, hash.
add_library(skein_scenario
  src/scenario.cpp
  src/overrides.cpp
  src/yaml_io.cpp
  src/text_util.cpp
  src/canonical.cpp
  src/conversion.cpp
  src/feasibility.cpp
  src/faults.cpp
  src/network.cpp)
add_library(skein::scenario ALIAS skein_scenario)
target_include_directories(skein_scenario PUBLIC include)
target_link_libraries(skein_scenario PUBLIC skein_guidance PRIVATE yaml-cpp skein_warnings)
