# Benchmarks (not tests): they print tables for people.
add_executable(brdfbake_benchmark benchmark_bake_sample.cpp)
target_link_libraries(brdfbake_benchmark PRIVATE brdfbake::compiler brdfbake_warnings)
