include(GoogleTest)
add_executable(brdfbake_tests
  albedo_quadrature_test.cpp
  axial_albedo_test.cpp
  gauss_kronrod_test.cpp
  half_vector_albedo_test.cpp
  incremental_bake_test.cpp
  integrity_test.cpp
  library_open_test.cpp
  alias_table_test.cpp
  slice_sampler_test.cpp
  section_filter_test.cpp
  bad_input_test.cpp
  bake_determinism_test.cpp
  bake_test.cpp
  chi_square_test.cpp
  coupled_test.cpp
  diff_test.cpp
  command_line_test.cpp
  disk_geometry_test.cpp
  elementary_test.cpp
  evaluation_image_test.cpp
  material_library_test.cpp
  measured_albedo_test.cpp
  measured_half_test.cpp
  merl_test.cpp
  model_id_test.cpp
  model_stress_test.cpp
  model_fuzz_test.cpp
  one_evaluation_sampler_test.cpp
  peer_sampler_test.cpp
  render_test.cpp
  nearest_azimuth_test.cpp
  nearest_elevation_test.cpp
  poulin_fournier_test.cpp
  energy_test.cpp
  htsg_series_test.cpp
  quadtree_bounds_test.cpp
  quadtree_builder_test.cpp
  rgb_luminance_test.cpp
  runtime_header_test.cpp
  sample_allocation_test.cpp
  sample_consistency_test.cpp
  shared_table_test.cpp
  chi_square.cpp
  test_support.cpp)
find_package(PNG REQUIRED)  # the renderer's PNGs are read back
target_link_libraries(brdfbake_tests PRIVATE brdfbake::compiler brdfbake_peers brdfbake_render_core PNG::PNG GTest::gtest_main zstd::libzstd_shared brdfbake_warnings)
target_include_directories(brdfbake_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src  # white-box tests of runtime parts
  ${PROJECT_SOURCE_DIR}/tools)  # the synthetic tables the benchmarks share
target_compile_definitions(brdfbake_tests PRIVATE BRDFBAKE_CLI="$<TARGET_FILE:brdfbake>"
                                                   BRDFBAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(brdfbake_tests brdfbake)
gtest_discover_tests(brdfbake_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The installed package from outside: install this build into a temporary prefix, then build
# and run examples/consumer with brdfbake_bake() (Makefile and Ninja generators).
add_test(NAME ConsumerPackage.InstallsBakesAtBuildTimeAndRebuildsOnlyWhatChanged
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/consumer_check.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ConsumerPackage.InstallsBakesAtBuildTimeAndRebuildsOnlyWhatChanged PROPERTIES TIMEOUT 600)
