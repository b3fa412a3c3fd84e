# The test renderer (issue 30): its core is a library the renderer and the tests link; it uses
# Debian's libpng and OpenEXR for its images and the peers for the samplers it compares.
find_package(PNG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
add_library(brdfbake_render_core STATIC scene.cpp image.cpp path_tracer.cpp)
target_include_directories(brdfbake_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(brdfbake_render_core PUBLIC brdfbake_peers brdfbake::runtime PRIVATE PNG::PNG OpenEXR::OpenEXR Threads::Threads brdfbake_warnings)
