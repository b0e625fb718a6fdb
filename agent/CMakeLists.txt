# The agent's logic without DDS (lockstep barrier + guidance step): testable in one process.
add_library(skein_agent_core src/agent_core.cpp src/decision_check.cpp src/peer_watch.cpp)
target_include_directories(skein_agent_core PUBLIC include)
target_link_libraries(skein_agent_core PUBLIC skein_guidance skein_scenario PRIVATE skein_warnings)

# The agent process (DDS wiring around AgentCore).
add_library(skein_agent_app src/agent_app.cpp)
target_include_directories(skein_agent_app PUBLIC include)
target_link_libraries(skein_agent_app PUBLIC skein_app_common skein_agent_core skein_simulator
                      PRIVATE skein_warnings)
