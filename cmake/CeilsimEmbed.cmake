# ceilsim_embed(target NAMESPACE ns BASE dir FILES f1 f2 ...)
# Generates a source holding each file's bytes and a lookup
#   std::span<const unsigned char> ns::Find(std::string_view relative_path)
# so that the binary runs from any folder. Rebuilt when a file changes.
function(ceilsim_embed target)
  cmake_parse_arguments(E "" "NAMESPACE;BASE;HEADER" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp)
  set(abs_files)
  foreach(f ${E_FILES})
    list(APPEND abs_files ${E_BASE}/${f})
  endforeach()
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DNS=${E_NAMESPACE} -DHEADER=${E_HEADER}
            -DBASE=${E_BASE} "-DFILES=${E_FILES}" -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
    DEPENDS ${abs_files} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
    COMMENT "Embedding ${E_NAMESPACE} files"
    VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
