# Generates the C++ header of the baked-file schema with Debian's flatc (the package ships no
# BuildFlatBuffers.cmake, so this is a plain custom command).
set(BRDFBAKE_SCHEMA ${CMAKE_CURRENT_SOURCE_DIR}/baked_library.fbs)
set(BRDFBAKE_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(BRDFBAKE_GENERATED_HEADER ${BRDFBAKE_GENERATED_DIR}/brdfbake/baked_library_generated.h)
add_custom_command(
  OUTPUT ${BRDFBAKE_GENERATED_HEADER}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${BRDFBAKE_GENERATED_DIR}/brdfbake
  COMMAND flatbuffers::flatc --cpp --scoped-enums --gen-mutable -o ${BRDFBAKE_GENERATED_DIR}/brdfbake ${BRDFBAKE_SCHEMA}
  DEPENDS ${BRDFBAKE_SCHEMA} flatbuffers::flatc
  COMMENT "flatc: baked_library.fbs")
add_custom_target(brdfbake_schema_generate DEPENDS ${BRDFBAKE_GENERATED_HEADER})

add_library(brdfbake_schema INTERFACE)
add_library(brdfbake::schema ALIAS brdfbake_schema)
add_dependencies(brdfbake_schema brdfbake_schema_generate)
target_include_directories(brdfbake_schema SYSTEM INTERFACE $<BUILD_INTERFACE:${BRDFBAKE_GENERATED_DIR}>)
target_include_directories(brdfbake_schema INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfbake_schema INTERFACE flatbuffers::flatbuffers)
set_target_properties(brdfbake_schema PROPERTIES EXPORT_NAME schema)
install(DIRECTORY include/brdfbake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${BRDFBAKE_GENERATED_HEADER} baked_library.fbs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/brdfbake)
