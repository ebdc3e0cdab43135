# Golden images: every case runs the real `glint render` (to PNG and EXR by default) and judges each output with
# the real `glint compare` against golden/<renderer>/NAME.<format>, else golden/NAME.<format> (see
# tools/golden_test.sh; failures leave actual, heat map and mask in the build tree and an HTML report).
# glint_golden_test(NAME SCENE [FORMATS "png exr"] [TOLERANCE "compare options"] [EXPECT OTHER_CASE] [ARGS render args...])
# SCENE "builtin" is the built-in scene; EXPECT compares with another case's goldens instead of NAME's.
# The default tolerance is glint compare's own: "--fail 3/255 --failpercent 0.01 --hardfail 0.25" (the 1-3 level
# differences llvmpipe shows across CPU types pass; a light moved by 0.2 or a 1-degree rotation does not).
# Any other tolerance carries a comment saying why.
set(GLINT_GOLDEN_DIR ${PROJECT_SOURCE_DIR}/golden)
set(GLINT_GOLDEN_WORK ${CMAKE_CURRENT_BINARY_DIR}/golden)

function(glint_golden_test name scene)
  cmake_parse_arguments(PARSE_ARGV 2 GOLDEN "" "TOLERANCE;FORMATS;EXPECT" "ARGS")
  if(NOT GOLDEN_EXPECT)
    set(GOLDEN_EXPECT ${name})
  endif()
  if(NOT GOLDEN_FORMATS)
    set(GOLDEN_FORMATS "png exr")
  endif()
  set(scene_argument)
  if(NOT scene STREQUAL "builtin")
    set(scene_argument ${scene})  # relative: the test runs in the source folder, so manifests name no machine path
  endif()
  add_test(NAME golden.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/golden_test.sh $<TARGET_FILE:glint>
                   ${GLINT_GOLDEN_DIR} ${GLINT_GOLDEN_WORK} ${name} ${GOLDEN_EXPECT}
                   "${GOLDEN_FORMATS}" "${GOLDEN_TOLERANCE}" ${scene_argument} ${GOLDEN_ARGS})
  set_tests_properties(golden.${name} PROPERTIES LABELS golden WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(scene MATCHES "^\\.\\./shared/assets/")
    set_tests_properties(golden.${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT GLINT_GOLDEN_ASSET=${scene})
  endif()
endfunction()

# Every case renders the preview preset (--quality preview): the settings the goldens were made with before the
# presets existed, and the final preset less its sharper texture level of detail (docs/quality.md, "Quality presets").
# The built-in crates scene at a small size, and the same through the rgba8 fast path.
glint_golden_test(crates builtin ARGS --quality preview -W 200 -H 150)
# rgba8 gives 8-bit sRGB outputs only, so PNG alone; same tolerance as the float path, since its own golden
# was made by the same llvmpipe encoder.
glint_golden_test(crates_rgba8 builtin FORMATS png ARGS --quality preview -W 200 -H 150 --precision rgba8)
glint_golden_test(crates_no_msaa builtin ARGS --quality preview -W 200 -H 150 --msaa 1)
# Every back-end that works here must reproduce the same images (all are llvmpipe on a CPU-only machine).
glint_golden_test(crates_egl_surfaceless builtin EXPECT crates ARGS --quality preview -W 200 -H 150 --backend egl-surfaceless)
glint_golden_test(crates_osmesa builtin EXPECT crates ARGS --quality preview -W 200 -H 150 --backend osmesa)
glint_golden_test(crates_gamma builtin FORMATS png ARGS --quality preview -W 200 -H 150 --transfer gamma --gamma 2.2)

file(GLOB GLINT_GOLDEN_SCENES RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.json)
list(FILTER GLINT_GOLDEN_SCENES EXCLUDE REGEX "schema\\.json$")
foreach(scene IN LISTS GLINT_GOLDEN_SCENES)
  get_filename_component(stem ${scene} NAME_WE)
  glint_golden_test(scene_${stem} ${scene} ARGS --quality preview -W 160 -H 120)
endforeach()

# A handful of the Khronos sample models in ../shared/assets (skipped where that folder is absent): the
# container, texture orientation, samplers, vertex colours, a second UV set and a node-matrix camera.
foreach(model IN ITEMS glb/Duck.glb gltf/TextureCoordinateTest.gltf glb/TextureSettingsTest.glb
                       glb/VertexColorTest.glb glb/MultiUVTest.glb gltf/BoxTextured.gltf)
  get_filename_component(stem ${model} NAME_WE)
  glint_golden_test(gltf_${stem} ../shared/assets/${model} ARGS --quality preview -W 160 -H 120)
endforeach()
