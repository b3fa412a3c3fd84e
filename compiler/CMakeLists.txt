# The offline compiler: material library parsing, quadtree building, file writing; and the
# `brdfbake` command line.
add_library(brdfbake_compiler
  src/albedo_quadrature.cpp
  src/bake.cpp
  src/baked_file_writer.cpp
  src/evaluation_image.cpp
  src/half_vector_albedo.cpp
  src/axial_albedo.cpp
  src/cross_section_kinks.cpp
  src/material_library.cpp
  src/merl_file.cpp
  src/model_parameters.cpp
  src/quadtree_builder.cpp
  src/random_material.cpp
  src/thread_pool.cpp)
add_library(brdfbake::compiler ALIAS brdfbake_compiler)
target_include_directories(brdfbake_compiler
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(brdfbake_compiler
  PUBLIC brdfbake::runtime flatbuffers::flatbuffers
  PRIVATE zstd::libzstd_shared Threads::Threads brdfbake_warnings)

add_executable(brdfbake cli/main.cpp cli/inspect_command.cpp cli/sample_command.cpp cli/bake_command.cpp cli/models_command.cpp)
target_link_libraries(brdfbake PRIVATE brdfbake::compiler CLI11::CLI11 spdlog::spdlog brdfbake_warnings)
