# libFuzzer targets, one per entry point a stranger's bytes reach (docs/robustness.md, "Bad and hostile files"), built
# only in a GLINT_FUZZ tree (clang, -fsanitize=fuzzer,address,undefined). CTest (label fuzz) fuzzes each target for a
# bounded number of executions from its seed corpora, and replays every input kept in regressions/TARGET/. A crash, a
# leak, a timeout (-timeout=10 s an input), an input past -rss_limit_mb=2048 or one allocation past
# -malloc_limit_mb=1024 (the largest a valid input needs is a 2^25-pixel float image, 512 MiB) fails the test; libFuzzer
# writes the input to fuzz-artifacts/ of the tree (build-sanitize/ for the test command's).
# The bound is a number of executions (each target's RUNS, 7-53 s on the project's 2-core VM at -O1), not a time, with a
# fixed seed and an empty corpus folder made afresh for each run, so that a run goes as far on a fast machine as on a
# slow one and starts where the runs before the commit started (a timed run on a faster machine went further and
# found a new out-of-memory EXR in its first CI run). Runs are not bit-for-bit repeatable (two runs of one build
# reached edge coverage 2814 and 2718 for json_scene_fuzzer): they are a short, seeded slice of what the long runs by
# hand (docs/robustness.md, "Bad and hostile files") tried for hours; what those find is fixed and kept in regressions/.
# A run that wanders into slow inputs could still take long (one with 300,000 texture executions passed 600 s where
# another took 84 s), so -max_total_time=240 stops any run that reaches it first.
set(GLINT_FUZZ_SECONDS 0 CACHE STRING "N > 0: CTest fuzzes each target for N seconds instead of its execution budget")
set(GLINT_FUZZ_SEEDS "" CACHE STRING "Further seed folders for every target (;-separated), e.g. the shared assets")

# The glTF fixtures (tests/gltf/fixtures, a generator that links nothing of glint) are seeds for the glTF, GLB and
# texture targets: the test suite's own where this tree builds it too (scripts/setup.sh's sanitized tree, whose
# fixtures come from the release tree: GLINT_GLTF_FIXTURES_FROM), else a generator of this folder's.
if(TARGET glint_gltf_fixtures)
  set(fixtures ${GLINT_GLTF_FIXTURES_DIR})
  add_custom_target(glint_fuzz_seeds)
  add_dependencies(glint_fuzz_seeds glint_gltf_fixtures)
elseif(GLINT_GLTF_FIXTURES_FROM)
  set(fixtures ${GLINT_GLTF_FIXTURES_FROM})
  add_custom_target(glint_fuzz_seeds)
else()
  set(fixtures ${CMAKE_CURRENT_BINARY_DIR}/seeds/gltf-fixtures)
  add_executable(glint_fuzz_fixture_generator
                 ../gltf/fixtures/main.cpp ../gltf/fixtures/fixture_builder.cpp ../gltf/fixtures/containers_fixtures.cpp
                 ../gltf/fixtures/accessors_fixtures.cpp ../gltf/fixtures/primitives_fixtures.cpp
                 ../gltf/fixtures/nodes_fixtures.cpp ../gltf/fixtures/scenes_cameras_fixtures.cpp
                 ../gltf/fixtures/materials_fixtures.cpp ../gltf/fixtures/textures_fixtures.cpp
                 ../gltf/fixtures/lights_fixtures.cpp ../gltf/fixtures/deformation_fixtures.cpp)
  target_link_libraries(glint_fuzz_fixture_generator PRIVATE glm::glm nlohmann_json::nlohmann_json fmt::fmt)
  target_include_directories(glint_fuzz_fixture_generator PRIVATE ${PROJECT_SOURCE_DIR})
  # Built with the tree's sanitizers, the generator's own allocations (nlohmann::ordered_json's, at exit) would stop
  # the build on LeakSanitizer's report: it is test code making seeds, not a target, so leaks are not checked there.
  add_custom_command(OUTPUT ${fixtures}/index.json
                     COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                             $<TARGET_FILE:glint_fuzz_fixture_generator> ${fixtures}
                     DEPENDS glint_fuzz_fixture_generator COMMENT "Generating glTF fixtures as fuzz seeds")
  add_custom_target(glint_fuzz_seeds DEPENDS ${fixtures}/index.json)
