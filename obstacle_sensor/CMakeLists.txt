# Which agents' tracks go out together, and when (no DDS): testable in one process.
add_library(skein_radar_core src/frame_assembler.cpp)
target_include_directories(skein_radar_core PUBLIC include)
target_link_libraries(skein_radar_core PUBLIC skein_guidance PRIVATE skein_warnings)

# The radar process.
add_library(skein_radar_app src/radar_app.cpp)
target_include_directories(skein_radar_app PUBLIC include)
target_link_libraries(skein_radar_app PUBLIC skein_role skein_radar_core
                      PRIVATE skein_warnings)
