# The swarm's PKI for DDS Security, made and checked with OpenSSL: no DDS, no clocks of the run.
find_package(OpenSSL 3 REQUIRED)
find_package(tinyxml2 REQUIRED)
add_library(skein_security src/pki.cpp src/documents.cpp)
target_include_directories(skein_security PUBLIC include)
target_link_libraries(skein_security PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2 skein_warnings)