endif()

add_custom_target(glint_fuzzers)
# glint_fuzzer(NAME SOURCE LIBRARIES DICTIONARY RUNS executions [DEFINES values...] SEEDS folders...)
function(glint_fuzzer name source libraries dictionary)
  cmake_parse_arguments(PARSE_ARGV 4 arg "" "RUNS" "DEFINES;SEEDS")
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${libraries} glint_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(arg_DEFINES)
    target_compile_definitions(${name} PRIVATE ${arg_DEFINES})
  endif()
  add_dependencies(${name} glint_fuzz_seeds)
  add_dependencies(glint_fuzzers ${name})
  # A corpus for runs by hand (docs/robustness.md, "Fuzzing"), which CTest does not touch.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/../../fuzz-artifacts)
  file(MAKE_DIRECTORY ${work} ${artifacts})
  set(dictionary_option)
  if(dictionary)
    set(dictionary_option -dict=${CMAKE_CURRENT_SOURCE_DIR}/${dictionary})
  endif()
  set(seeds)
  foreach(folder IN LISTS arg_SEEDS GLINT_FUZZ_SEEDS)
    if(EXISTS ${folder} OR folder MATCHES "gltf-fixtures")
      list(APPEND seeds ${folder})
    endif()
  endforeach()
  # The corpus folder, where libFuzzer writes the inputs it finds, is made empty before each run (see above).
  set(fresh ${CMAKE_CURRENT_BINARY_DIR}/ctest-corpus/${name})
  add_test(NAME fuzz.${name}
           COMMAND sh -c "rm -rf '${fresh}' && mkdir -p '${fresh}' && exec \"$0\" \"$@\"" $<TARGET_FILE:${name}> -seed=1
                   $<IF:$<BOOL:${GLINT_FUZZ_SECONDS}>,-max_total_time=${GLINT_FUZZ_SECONDS},-runs=${arg_RUNS}>
                   $<$<NOT:$<BOOL:${GLINT_FUZZ_SECONDS}>>:-max_total_time=240>
                   -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 -artifact_prefix=${artifacts}/${name}-
                   ${dictionary_option} -print_final_stats=1 ${fresh} ${seeds})
  # COST: the fuzz runs (7-53 s each) start before the tests of the same tree (each under a second).
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1"
                                               COST 50)
  # Every input that ever made a target fail, replayed once each.
  set(kept ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(EXISTS ${kept})
    add_test(NAME fuzz.${name}.regressions COMMAND ${name} -runs=0 -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 ${kept})
    set_tests_properties(fuzz.${name}.regressions PROPERTIES LABELS fuzz)
  endif()
endfunction()

set(source ${PROJECT_SOURCE_DIR})
# The scene targets load from an in-memory folder that holds the fixtures' buffers and images (scene_fuzzer.cpp).
set(resources GLINT_FUZZ_RESOURCES="${fixtures}")
glint_fuzzer(json_scene_fuzzer scene_fuzzer.cpp glint_loaders json.dict RUNS 60000 DEFINES GLINT_FUZZ_EXTENSION=".json" ${resources}
             SEEDS ${source}/scenes ${CMAKE_CURRENT_SOURCE_DIR}/seeds/json)
glint_fuzzer(gltf_fuzzer scene_fuzzer.cpp glint_loaders gltf.dict RUNS 15000 DEFINES GLINT_FUZZ_EXTENSION=".gltf" ${resources}
             SEEDS ${fixtures} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/gltf)
glint_fuzzer(glb_fuzzer scene_fuzzer.cpp glint_loaders gltf.dict RUNS 20000 DEFINES GLINT_FUZZ_EXTENSION=".glb" ${resources}
             SEEDS ${fixtures})
glint_fuzzer(texture_fuzzer texture_fuzzer.cpp glint_image "" RUNS 40000 SEEDS ${fixtures} ${source}/golden)
glint_fuzzer(image_file_fuzzer image_file_fuzzer.cpp glint_image "" RUNS 20000 SEEDS ${source}/golden)
glint_fuzzer(manifest_fuzzer manifest_fuzzer.cpp glint_batch json.dict RUNS 120000 SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/manifest)
