# Benchmarks (not tests): they print tables for people.
add_executable(brdfbake_benchmark benchmark_bake_sample.cpp)
target_link_libraries(brdfbake_benchmark PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
add_executable(brdfbake_paper_table benchmark_paper_table.cpp)
target_link_libraries(brdfbake_paper_table PRIVATE brdfbake::compiler CLI11::CLI11 brdfbake_warnings)
