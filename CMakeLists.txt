cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GLINT_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(GLINT_BUILD_TESTS "Build the test suite" ON)
option(GLINT_BUILD_BENCHMARKS "Build the Google Benchmark targets in bench/" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for everything built here (the test command builds such a
# tree to run the loaders' tests on malformed input: no crash, no out-of-bounds read, no UB).
option(GLINT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
set(GLINT_GLTF_FIXTURES_FROM "" CACHE PATH
    "A folder of glTF fixtures another tree generated (its gltf-fixtures/), used instead of building the generator")
if(GLINT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz/, issue 15): a clang tree, every library instrumented for coverage and the
# sanitizers; the test command builds them in its sanitized tree beside the loaders' tests and CTest runs each target
# for a bounded number of executions.
option(GLINT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(GLINT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "glint: GLINT_FUZZ needs clang (apt-get install clang libclang-rt-14-dev; "
                        "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GlintDependencies)
include(GlintEmbed)
include(GNUInstallDirs)
# Where the installed glint finds its OpenImageIO module and plot script: relative to the executable, so that an
# install works from any prefix (cmake --install --prefix, the .deb's /usr).
file(RELATIVE_PATH GLINT_LIB_DIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/glint)
add_compile_definitions(GLINT_LIB_DIR_FROM_BIN="${GLINT_LIB_DIR_FROM_BIN}")

# One INTERFACE target carries the warning policy so every target shares it.
add_library(glint_warnings INTERFACE)
target_compile_options(glint_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(GLINT_WERROR)
  target_compile_options(glint_warnings INTERFACE -Werror)
endif()

add_subdirectory(shaders)
add_subdirectory(renderer)
add_subdirectory(cli)
if(GLINT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLINT_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# cmake --install (docs/install.md, "Installing"): the executable, its OpenImageIO module and plot script in a private
# folder that glint finds relative to itself, the man page, and the README with the user guide it links to.
install(TARGETS glint RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS glint_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glint)
install(FILES tools/plot_tradeoff.py DESTINATION ${CMAKE_INSTALL_LIBDIR}/glint)
install(FILES docs/glint.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md" PATTERN "*.png"
        PATTERN "dev" EXCLUDE)

# cpack -G DEB: the dependencies are the Debian runtime packages the installed files link (dpkg-shlibdeps), and
# Mesa's EGL and drivers, which glvnd loads at run time and no link names.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME glint)
set(CPACK_PACKAGE_VENDOR "glint")
set(CPACK_PACKAGE_CONTACT "glint developers <glint@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "headless renderer of glTF 2.0 and JSON scenes to PNG and EXR images")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libosmesa6, python3-matplotlib")
set(CPACK_STRIP_FILES ON)
include(CPack)
