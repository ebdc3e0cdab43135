# Every dependency is a Debian 12 package; a missing one stops configuration with the package to install.
include(FindPkgConfig)

function(glint_missing what debian_package)
  message(FATAL_ERROR "glint: ${what} not found. Install it with: apt-get install ${debian_package}\n"
                      "(or run scripts/setup.sh, which installs every package glint needs)")
endfunction()

macro(glint_find_config name debian_package)
  find_package(${name} CONFIG QUIET)
  if(NOT ${name}_FOUND)
    glint_missing(${name} ${debian_package})
  endif()
endmacro()

macro(glint_find_pkgconfig prefix module debian_package)
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
  if(NOT ${prefix}_FOUND)
    glint_missing("${module} (pkg-config)" ${debian_package})
  endif()
endmacro()

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  glint_missing("pkg-config" pkg-config)
endif()

glint_find_pkgconfig(EGL egl libegl-dev)
glint_find_pkgconfig(OSMESA osmesa libosmesa6-dev)   # headers only: libOSMesa is dlopen()ed on demand
glint_find_pkgconfig(PNG libpng libpng-dev)
glint_find_pkgconfig(ZLIB zlib zlib1g-dev)  # PNG image data deflated in segments (a dependency of libpng-dev)
glint_find_pkgconfig(JPEG libjpeg libjpeg-dev)  # JPEG textures without OpenImageIO (libjpeg-turbo)
glint_find_pkgconfig(WEBP libwebp libwebp-dev)  # WebP textures (EXT_texture_webp) without OpenImageIO
glint_find_config(draco libdraco-dev)  # KHR_draco_mesh_compression
glint_find_config(meshoptimizer libmeshoptimizer-dev)  # EXT_meshopt_compression
glint_find_config(glm libglm-dev)
glint_find_config(nlohmann_json nlohmann-json3-dev)
glint_find_config(CLI11 libcli11-dev)
glint_find_config(fmt libfmt-dev)
glint_find_config(OpenEXR libopenexr-dev)
# pkg-config rather than OpenImageIOConfig.cmake: Debian's config names /usr/include/opencv4 as an include
# path, which does not exist unless libopencv-dev is installed, and CMake then refuses the target.
glint_find_pkgconfig(OIIO OpenImageIO libopenimageio-dev)

find_package(Threads REQUIRED)  # the frame loop's encoding worker

find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h)
if(NOT TINYGLTF_INCLUDE_DIR)
  glint_missing("tiny_gltf.h" libtinygltf-dev)
endif()

if(NOT EXISTS /usr/include/GL/glcorearb.h)
  glint_missing("GL/glcorearb.h" libgl-dev)
endif()

if(GLINT_BUILD_BENCHMARKS)
  glint_find_config(benchmark libbenchmark-dev)
endif()

if(GLINT_BUILD_TESTS)
  find_package(GTest CONFIG QUIET)
  if(NOT GTest_FOUND)
    glint_missing(GoogleTest libgtest-dev)
  endif()
endif()
