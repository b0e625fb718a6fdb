# What every role shares about its peers, without DDS: the sample as plain values, who is alive,
# and the cross-check of group decisions.
add_library(skein_membership src/peer_watch.cpp src/decision_check.cpp)
target_include_directories(skein_membership PUBLIC include)
target_link_libraries(skein_membership PUBLIC skein_guidance PRIVATE skein_warnings)
