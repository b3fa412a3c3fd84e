# The offline compiler: material library parsing, quadtree building, file writing; and the
# `brdfbake` command line.
# Sources by stage of the bake pipeline: library/ parses the material library, model/ holds
# what only the bake asks of a model, image/ evaluates a slice, albedo/ normalises it, tree/
# builds its quadtree, output/ writes the file, cache/ keys what decides a material's bytes,
# pipeline/ runs the stages over a thread pool.
include(${PROJECT_SOURCE_DIR}/cmake/bake_source_hash.cmake)
brdfbake_bake_source_hash(BRDFBAKE_BAKE_SOURCE_HASH)
configure_file(src/cache/bake_source_hash.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cache/bake_source_hash.h @ONLY)
add_library(brdfbake_compiler
  src/library/material_library.cpp
  src/library/merl_file.cpp
  src/library/model_parameters.cpp
  src/library/random_material.cpp
  src/model/cross_section_kinks.cpp
  src/image/evaluation_image.cpp
  src/albedo/albedo_quadrature.cpp
  src/albedo/axial_albedo.cpp
  src/albedo/half_vector_albedo.cpp
  src/albedo/measured_albedo.cpp
  src/tree/quadtree_builder.cpp
  src/cache/bake_key.cpp
  src/output/baked_file_reader.cpp
  src/output/baked_file_writer.cpp
  src/output/section_store.cpp
  src/pipeline/bake.cpp
  src/pipeline/thread_pool.cpp)
add_library(brdfbake::compiler ALIAS brdfbake_compiler)
target_include_directories(brdfbake_compiler
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>  # white-box tests reach the stages
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(brdfbake_compiler SYSTEM PRIVATE ${BRDFBAKE_XXHASH_INCLUDE_DIR})
target_include_directories(brdfbake_compiler PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(brdfbake_compiler
  PUBLIC brdfbake::runtime flatbuffers::flatbuffers
  PRIVATE zstd::libzstd_shared Threads::Threads $<BUILD_INTERFACE:brdfbake_warnings>)
set_target_properties(brdfbake_compiler PROPERTIES EXPORT_NAME compiler)
install(DIRECTORY include/brdfbake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(brdfbake cli/main.cpp cli/inspect_command.cpp cli/sample_command.cpp cli/bake_command.cpp cli/models_command.cpp
  cli/verify_command.cpp cli/diff_command.cpp)
target_link_libraries(brdfbake PRIVATE brdfbake::compiler CLI11::CLI11 spdlog::spdlog brdfbake_warnings)
add_executable(brdfbake::brdfbake ALIAS brdfbake)  # the name brdfbake_bake() calls, in-tree as installed
