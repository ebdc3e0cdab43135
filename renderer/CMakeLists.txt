# The renderer library, one static library per wing. Dependencies point one way only, and each wing links its
# system libraries PRIVATE, so the linker (not review) keeps the layers apart (docs/dev/architecture.md):
#
#   cli -> render, reference, compare, loaders -> gl, shading, scene, image -> base
#
# A wing's sources are its folder's *.cpp (one .h/.cpp pair per module).
function(glint_wing target folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(${target} STATIC ${sources} ${ARGN})
  target_link_libraries(${target} PRIVATE glint_warnings)
endfunction()

# base: errors, atomic files, strict JSON, the render options table and settings. Position-independent, as is
# image_core, because the OpenImageIO module links both.
glint_wing(glint_base base)
target_include_directories(glint_base PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(glint_base PUBLIC GLM_FORCE_XYZW_ONLY GLINT_VERSION="${PROJECT_VERSION}")
target_link_libraries(glint_base PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt)
set_target_properties(glint_base PROPERTIES POSITION_INDEPENDENT_CODE ON)

# image: the Image type, colour curves and quantisation (image_core, shared with the OpenImageIO module), and the
# codecs behind image_io.h: libpng, libjpeg, libwebp and OpenEXR only here.
add_library(glint_image_core STATIC image/color.cpp image/quantize.cpp)
target_link_libraries(glint_image_core PUBLIC glint_base PRIVATE glint_warnings)
set_target_properties(glint_image_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(glint_image STATIC image/crate_texture.cpp image/pass_layers.cpp image/tone_map.cpp image/mipmap.cpp image/resample.cpp image/image_io.cpp image/png_codec.cpp image/png_decode.cpp image/run_length_deflate.cpp image/streamed_png.cpp
                               image/jpeg_codec.cpp image/webp_codec.cpp image/exr_codec.cpp
                               image/oiio_codec.cpp)
target_link_libraries(glint_image PUBLIC glint_image_core PRIVATE glint_warnings Threads::Threads PkgConfig::PNG PkgConfig::ZLIB
                                                                  PkgConfig::JPEG PkgConfig::WEBP
                                                                  OpenEXR::OpenEXR OpenEXR::OpenEXRCore ${CMAKE_DL_LIBS})

# libglint_oiio.so beside the glint executable, loaded on first use (image/oiio_codec.cpp): it carries its own
# copy of what it needs of glint (image_core, base), so executables need not export their symbols to it. Only
# the entry point is visible, and nothing of the static libraries is re-exported.
add_library(glint_oiio MODULE image/oiio_module.cpp)
target_link_libraries(glint_oiio PRIVATE glint_image_core glint_warnings PkgConfig::OIIO)
target_link_options(glint_oiio PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(glint_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                            CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The renderer also knows where the build put the module, for executables elsewhere in the build tree (tests).
set_source_files_properties(image/oiio_codec.cpp PROPERTIES
                            COMPILE_DEFINITIONS GLINT_OIIO_MODULE_PATH="$<TARGET_FILE:glint_oiio>")
add_dependencies(glint_image glint_oiio)

# scene: the engine-neutral Scene model, built-in meshes, camera maths, the validator.
glint_wing(glint_scene scene)
target_link_libraries(glint_scene PUBLIC glint_base)

# loaders: JSON scenes and the front door (scene_loader.h); loaders/gltf: glTF 2.0, tinygltf only there.
glint_wing(glint_gltf loaders/gltf)
target_link_libraries(glint_gltf PUBLIC glint_scene PRIVATE draco::draco meshoptimizer::meshoptimizer)
target_include_directories(glint_gltf SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
# The same configuration in every file that includes tiny_gltf.h (see loaders/gltf/tinygltf.cpp).
target_compile_definitions(glint_gltf PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE
                                              TINYGLTF_NO_EXTERNAL_IMAGE)

# The built-in default scene is scenes/crates.json itself, compiled in, so the two cannot drift apart.
glint_embed_files(glint_builtin_scenes glint::embedded ../scenes/crates.json)
glint_wing(glint_loaders loaders)
target_link_libraries(glint_loaders PUBLIC glint_scene glint_gltf PRIVATE glint_builtin_scenes)

# compare: the image comparator, its metrics and the JUnit writer.
glint_wing(glint_compare compare)
target_link_libraries(glint_compare PUBLIC glint_image)

# gl: EGL, OSMesa and the GL function table only here; RAII objects, the state cache, programs, uniform blocks,
# the shader feature table and the GLSL assembly (the shaders are embedded here).
glint_wing(glint_gl gl)
target_link_libraries(glint_gl PUBLIC glint_base PRIVATE glint_shaders PkgConfig::EGL ${CMAKE_DL_LIBS})
target_include_directories(glint_gl PRIVATE ${OSMESA_INCLUDE_DIRS})

# shading: what both engines take the same way: the camera and lights in view space, textures as decoded.
glint_wing(glint_shading shading)
target_link_libraries(glint_shading PUBLIC glint_scene glint_image)

# render: a validated Scene + settings -> GPU resources -> frame -> linear Image.
glint_wing(glint_render render)
target_link_libraries(glint_render PUBLIC glint_gl glint_shading glint_scene glint_image PRIVATE Threads::Threads)

# reference: the CPU reference engine, double precision, no GL (docs/dev/reference.md).
glint_wing(glint_reference reference)
target_link_libraries(glint_reference PUBLIC glint_shading glint_scene glint_image PRIVATE Threads::Threads)

# batch: manifests, output templates and shards (docs/batch.md, "Batch rendering"); no GL, no scene loading.
glint_wing(glint_batch batch)
target_link_libraries(glint_batch PUBLIC glint_base)
