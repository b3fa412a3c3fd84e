# brdfbake_bake(<target> LIBRARY <library.json> OUTPUT <file> [SHARDS <n>] [OPTIONS <bake flags>...])
#
# A custom target <target> (built by default) that bakes <library.json> into <file> at build
# time with brdfbake::brdfbake. The bake re-runs only when the library, a file it names (a
# measured table) or brdfbake itself changed: `brdfbake bake --depfile` lists them, and
# add_custom_command(DEPFILE) reads that list (Ninja and Makefile generators). A re-run reuses
# every material that did not change. With SHARDS n, n commands each bake a share
# (`--shard i/n`) and one `brdfbake merge` joins them, so the build tool runs the shares in
# parallel; the result is the file one bake gives. Relative paths: LIBRARY from the current
# source folder, OUTPUT from the current build folder.
if(CMAKE_VERSION VERSION_LESS 3.20)
  message(FATAL_ERROR "brdfbake_bake() needs CMake 3.20 or later (DEPFILE with Makefile generators)")
endif()

function(brdfbake_bake target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LIBRARY;OUTPUT;SHARDS" "OPTIONS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "brdfbake_bake(${target}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_LIBRARY OR NOT arg_OUTPUT)
    message(FATAL_ERROR "brdfbake_bake(${target}): LIBRARY and OUTPUT are required")
  endif()
  if(NOT DEFINED arg_SHARDS)
    set(arg_SHARDS 1)
  endif()
  if(NOT arg_SHARDS MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "brdfbake_bake(${target}): SHARDS must be a positive whole number, not '${arg_SHARDS}'")
  endif()
  get_filename_component(library "${arg_LIBRARY}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  get_filename_component(output "${arg_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(tool "$<TARGET_FILE:brdfbake::brdfbake>")
  if(arg_SHARDS EQUAL 1)
    add_custom_command(OUTPUT "${output}"
      COMMAND "${tool}" bake "${library}" -o "${output}" --depfile "${output}.d" ${arg_OPTIONS}
      DEPENDS "${library}" "${tool}"
      DEPFILE "${output}.d"
      COMMENT "brdfbake: baking ${arg_LIBRARY}"
      VERBATIM)
  else()
    math(EXPR last "${arg_SHARDS} - 1")
    set(shards "")
    foreach(i RANGE ${last})
      set(shard "${output}.shard-${i}-of-${arg_SHARDS}")
      add_custom_command(OUTPUT "${shard}"
        COMMAND "${tool}" bake "${library}" -o "${shard}" --shard "${i}/${arg_SHARDS}" --depfile "${shard}.d" ${arg_OPTIONS}
        DEPENDS "${library}" "${tool}"
        DEPFILE "${shard}.d"
        COMMENT "brdfbake: baking share ${i} of ${arg_SHARDS} of ${arg_LIBRARY}"
        VERBATIM)
      list(APPEND shards "${shard}")
    endforeach()
    add_custom_command(OUTPUT "${output}"
      COMMAND "${tool}" merge ${shards} -o "${output}"
      DEPENDS ${shards} "${tool}"
      COMMENT "brdfbake: merging ${arg_SHARDS} shares into ${arg_OUTPUT}"
      VERBATIM)
  endif()
  add_custom_target(${target} ALL DEPENDS "${output}")
  if(TARGET brdfbake)
    add_dependencies(${target} brdfbake)  # in-tree (add_subdirectory): build the command first
  endif()
endfunction()
