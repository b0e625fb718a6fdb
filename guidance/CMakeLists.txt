# The pure guidance core: Eigen and the standard library only (enforced by tests/check_purity.cmake).
add_library(skein_guidance
  src/types.cpp
  src/params.cpp
  src/point_mass.cpp
  src/collision_cone.cpp
  src/dg_law.cpp
  src/formation.cpp
  src/sensing.cpp
  src/separation.cpp
  src/swarm_guidance.cpp
  src/group_adoption.cpp)
add_library(skein::guidance ALIAS skein_guidance)
target_include_directories(skein_guidance PUBLIC include)
target_link_libraries(skein_guidance PUBLIC Eigen3::Eigen PRIVATE skein_warnings)
