add_executable(guidance_test
  point_mass_test.cpp
  collision_cone_test.cpp
  dg_law_test.cpp
  formation_test.cpp
  swarm_guidance_test.cpp)
target_link_libraries(guidance_test PRIVATE skein_guidance GTest::gtest_main skein_warnings)
gtest_discover_tests(guidance_test PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
