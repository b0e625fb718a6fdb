# The role skeleton every process uses: its options, scenario, participant and receive path.
add_library(skein_role src/options.cpp src/role.cpp)
target_include_directories(skein_role PUBLIC include)
target_link_libraries(skein_role PUBLIC skein_transport skein_membership skein_scenario skein_security
                      PRIVATE CLI11::CLI11 skein_warnings)
