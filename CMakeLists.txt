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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
find_package(FlatBuffers CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Debian's libxxhash-dev, used header-only (XXH_INLINE_ALL): checksums and bake keys, no link.
find_path(BRDFBAKE_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)

# Warnings for our own targets only (generated and third-party headers are SYSTEM).
add_library(brdfbake_warnings INTERFACE)
target_compile_options(brdfbake_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<BOOL:${BRDFBAKE_WERROR}>:-Werror>)

add_subdirectory(schema)
add_subdirectory(runtime)
add_subdirectory(compiler)
include(cmake/brdfbakeBake.cmake)  # brdfbake_bake(), in-tree as for installed users

# The installed package: cmake --install BUILD --prefix P gives P/bin/brdfbake, the libraries,
# the headers and P/lib/cmake/brdfbake/ for find_package(brdfbake CONFIG).
set(BRDFBAKE_PACKAGE_DIR lib/cmake/brdfbake)
install(TARGETS brdfbake_schema brdfbake_runtime brdfbake_compiler brdfbake EXPORT brdfbakeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT brdfbakeTargets NAMESPACE brdfbake:: DESTINATION ${BRDFBAKE_PACKAGE_DIR})
configure_package_config_file(cmake/brdfbakeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/brdfbakeConfig.cmake
                              INSTALL_DESTINATION ${BRDFBAKE_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/brdfbakeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/brdfbakeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/brdfbakeConfigVersion.cmake
              cmake/brdfbakeBake.cmake DESTINATION ${BRDFBAKE_PACKAGE_DIR})
if(BRDFBAKE_BUILD_TOOLS OR BRDFBAKE_BUILD_TESTS)
  add_subdirectory(tools/peers)  # the samplers brdfbake is compared with
  add_subdirectory(tools/render)  # the test renderer's core
endif()
if(BRDFBAKE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(BRDFBAKE_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
