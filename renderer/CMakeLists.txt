# glint_renderer: the library. Sources are listed by glob so that each module is one .h/.cpp pair.
file(GLOB GLINT_RENDERER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)

# The built-in default scene is scenes/crates.json itself, compiled in, so the two cannot drift apart.
glint_embed_files(glint_builtin_scenes glint::embedded ../scenes/crates.json)

add_library(glint_renderer STATIC ${GLINT_RENDERER_SOURCES})
target_include_directories(glint_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(glint_renderer PUBLIC GLM_FORCE_XYZW_ONLY GLINT_VERSION="${PROJECT_VERSION}")
target_link_libraries(glint_renderer
  PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE glint_warnings glint_shaders glint_builtin_scenes
          PkgConfig::EGL PkgConfig::PNG OpenEXR::OpenEXR PkgConfig::OIIO ${CMAKE_DL_LIBS})
target_include_directories(glint_renderer PRIVATE ${OSMESA_INCLUDE_DIRS})
target_include_directories(glint_renderer SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
# The same configuration in every file that includes tiny_gltf.h (see gltf_tinygltf.cpp).
target_compile_definitions(glint_renderer PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE
                                                  TINYGLTF_NO_EXTERNAL_IMAGE)
