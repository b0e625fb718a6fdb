skein_add_test_executable(guidance_test
  SOURCES
    point_mass_test.cpp
    collision_cone_test.cpp
    formation_test.cpp
    swarm_guidance_test.cpp
    separation_index_test.cpp
  OWN_UNIT dg_law_test.cpp  # its polar() is collision_cone_test's
    separation_test.cpp  # its fly() and Start are its own
    formations_test.cpp  # its World is swarm_guidance_test's
  LINK skein_guidance
  DISCOVERY_TIMEOUT 60)
