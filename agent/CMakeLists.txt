# The agent's logic without DDS (lockstep barrier + guidance step, the rejoin rule): testable in
# one process.
add_library(skein_agent_core src/agent_core.cpp)
target_include_directories(skein_agent_core PUBLIC include)
target_link_libraries(skein_agent_core PUBLIC skein_guidance skein_scenario skein_membership
                      PRIVATE skein_warnings)

# The agent process (DDS wiring around AgentCore).
add_library(skein_agent_app src/agent_app.cpp)
target_include_directories(skein_agent_app PUBLIC include)
target_link_libraries(skein_agent_app PUBLIC skein_role skein_agent_core
                      PRIVATE skein_warnings)
