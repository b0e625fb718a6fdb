# The radar process.
add_library(skein_radar_app src/radar_app.cpp)
target_include_directories(skein_radar_app PUBLIC include)
target_link_libraries(skein_radar_app PUBLIC skein_app_common skein_simulator PRIVATE skein_warnings)
