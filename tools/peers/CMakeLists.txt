# The peer samplers (peer_sampler.h): benchmarks and tests compare brdfbake with them; the
# runtime never links them.
add_library(brdfbake_peers STATIC peer_sampler.cpp piecewise_linear_peer.cpp adaptive_cdf_peer.cpp factored_peer.cpp)
target_include_directories(brdfbake_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(brdfbake_peers PUBLIC brdfbake::runtime PRIVATE brdfbake_warnings)
