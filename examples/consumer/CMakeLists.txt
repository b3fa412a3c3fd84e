# A renderer's build using the installed brdfbake package: it bakes its material library at
# build time and links the runtime. Configure with -DCMAKE_PREFIX_PATH=<brdfbake's prefix>.
cmake_minimum_required(VERSION 3.20)
project(brdfbake_consumer LANGUAGES CXX)

find_package(brdfbake 0.1 CONFIG REQUIRED)

brdfbake_bake(consumer_materials LIBRARY materials.json OUTPUT materials.brdfbake OPTIONS --slices 16)
brdfbake_bake(consumer_materials_sharded LIBRARY materials.json OUTPUT sharded.brdfbake SHARDS 2 OPTIONS --slices 16)

add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_17)
target_link_libraries(consumer PRIVATE brdfbake::runtime)
add_dependencies(consumer consumer_materials consumer_materials_sharded)
