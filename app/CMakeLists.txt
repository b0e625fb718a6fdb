# What every Skein process shares (options, scenario, participant, the receive gate wiring).
add_library(skein_app_common src/app_common.cpp)
target_include_directories(skein_app_common PUBLIC include)
target_link_libraries(skein_app_common PUBLIC skein_transport skein_agent_core skein_run
                      PRIVATE skein_warnings)
