# The runtime a renderer links: open + verify + map a baked file, sample / pdf / eval.
# Depends on the FlatBuffers headers and zstd only.
add_library(brdfbake_runtime
  src/alias_table.cpp
  src/nearest_azimuth.cpp
  src/nearest_elevation.cpp
  src/library.cpp
  src/mapped_file.cpp
  src/measured_table.cpp
  src/material.cpp)
add_library(brdfbake::runtime ALIAS brdfbake_runtime)
target_include_directories(brdfbake_runtime
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(brdfbake_runtime SYSTEM PRIVATE ${BRDFBAKE_XXHASH_INCLUDE_DIR})
target_link_libraries(brdfbake_runtime
  PUBLIC brdfbake::schema
  PRIVATE zstd::libzstd_shared $<BUILD_INTERFACE:brdfbake_warnings>)
set_target_properties(brdfbake_runtime PROPERTIES EXPORT_NAME runtime)
install(DIRECTORY include/brdfbake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
