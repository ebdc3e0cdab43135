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
if(GLINT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GlintDependencies)
include(GlintEmbed)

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
