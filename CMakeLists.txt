cmake_minimum_required(VERSION 3.20)
project(brdfbake VERSION 0.1.0 LANGUAGES CXX)

# Tests and tools are built by default only when brdfbake is the top-level project, not when a
# renderer pulls it in with add_subdirectory.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(BRDFBAKE_TOP_LEVEL ON)
else()
  set(BRDFBAKE_TOP_LEVEL OFF)
endif()
option(BRDFBAKE_BUILD_TESTS "Build the GoogleTest suite" ${BRDFBAKE_TOP_LEVEL})
option(BRDFBAKE_BUILD_TOOLS "Build the benchmark programs in tools/" ${BRDFBAKE_TOP_LEVEL})
option(BRDFBAKE_WERROR "Treat warnings as errors (CI turns this on)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(BRDFBAKE_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(FlatBuffers CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only (generated and third-party headers are SYSTEM).
add_library(brdfbake_warnings INTERFACE)
target_compile_options(brdfbake_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<BOOL:${BRDFBAKE_WERROR}>:-Werror>)

add_subdirectory(schema)
add_subdirectory(runtime)
add_subdirectory(compiler)
if(BRDFBAKE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(BRDFBAKE_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
