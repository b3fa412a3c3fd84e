# Benchmarks (not tests): they print tables for people.
add_executable(brdfbake_benchmark benchmark_bake_sample.cpp)
target_link_libraries(brdfbake_benchmark PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
add_executable(brdfbake_paper_table benchmark_paper_table.cpp)
target_link_libraries(brdfbake_paper_table PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
# Not a benchmark: a bound campaign over random materials (see its header).
add_executable(brdfbake_bound_campaign bound_campaign.cpp)
target_link_libraries(brdfbake_bound_campaign PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
add_executable(brdfbake_rebake_benchmark benchmark_rebake.cpp)
target_link_libraries(brdfbake_rebake_benchmark PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
add_executable(brdfbake_open_benchmark benchmark_open.cpp)
target_link_libraries(brdfbake_open_benchmark PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
target_include_directories(brdfbake_open_benchmark SYSTEM PRIVATE ${BRDFBAKE_XXHASH_INCLUDE_DIR})
