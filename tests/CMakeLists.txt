include(GoogleTest)

# Test code is compiled at -O1 in an optimized tree, where the libraries it tests keep the build type's flags (-O3 in
# Release): the test bodies and the fixture generator compile a third faster (unit/loaders/json_scene_test.cpp:
# 16 s -> 11 s; all test code 412 s -> 272 s of CPU) and CTest takes no longer (docs/dev/testing.md, "What the test
# command costs"). The sanitized tree is left as it is: -O0 there cut its test code's compile time by 40 % but doubled
# the unit tests' run time, whose inner loops inline the libraries' header code.
set(GLINT_TEST_CODE_OPTIMIZATION $<$<CONFIG:Release,RelWithDebInfo>:-O1>)

# One GoogleTest executable per folder of *_test.cpp files, its tests discovered into CTest under LABEL, linked
# with only the wings named after LIBRARIES: a test of the image wing that needed GL would not link.
function(glint_test_executable name folder label)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "LIBRARIES")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} glint_warnings GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${GLINT_TEST_CODE_OPTIMIZATION})
  target_compile_definitions(${name} PRIVATE
    GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GLINT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

# Unit tests: one *_test.cpp per module, one executable per wing (tests/unit/WING/), no GL context needed.
glint_test_executable(glint_unit_base_tests unit/base unit LIBRARIES glint_base)
glint_test_executable(glint_unit_image_tests unit/image unit LIBRARIES glint_image)
target_link_libraries(glint_unit_image_tests PRIVATE PkgConfig::WEBP)  # WebP pictures made with libwebp's encoder
glint_test_executable(glint_unit_scene_tests unit/scene unit LIBRARIES glint_scene)
glint_test_executable(glint_unit_loaders_tests unit/loaders unit LIBRARIES glint_loaders)
# The compression tests compress their meshes with the libraries' own encoders.
target_link_libraries(glint_unit_loaders_tests PRIVATE draco::draco meshoptimizer::meshoptimizer)
glint_test_executable(glint_unit_compare_tests unit/compare unit LIBRARIES glint_compare)
# The shader keys are computed from scenes, which these tests load from JSON text.
glint_test_executable(glint_unit_render_tests unit/render unit LIBRARIES glint_render glint_loaders)
# The reference engine: the built-in scene comes through the loaders.
glint_test_executable(glint_unit_reference_tests unit/reference unit LIBRARIES glint_reference glint_loaders)
glint_test_executable(glint_unit_batch_tests unit/batch unit LIBRARIES glint_batch)
glint_test_executable(glint_unit_shading_tests unit/shading unit LIBRARIES glint_shading)
add_custom_target(glint_unit_tests DEPENDS glint_unit_batch_tests glint_unit_shading_tests glint_unit_base_tests glint_unit_image_tests glint_unit_scene_tests
                                           glint_unit_loaders_tests glint_unit_compare_tests glint_unit_render_tests
                                           glint_unit_reference_tests)

# Rendering tests through the library: these create GL contexts (llvmpipe on a machine without a GPU).
glint_test_executable(glint_render_tests render render LIBRARIES glint_render glint_reference glint_compare glint_loaders)
# glTF through the library: the shared sample models and invalid inputs (skipped where ../shared/assets is
# absent) and the generated fixtures.
glint_test_executable(glint_gltf_tests gltf gltf LIBRARIES glint_render glint_loaders)
# Numerical edge cases (tests/stability/): extreme shininess, attenuation, scales, positions, depth, HDR and
# image sizes, each against a double evaluation of the Phong model (docs/dev/shading.md, "The Phong model") or an
# invariance.
glint_test_executable(glint_stability_tests stability stability LIBRARIES glint_render glint_loaders)
# The same suite once more on softpipe (GL 3.3, C floats) where Mesa has it; skipped (77) where it does not.
add_test(NAME stability.softpipe
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/stability_softpipe.sh $<TARGET_FILE:glint_stability_tests>)
set_tests_properties(stability.softpipe PROPERTIES LABELS stability SKIP_RETURN_CODE 77 TIMEOUT 600)

# The generated glTF fixtures: a generator that links nothing of glint (its expectations must not share the
# code they check) writes them at build time; glint_gltf_tests renders them (gltf/fixtures_test.cpp, one
# test per fixture, discovered from the folder's index.json) and the Khronos glTF-Validator checks them.
# GLINT_GLTF_FIXTURES_FROM names a folder another tree generated (the sanitized tree of scripts/setup.sh takes the
# release tree's): the fixtures are the same bytes wherever they are made, so the generator is not built twice.
if(GLINT_GLTF_FIXTURES_FROM)
  if(NOT EXISTS ${GLINT_GLTF_FIXTURES_FROM}/index.json)
    message(FATAL_ERROR "glint: GLINT_GLTF_FIXTURES_FROM=${GLINT_GLTF_FIXTURES_FROM} holds no index.json "
                        "(build the target glint_gltf_fixtures in the tree it comes from first)")
  endif()
  set(GLINT_GLTF_FIXTURES_DIR ${GLINT_GLTF_FIXTURES_FROM})
  add_custom_target(glint_gltf_fixtures)
else()
  set(GLINT_GLTF_FIXTURES_DIR ${PROJECT_BINARY_DIR}/gltf-fixtures)
  add_executable(glint_gltf_fixture_generator
                 gltf/fixtures/main.cpp gltf/fixtures/fixture_builder.cpp gltf/fixtures/containers_fixtures.cpp
                 gltf/fixtures/accessors_fixtures.cpp gltf/fixtures/primitives_fixtures.cpp
                 gltf/fixtures/nodes_fixtures.cpp gltf/fixtures/scenes_cameras_fixtures.cpp
                 gltf/fixtures/materials_fixtures.cpp gltf/fixtures/textures_fixtures.cpp
                 gltf/fixtures/lights_fixtures.cpp gltf/fixtures/deformation_fixtures.cpp)
  target_link_libraries(glint_gltf_fixture_generator PRIVATE glm::glm nlohmann_json::nlohmann_json fmt::fmt
                                                             glint_warnings)
  target_include_directories(glint_gltf_fixture_generator PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(glint_gltf_fixture_generator PRIVATE ${GLINT_TEST_CODE_OPTIMIZATION})
  # Built with a tree's sanitizers, the generator's own allocations (nlohmann::ordered_json's, at exit) would stop
  # the build on LeakSanitizer's report: it is test code making fixtures, not code under test.
  add_custom_command(OUTPUT ${GLINT_GLTF_FIXTURES_DIR}/index.json
                     COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                             $<TARGET_FILE:glint_gltf_fixture_generator> ${GLINT_GLTF_FIXTURES_DIR}
                     DEPENDS glint_gltf_fixture_generator
                     COMMENT "Generating the glTF fixtures in ${GLINT_GLTF_FIXTURES_DIR}")
  add_custom_target(glint_gltf_fixtures DEPENDS ${GLINT_GLTF_FIXTURES_DIR}/index.json)
endif()
add_dependencies(glint_gltf_tests glint_gltf_fixtures)
# A changed fixture list relinks the tests, so that gtest_discover_tests lists the new set.
set_property(TARGET glint_gltf_tests APPEND PROPERTY LINK_DEPENDS ${GLINT_GLTF_FIXTURES_DIR}/index.json)
target_compile_definitions(glint_gltf_tests PRIVATE GLINT_GLTF_FIXTURES_DIR="${GLINT_GLTF_FIXTURES_DIR}")

# Every generated fixture must pass the Khronos glTF-Validator without errors or warnings. The validator is
# npm's gltf-validator, which scripts/setup.sh installs into the build tree; without Node.js or the package
# the test is skipped (exit 77) with a message saying what is missing.
set(GLINT_GLTF_VALIDATOR_DIR ${PROJECT_BINARY_DIR}/tools/gltf-validator CACHE PATH
    "npm prefix holding node_modules/gltf-validator (scripts/setup.sh installs it there)")
find_program(GLINT_NODE node)
if(GLINT_NODE)
  add_test(NAME gltf.fixtures_pass_gltf_validator
           COMMAND ${GLINT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate_fixtures.mjs ${GLINT_GLTF_FIXTURES_DIR}
                   ${GLINT_GLTF_VALIDATOR_DIR})
else()
  add_test(NAME gltf.fixtures_pass_gltf_validator
           COMMAND sh -c "echo 'SKIP: node not found (apt-get install nodejs npm, then scripts/setup.sh test)'; exit 77")
endif()
set_tests_properties(gltf.fixtures_pass_gltf_validator PROPERTIES LABELS gltf SKIP_RETURN_CODE 77)

# The layers of docs/dev/architecture.md: no wing includes a wing above it and no two modules include each other
# (the linker enforces the libraries' order; this also covers header-only includes). The second test shows the
# check can fail.
add_test(NAME style.include_graph
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/include_graph.py ${PROJECT_SOURCE_DIR} --check)
add_test(NAME style.include_graph_refuses_violations
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/include_graph_test.sh ${PROJECT_SOURCE_DIR}/tools/include_graph.py
                 ${CMAKE_CURRENT_BINARY_DIR}/include-graph-test)
set_tests_properties(style.include_graph style.include_graph_refuses_violations PROPERTIES LABELS style)

# Every tracked .h/.cpp is formatted as .clang-format says (scripts/check-style.sh; clang-tidy runs in the test
# command, scripts/setup.sh, because it needs the compile database and minutes).
find_program(GLINT_GIT git)
if(GLINT_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME style.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-style.sh --format-only)
else()
  add_test(NAME style.clang_format COMMAND sh -c "echo 'SKIP: not a git checkout, nothing to list'; exit 77")
endif()
set_tests_properties(style.clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77)

include(cli_tests.cmake)
include(cli_option_rules_tests.cmake)
include(golden_tests.cmake)

# glint compare against OpenImageIO's idiff on the same generated pairs (tests/compare/): runs the real glint.
glint_test_executable(glint_compare_tests compare compare LIBRARIES glint_compare)
add_dependencies(glint_compare_tests glint)

# The benchmarks in bench/, each run once in a smoke mode: they build and run; their timings are not judged.
if(TARGET glint_frame_loop_benchmark)
  add_test(NAME bench.frame_loop_smoke COMMAND glint_frame_loop_benchmark --benchmark_min_time=0.01)
  set_tests_properties(bench.frame_loop_smoke PROPERTIES LABELS bench)
  add_test(NAME bench.mipmap_smoke COMMAND glint_mipmap_benchmark --benchmark_min_time=0.01
                                           --benchmark_filter=/64$)
  set_tests_properties(bench.mipmap_smoke PROPERTIES LABELS bench)
  add_test(NAME bench.png_encode_smoke COMMAND glint_png_encode_benchmark --benchmark_min_time=0.01)
  set_tests_properties(bench.png_encode_smoke PROPERTIES LABELS bench)
  add_test(NAME bench.passes_smoke COMMAND glint_passes_benchmark --benchmark_min_time=0.01)
  set_tests_properties(bench.passes_smoke PROPERTIES LABELS bench)
endif()
add_test(NAME bench.batch_throughput_smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/batch_throughput.py --smoke --glint $<TARGET_FILE:glint>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/bench/batch_throughput)
set_tests_properties(bench.batch_throughput_smoke PROPERTIES LABELS bench)
add_test(NAME bench.speed_smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/speed.py --smoke --tools glint --glint $<TARGET_FILE:glint>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/bench/speed --cache ${CMAKE_CURRENT_BINARY_DIR}/bench/cache)
add_test(NAME bench.aa_quality_smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/aa_quality.py $<TARGET_FILE:glint> builtin@40x30 --scale 2
                 --candidate "--msaa 4" --csv ${CMAKE_CURRENT_BINARY_DIR}/bench/aa_quality.csv)
add_test(NAME bench.alternate_smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/alternate.py --rounds 1 --cwd ${CMAKE_CURRENT_BINARY_DIR}
                 "glint=$<TARGET_FILE:glint> render -W 40 -H 30 -o alternate_smoke.png")
set_tests_properties(bench.speed_smoke bench.aa_quality_smoke bench.alternate_smoke PROPERTIES LABELS bench)

# The longest tests (5-25 s each on the project's 2-core VM) start first: CTest runs a higher COST first, and a
# fresh tree has no timings of its own yet, so one of them could otherwise be left running alone at the end.
foreach(long_test cli.hostile_inputs cli.compare_artefacts_and_golden_workflow cli.gltf_compressed_variants
                  cli.interrupts cli.batch cli.fault_injection cli.alpha_convention cli.batch_slurm_array
                  cli.readme_examples cli.install)
  if(TEST ${long_test})
    set_tests_properties(${long_test} PROPERTIES COST 20)
  endif()
endforeach()
