# glint_embed_files(TARGET NAMESPACE FILES...) turns text files into a generated C++ source with one
# std::string_view per file, so the binary carries its shaders and built-in scene without runtime paths.
function(glint_embed_files target namespace)
  set(out_cpp ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp)
  set(inputs)
  foreach(f IN LISTS ARGN)
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  endforeach()
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out_cpp} -DNAMESPACE=${namespace} "-DINPUTS=${inputs}"
            -P ${PROJECT_SOURCE_DIR}/cmake/GlintEmbedScript.cmake
    DEPENDS ${inputs} ${PROJECT_SOURCE_DIR}/cmake/GlintEmbedScript.cmake
    COMMENT "Embedding ${target} files"
    VERBATIM)
  add_library(${target} STATIC ${out_cpp})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
