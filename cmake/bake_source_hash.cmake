# BRDFBAKE_BAKE_SOURCE_HASH: a SHA-256 over the path and content of every file that decides
# what a bake writes (the compiler, the runtime's models and checks, the schema). An incremental
# bake reuses a material only when this matches, so a changed bake never reuses stale sections.
# CMake re-runs (and the hash follows) whenever one of those files changes.
function(brdfbake_bake_source_hash out_var)
  file(GLOB_RECURSE files LIST_DIRECTORIES false CONFIGURE_DEPENDS
       "${PROJECT_SOURCE_DIR}/compiler/*" "${PROJECT_SOURCE_DIR}/runtime/*" "${PROJECT_SOURCE_DIR}/schema/*")
  list(SORT files)
  set(digest "")
  foreach(f IN LISTS files)
    file(SHA256 "${f}" h)
    file(RELATIVE_PATH rel "${PROJECT_SOURCE_DIR}" "${f}")
    string(APPEND digest "${rel} ${h}\n")
  endforeach()
  set_property(DIRECTORY "${PROJECT_SOURCE_DIR}" APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${files})
  string(SHA256 all "${digest}")
  set(${out_var} "${all}" PARENT_SCOPE)
endfunction()
