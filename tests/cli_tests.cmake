# The CLI contract (docs/dev/coding-style.md, "Tests"): documented exit codes and one-line errors, checked through the
# real binary. glint_cli_test(NAME EXIT REGEX ARGS...) expects exit code EXIT and output matching REGEX.
set(GLINT_CLI_WORK ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${GLINT_CLI_WORK})

function(glint_cli_test name exit_code regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect.sh ${exit_code} "${regex}" $<TARGET_FILE:glint> ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()

glint_cli_test(help 0 "render" --help)
# Every option of every subcommand's --help has a row in docs/cli.md with the same default, every row there is an
# option, and the man page names them all (docs/cli.md, "The command line").
add_test(NAME cli.help_matches_the_docs
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/help_defaults_test.py $<TARGET_FILE:glint>
                 ${PROJECT_SOURCE_DIR}/docs/cli.md ${PROJECT_SOURCE_DIR}/docs/glint.1)
set_tests_properties(cli.help_matches_the_docs PROPERTIES LABELS cli)
# Every citation of the docs in the source tree ("docs/dev/numerics.md" or "README" with a quoted section) names a
# file and heading that exist, and every relative link and anchor of README.md and docs/ leads somewhere (issue 29).
add_test(NAME cli.doc_citations
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/doc_citations_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.doc_citations PROPERTIES LABELS cli)
glint_cli_test(version 0 "^glint [0-9]+\\.[0-9]+\\.[0-9]+" --version)
glint_cli_test(render_help 0 "--msaa" render --help)
glint_cli_test(no_subcommand 2 "glint: error:")
glint_cli_test(unknown_subcommand 2 "glint: error: unknown subcommand 'paint' \\(glint has render, batch, info, compare, probe, tradeoff, coco\\)" paint)
glint_cli_test(unknown_option 2 "glint: error:.*--bogus" render --bogus)
glint_cli_test(bad_precision 2 "glint: error:.*precision" render --precision rgba9)
glint_cli_test(bad_msaa 2 "glint: error:.*msaa" render --msaa 3 -o ${GLINT_CLI_WORK}/bad_msaa.png)
glint_cli_test(bad_vector 2 "glint: error: --look-from" render --look-from 1,2 -o ${GLINT_CLI_WORK}/bad_vector.png)
glint_cli_test(unknown_extension 2 "glint: error:.*\\.bmpx" render -o ${GLINT_CLI_WORK}/out.bmpx)
glint_cli_test(rgba8_refuses_exr 2 "glint: error:.*rgba8" render --precision rgba8 -o ${GLINT_CLI_WORK}/x.exr)
glint_cli_test(missing_scene 3 "glint: error: [^ ]*no-such-scene.json: cannot read: No such file or directory"
               render ${GLINT_CLI_WORK}/no-such-scene.json)
# A missing glTF file reads like a missing JSON scene: the system's reason.
glint_cli_test(missing_gltf 3 "glint: error: [^ ]*no-such-model.gltf: cannot read: No such file or directory"
               render ${GLINT_CLI_WORK}/no-such-model.gltf)
# A missing texture is reported at load, with the system's reason and the --set that named it.
glint_cli_test(missing_texture_from_set 3 "/textures/crate/file: cannot open no-such.png: No such file or directory"
               render --set textures.crate.file=no-such.png -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(missing_texture_from_set_says_so 3 "glint: hint: the value comes from --set textures.crate.file=no-such.png"
               render --set textures.crate.file=no-such.png -o ${GLINT_CLI_WORK}/never.png)
# A number beyond a double is out of range in --set as in a file, never the string "1e999".
glint_cli_test(set_number_out_of_range 2 "glint: error: --set lights\\[0\\].attenuation=1e999: number 1e999 is out of range"
               render --set lights[0].attenuation=1e999 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(unknown_scene_key 3 "glint: error: builtin:crates: /lights/0/atenuation: "
               render --set lights[0].atenuation=1 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(negative_shininess 3 "glint: error: builtin:crates: /materials/crate/shininess: "
               render --set materials.crate.shininess=-1 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(negative_attenuation 3 "glint: error: builtin:crates: /lights/0/attenuation: "
               render --set lights[0].attenuation=-0.5 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(missing_reference 3 "glint: error: builtin:crates: /instances/1/mesh: "
               render --set instances[1].mesh=cub -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(unwritable_output 5 "glint: error: /dev/null/out.png: cannot write: Not a directory"
               render -W 16 -H 16 -o /dev/null/out.png)
glint_cli_test(render_builtin 0 "wrote .*builtin.png \\(64x48\\)" render -W 64 -H 48 -o ${GLINT_CLI_WORK}/builtin.png)
glint_cli_test(scene_after_output 0 "wrote .*after.png \\(320x240\\)"
               render -o ${GLINT_CLI_WORK}/after.png ${PROJECT_SOURCE_DIR}/scenes/three_lights.json)
glint_cli_test(render_json 0 "\"timings_ms\"" render -W 32 -H 24 --json -o ${GLINT_CLI_WORK}/json.png)
glint_cli_test(render_stats 0 "stats: readback" render -W 32 -H 24 --stats -o ${GLINT_CLI_WORK}/stats.png)
# Every phase of the process, from exec to the context's teardown after the last write (issue 11.6).
glint_cli_test(render_stats_startup 0 "stats: startup +[0-9]" render -W 32 -H 24 --stats -o ${GLINT_CLI_WORK}/stats.png)
glint_cli_test(render_stats_teardown 0 "stats: teardown +[0-9]" render -W 32 -H 24 --stats -o ${GLINT_CLI_WORK}/stats.png)
glint_cli_test(render_json_startup 0 "\"startup\": [0-9]" render -W 32 -H 24 --json -o ${GLINT_CLI_WORK}/json.png)
glint_cli_test(render_json_teardown 0 "\"teardown\": [0-9]" render -W 32 -H 24 --json -o ${GLINT_CLI_WORK}/json.png)
glint_cli_test(render_osmesa 0 "wrote" render --backend osmesa -W 32 -H 24 -o ${GLINT_CLI_WORK}/osmesa.png)
glint_cli_test(render_egl_device 0 "wrote" render --backend egl-device -W 32 -H 24 -o ${GLINT_CLI_WORK}/device.png)
glint_cli_test(missing_egl_device 4 "glint: error: .*--device 99 does not exist"
               render --backend egl-device --device 99 -W 32 -H 24 -o ${GLINT_CLI_WORK}/never.png)
# The default display initialises only when EGL_PLATFORM names a platform (docs/dev/numerics.md, "Platform facts"); with
# it, the pbuffer back-end works headless too.
glint_cli_test(render_egl_pbuffer 0 "wrote" render --backend egl-pbuffer -W 32 -H 24 -o ${GLINT_CLI_WORK}/pbuffer.png)
set_tests_properties(cli.render_egl_pbuffer PROPERTIES ENVIRONMENT EGL_PLATFORM=surfaceless)
glint_cli_test(render_dither_off 0 "\"dither\": false" render -W 32 -H 24 --dither off --json -o ${GLINT_CLI_WORK}/undithered.png)
glint_cli_test(render_dither_default_on 0 "\"dither\": true" render -W 32 -H 24 --json -o ${GLINT_CLI_WORK}/dithered.png)
glint_cli_test(bad_dither 2 "glint: error:.*--dither" render --dither maybe -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(bad_png_level 2 "glint: error: --png-level: must be a zlib level from 0 to 9, got 10"
               render --png-level 10 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(png_level_reported 0 "\"png_level\": 9" render -W 16 -H 16 --png-level 9 --json -o ${GLINT_CLI_WORK}/level.png)
glint_cli_test(bad_texture_lod_bias 2 "glint: error: --texture-lod-bias: must be between -15 and 15 mip levels, got 16"
               render --texture-lod-bias 16 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(texture_lod_bias_reported 0 "\"texture_lod_bias\": -2.0"
               render -W 16 -H 16 --texture-lod-bias -2 --json -o ${GLINT_CLI_WORK}/bias.png)
glint_cli_test(half_framebuffer_for_16_bit 2 "glint: error: --bit-depth 16 needs a float32 framebuffer"
               render --precision rgba16f --bit-depth 16 -o ${GLINT_CLI_WORK}/never.png)
# OpenImageIO (libglint_oiio.so) is loaded only where needed (docs/dev/architecture.md, "image"): not for PNG and EXR of
# the built-in scene (procedural texture), but for a TIFF output.
glint_cli_test(png_exr_without_openimageio 0 "\"openimageio_loaded\": false"
               render -W 32 -H 24 --json -o ${GLINT_CLI_WORK}/no-oiio.png -o ${GLINT_CLI_WORK}/no-oiio.exr)
glint_cli_test(tiff_loads_openimageio 0 "\"openimageio_loaded\": true" render -W 32 -H 24 --json -o ${GLINT_CLI_WORK}/oiio.tif)
glint_cli_test(missing_openimageio_module 5 "glint: error: [^ ]*never.tif: cannot load glint's OpenImageIO module"
               render -W 32 -H 24 -o ${GLINT_CLI_WORK}/never.tif)
set_tests_properties(cli.missing_openimageio_module PROPERTIES ENVIRONMENT GLINT_OIIO_MODULE=${GLINT_CLI_WORK}/no-such-module.so)
glint_cli_test(info_builtin 0 "variant +textured specular attenuation \\| 1 point" info)
# A texture is decoded when a rendered draw samples it, emissive ones too (the fixture's only texture is emissive);
# an image without a name is called by its path and MIME type.
glint_cli_test(info_counts_emissive_textures 0 "\"decoded\": true" info ${GLINT_GLTF_FIXTURES_DIR}/emissive.gltf --json)
glint_cli_test(info_names_unnamed_images 0 "texture +/images/0 \\(image/png\\): embedded"
               info ${GLINT_GLTF_FIXTURES_DIR}/images_data_uri.gltf)
# info lists every scene, camera, animation and light of a glTF file, not only the chosen camera (docs/cli.md, "glint
# info"); before, it printed one "camera" line for the camera rendered from.
glint_cli_test(info_lists_every_camera 0 "camera +2 \"top\" perspective, node 2 \"top camera\""
               info ${GLINT_GLTF_FIXTURES_DIR}/cameras.gltf)
glint_cli_test(info_lists_every_scene 0 "scene +0 \"zero\": nodes 0 \"camera\", 1 \"in scene 0\""
               info ${GLINT_GLTF_FIXTURES_DIR}/scenes.gltf)
glint_cli_test(info_lists_animations 0 "animation +0 \"raise left\": 1 s, 1 channel \\(not applied: --animation"
               info ${GLINT_GLTF_FIXTURES_DIR}/two_animations.gltf --time 1 --animation 1)
glint_cli_test(info_lists_lights 0 "light +0 point, node 1 \"light\" \\(placed\\)"
               info ${GLINT_GLTF_FIXTURES_DIR}/lights_point.gltf)
glint_cli_test(info_json_lists_animations 0 "\"duration\": 1.0"
               info ${GLINT_GLTF_FIXTURES_DIR}/two_animations.gltf --json)
# --animation chooses which animation --time samples (two_animations' render cases check the pictures).
glint_cli_test(unknown_animation 2 "glint: error: --animation 7: .*two_animations.gltf has no such animation \\(2"
               render ${GLINT_GLTF_FIXTURES_DIR}/two_animations.gltf --time 1 --animation 7 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(animation_without_time 2 "glint: error: --animation: chooses which animation --time samples"
               render ${GLINT_GLTF_FIXTURES_DIR}/two_animations.gltf --animation 1 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(time_without_animations_warns 0 "glint: warning: .*alpha_modes.gltf: --time 1: the file has no animations"
               render ${GLINT_GLTF_FIXTURES_DIR}/alpha_modes.gltf --time 1 -W 8 -H 8 -o ${GLINT_CLI_WORK}/still.png)
# No option silently ignored: --device with a back-end that has no devices, the same output twice.
glint_cli_test(device_without_devices 2 "glint: error: --device: chooses an EGL device, and --backend osmesa has none"
               render --backend osmesa --device 2 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(duplicate_output 2 "glint: error: -o .*/twice.png is given twice"
               render -W 8 -H 8 -o ${GLINT_CLI_WORK}/twice.png -o ${GLINT_CLI_WORK}/./twice.png)
glint_cli_test(rgba8_16_bit_hint_offers_what_works 2 "glint: hint: use --precision rgba32f \\(the default\\) for 16-bit"
               render --precision rgba8 --bit-depth 16 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(probe 0 "egl-surfaceless +works" probe)
glint_cli_test(probe_json 0 "\"max_samples\"" probe --json)
glint_cli_test(probe_json_multisample_textures 0 "\"max_color_texture_samples\": [1-9]" probe --json)

add_test(NAME cli.atomic_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/atomic_cli_test.sh $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/atomic)
set_tests_properties(cli.atomic_outputs PROPERTIES LABELS cli)
# File names that are not UTF-8 in every JSON report, JSON line and metadata block (docs/robustness.md, "Bad and hostile
# files").
add_test(NAME cli.non_utf8_names
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/non_utf8_names_test.sh $<TARGET_FILE:glint>
                 ${PROJECT_SOURCE_DIR}/scenes ${GLINT_CLI_WORK}/non-utf8)
set_tests_properties(cli.non_utf8_names PROPERTIES LABELS cli)
# Hostile inputs (docs/robustness.md, "Bad and hostile files"; issue 28): a NUL in a manifest's paths, FIFOs, read
# errors, bytes after a JSON document, node chains of 10^5 and 10^6, megabyte strings in messages, non-UTF-8 bytes on
# stderr.
add_test(NAME cli.hostile_inputs COMMAND ${GLINT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/hostile_inputs_test.py
                                         $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/hostile)
set_tests_properties(cli.hostile_inputs PROPERTIES LABELS cli TIMEOUT 300)
# SIGINT, SIGTERM and SIGHUP to a render, a reference render and a batch (docs/cli.md, "Interrupted commands"; issue
# 29): nothing but whole outputs left, 128 + the signal, one line.
add_test(NAME cli.interrupts COMMAND ${GLINT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/interrupt_test.py
                                     $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/interrupts)
set_tests_properties(cli.interrupts PROPERTIES LABELS cli TIMEOUT 300)
# Faults on every write and read path (docs/robustness.md, "Bad and hostile files"): real ones where the machine allows
# (a tmpfs in a private mount namespace), and always the same through the LD_PRELOAD library tools/fault_shim.c.
add_library(glint_fault_shim MODULE tools/fault_shim.c)
target_link_libraries(glint_fault_shim PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME cli.fault_injection
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/fault_injection_test.sh $<TARGET_FILE:glint>
                 $<TARGET_FILE:glint_fault_shim> ${GLINT_CLI_WORK}/faults)
set_tests_properties(cli.fault_injection PROPERTIES LABELS cli TIMEOUT 300)

# One alpha convention (docs/cli.md, "Alpha"): checked against oiiotool's reader, its --over and its own straight PNG.
add_test(NAME cli.alpha_convention
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/alpha_cli_test.sh $<TARGET_FILE:glint> ${GLINT_GLTF_FIXTURES_DIR}
                 ${GLINT_CLI_WORK}/alpha)
set_tests_properties(cli.alpha_convention PROPERTIES LABELS cli SKIP_RETURN_CODE 77)

# The ground-truth passes through the command line (docs/passes.md): EXR layers as oiiotool reads them, {pass} files,
# batch jobs and orbits, the refused outputs.
add_test(NAME cli.passes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/passes_cli_test.sh $<TARGET_FILE:glint> ${GLINT_GLTF_FIXTURES_DIR}
                 ${GLINT_CLI_WORK}/passes)
set_tests_properties(cli.passes PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
# COCO annotations: masks against the ID pass, a sharded batch merged against one process (docs/passes.md, "COCO").
add_test(NAME cli.coco COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/coco_cli_test.sh $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/coco)
set_tests_properties(cli.coco PROPERTIES LABELS cli)
# The Python snippet of docs/passes.md ("From Python"), run on glint's files (Debian's python3, with numpy).
add_test(NAME cli.python_snippet
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/python_snippet_test.py $<TARGET_FILE:glint>
                 ${PROJECT_SOURCE_DIR}/docs/passes.md ${GLINT_CLI_WORK}/python_snippet)
set_tests_properties(cli.python_snippet PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
# Sequences of an animation in one process (docs/cli.md, "Sequences").
add_test(NAME cli.sequences
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/sequence_cli_test.sh $<TARGET_FILE:glint> ${GLINT_GLTF_FIXTURES_DIR}
                 ${GLINT_CLI_WORK}/sequences)
set_tests_properties(cli.sequences PROPERTIES LABELS cli)
glint_cli_test(pass_unknown 2 "glint: error: --pass: unknown value 'dpeth' \\(did you mean 'depth'\\?\\)"
               render --pass dpeth -o ${GLINT_CLI_WORK}/never.exr)
glint_cli_test(pass_twice 2 "glint: error: --pass: depth is asked for twice"
               render --pass depth,uv --pass depth -o ${GLINT_CLI_WORK}/never.exr)
glint_cli_test(normal_space_without_normals 2 "--normal-space applies to the normal and geometric-normal passes only"
               render --pass depth --normal-space view -o ${GLINT_CLI_WORK}/never.exr)
glint_cli_test(depth_background_without_depth 2 "--depth-background applies to the depth and distance passes only"
               render --depth-background 0 -o ${GLINT_CLI_WORK}/never.exr)

# The heap in transparent huge pages (docs/dev/architecture.md, "Memory"): on by default, off on request, the same
# image.
add_test(NAME cli.huge_pages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/huge_pages_test.sh $<TARGET_FILE:glint>
                                     ${GLINT_CLI_WORK}/huge_pages)
set_tests_properties(cli.huge_pages PROPERTIES LABELS cli SKIP_RETURN_CODE 77)

add_test(NAME cli.gltf
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/gltf_cli_test.sh $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/gltf)
set_tests_properties(cli.gltf PROPERTIES LABELS cli)
# Issue 14.1: the shared sample models re-encoded by glTF-Transform (Draco, meshopt, quantized, WebP) render within
# the bounds tests/tools/compressed_variants_test.sh derives. scripts/setup.sh installs glTF-Transform here.
set(GLINT_GLTF_TRANSFORM ${PROJECT_BINARY_DIR}/tools/gltf-transform/node_modules/.bin/gltf-transform CACHE FILEPATH
    "npm's @gltf-transform/cli (scripts/setup.sh installs it there)")
add_test(NAME cli.gltf_compressed_variants
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/compressed_variants_test.sh $<TARGET_FILE:glint>
                 ${GLINT_CLI_WORK}/compressed_variants ${GLINT_GLTF_TRANSFORM})
set_tests_properties(cli.gltf_compressed_variants PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 400)
glint_cli_test(gltf_set_refused 2 "glint: error: --set applies to JSON scenes only"
               render ${GLINT_CLI_WORK}/any.gltf --set a=1 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(json_camera_refused 2 "glint: error: .*--camera"
               render ${PROJECT_SOURCE_DIR}/scenes/crates.json --camera 0 -o ${GLINT_CLI_WORK}/never.png)
# An option that does not apply to the scene given is an error, never ignored (the render options table's scope).
glint_cli_test(json_light_falloff_refused 2 "glint: error: --light-falloff applies to glTF files only"
               render ${PROJECT_SOURCE_DIR}/scenes/crates.json --light-falloff phong -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(builtin_scene_index_refused 2 "glint: error: --scene applies to glTF files only .*built-in"
               render --scene 1 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(info_time_refused 2 "glint: error: --time applies to glTF files only" info --time 1)
# --attenuation is the old spelling of --light-falloff: still accepted, with a warning.
glint_cli_test(attenuation_is_deprecated 0 "glint: warning: --attenuation is deprecated; use --light-falloff"
               render ${GLINT_GLTF_FIXTURES_DIR}/lights_point.gltf --attenuation phong -W 16 -H 16
               -o ${GLINT_CLI_WORK}/deprecated.png)
glint_cli_test(exposure_out_of_range 2 "glint: error: --exposure: must be between -64 and 64 EV"
               render --exposure 200 -o ${GLINT_CLI_WORK}/never.png)
# User input never reaches "this is a bug" (exit 5): a background beyond float is refused where it is given, one
# within it saturates under MSAA instead of summing to +Inf (docs/robustness.md, "Numerical robustness").
glint_cli_test(background_beyond_float 2 "glint: error: --background: colour components must be at most"
               render --background 1e39,0,0 -o ${GLINT_CLI_WORK}/never.exr)
glint_cli_test(scene_background_beyond_float 3 "glint: error: builtin:crates: /image/background: .*at most"
               render --set image.background=[1e39,0,0] -o ${GLINT_CLI_WORK}/never.exr)
glint_cli_test(background_at_1e38_under_msaa 0 "wrote"
               render --background 1e38,0,0 --msaa 4 --exr-type float -W 16 -H 16 -o ${GLINT_CLI_WORK}/bright.exr)
glint_cli_test(exposure_64_is_finite 0 "wrote"
               render --background 1e38,0,0 --exposure 64 --exr-type float -W 16 -H 16 -o ${GLINT_CLI_WORK}/bright.exr)

# Camera overrides go through the scene's camera checks, and an override the scene's camera cannot take is an error
# (docs/cli.md, "Camera overrides"); these rendered only background with exit 0 before.
set(GLINT_SCENES ${PROJECT_SOURCE_DIR}/scenes)
glint_cli_test(look_at_parallel_to_up 2 "glint: error: --look-at 0,10,7: the camera's up would be invalid: .*parallel"
               render ${GLINT_SCENES}/three_lights.json --look-at 0,10,7 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(up_parallel_to_view 2 "glint: error: --up 0,1.9,7: .*parallel to the view direction"
               render ${GLINT_SCENES}/three_lights.json --up 0,1.9,7 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(render_block_up_parallel_to_view 3 "three_lights.json: /render/up: .*parallel to the view direction"
               render ${GLINT_SCENES}/three_lights.json --set render.up=[0,1.9,7] -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(look_from_look_at_up_parallel 2
               "glint: error: --look-from 0,0,12 --look-at 0,0,0 --up 0,0,1: .*parallel to the view direction"
               render ${GLINT_SCENES}/crates.json --look-from 0,0,12 --look-at 0,0,0 --up 0,0,1
               -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(fov_on_orthographic_camera 2 "glint: error: --fov 30: the camera .* is orthographic"
               render ${GLINT_SCENES}/orthographic.json --fov 30 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(up_on_yaw_pitch_camera 2 "glint: error: --up 0,0,1: the camera .* is aimed by yaw and pitch"
               render ${GLINT_SCENES}/crates.json --up 0,0,1 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(up_with_look_at_on_yaw_pitch_camera 0 "wrote"
               render ${GLINT_SCENES}/crates.json --look-at -4,0,0 --up 1,1,0 -W 16 -H 16 -o ${GLINT_CLI_WORK}/up.png)
# -W or -H alone keeps the scene's aspect ratio: a JSON scene's image (320x240), the built-in scene's (800x600), a
# glTF camera's xmag/ymag (the alpha_modes fixture: 1.5 by 1).
glint_cli_test(width_alone_keeps_aspect 0 "wrote .* \\(160x120\\)"
               render ${GLINT_SCENES}/three_lights.json -W 160 -o ${GLINT_CLI_WORK}/aspect.png)
glint_cli_test(height_alone_keeps_aspect 0 "wrote .* \\(133x100\\)" render -H 100 -o ${GLINT_CLI_WORK}/aspect.png)
glint_cli_test(height_alone_keeps_gltf_aspect 0 "wrote .* \\(150x100\\)"
               render ${GLINT_GLTF_FIXTURES_DIR}/alpha_modes.gltf -H 100 -o ${GLINT_CLI_WORK}/aspect.png)
# The issue's own cases on the shared sample models (where ../shared/assets is present): a perspective camera's
# aspectRatio (Duck, 1.5) and an orthographic camera's xmag/ymag (Cameras.gltf camera 1, 1:1).
set(GLINT_SHARED_ASSETS ${PROJECT_SOURCE_DIR}/../shared/assets)
if(EXISTS ${GLINT_SHARED_ASSETS}/glb/Duck.glb AND EXISTS ${GLINT_SHARED_ASSETS}/gltf/Cameras.gltf)
  glint_cli_test(height_alone_keeps_perspective_aspect 0 "wrote .* \\(300x200\\)"
                 render ${GLINT_SHARED_ASSETS}/glb/Duck.glb -H 200 -o ${GLINT_CLI_WORK}/aspect.png)
  glint_cli_test(height_alone_keeps_orthographic_aspect 0 "wrote .* \\(240x240\\)"
                 render ${GLINT_SHARED_ASSETS}/gltf/Cameras.gltf --camera 1 -H 240 -o ${GLINT_CLI_WORK}/aspect.png)
endif()
# Every command of the README's sh code blocks runs and exits as its comment says (docs/dev/testing.md, "README
# examples"): the models they name are copied from the shared assets (those commands skip, saying so, without them).
add_test(NAME cli.readme_examples
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/readme_examples_test.py $<TARGET_FILE:glint>
                 ${PROJECT_SOURCE_DIR}/README.md ${GLINT_SHARED_ASSETS})
set_tests_properties(cli.readme_examples PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
glint_cli_test(both_sizes_win 0 "wrote .* \\(90x10\\)"
               render ${GLINT_GLTF_FIXTURES_DIR}/alpha_modes.gltf -W 90 -H 10 -o ${GLINT_CLI_WORK}/aspect.png)
# An empty view is written, but never silently: a warning on stderr and under "warnings" in --json.
glint_cli_test(empty_view_warns 0 "glint: warning: nothing was drawn: no geometry reaches the view"
               render --look-from 0,0,17 --look-at 0,0,100 -W 16 -H 16 -o ${GLINT_CLI_WORK}/empty.png)
glint_cli_test(empty_view_warning_in_json 0 "\"nothing was drawn: no geometry reaches the view"
               render --look-from 0,0,17 --look-at 0,0,100 -W 16 -H 16 --json -o ${GLINT_CLI_WORK}/empty.png)
glint_cli_test(drawn_view_has_no_warnings 0 "\"warnings\": \\[\\]" render -W 16 -H 16 --json -o ${GLINT_CLI_WORK}/drawn.png)

# glint compare's exit codes on the repository's own goldens: 0 pass, 1 differ, 2 usage, 3 unreadable input.
set(GLINT_GOLDEN ${PROJECT_SOURCE_DIR}/golden)
glint_cli_test(compare_help 0 "--failpercent" compare --help)
glint_cli_test(compare_identical 0 "PASS: identical" compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png)
# The PNG is the EXR quantised with dither: within 1.5 levels (a one-code dither step plus half-float rounding),
# so a pass with the one-level warning printed.
glint_cli_test(compare_png_with_exr 0 "WARNING: within tolerance" compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.exr)
glint_cli_test(compare_differ 1 "FAILURE: [0-9]+ pixels .* over 3/255"
               compare ${GLINT_GOLDEN}/crates_no_msaa.png ${GLINT_GOLDEN}/crates.png)
glint_cli_test(compare_sizes 1 "FAILURE: sizes differ: ACTUAL is 160x120, EXPECTED 200x150"
               compare ${GLINT_GOLDEN}/scene_crates.png ${GLINT_GOLDEN}/crates.png)
# A warning is printed and still exits 0.
glint_cli_test(compare_loose 0 "WARNING: within tolerance, with warnings" compare ${GLINT_GOLDEN}/crates_no_msaa.png ${GLINT_GOLDEN}/crates.png --failpercent 100)
glint_cli_test(compare_missing 3 "glint: error: [^ ]*no-such.png: cannot read: No such file or directory"
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_CLI_WORK}/no-such.png)
glint_cli_test(compare_not_an_image 3 "glint: error: [^ ]*crates.json: "
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.json)
glint_cli_test(compare_bad_threshold 2 "glint: error: --fail: '3/0' divides by zero"
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png --fail 3/0)
glint_cli_test(compare_negative_threshold 2 "glint: error: --hardfail: '-1' is negative"
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png --hardfail -1)
glint_cli_test(compare_failpercent_beyond_100 2 "glint: error: --failpercent: 150 is not a percentage"
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png --failpercent 150)
glint_cli_test(compare_negative_allowfailures 2 "glint: error: --allowfailures: -1 is negative"
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png --allowfailures -1)
glint_cli_test(compare_hexadecimal_threshold 2 "glint: error: --fail: '0x10' is not a decimal number"
               compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png --fail 0x10)
glint_cli_test(compare_skipped_diff_says_why 1 "--diff/--mask not written: no pixels were compared \\(size_mismatch\\)"
               compare ${GLINT_GOLDEN}/scene_crates.png ${GLINT_GOLDEN}/crates.png --diff ${GLINT_CLI_WORK}/never.png)
glint_cli_test(compare_bad_space 2 "glint: error:.*--space" compare ${GLINT_GOLDEN}/crates.png ${GLINT_GOLDEN}/crates.png --space log)
glint_cli_test(compare_one_image 2 "glint: error:.*EXPECTED" compare ${GLINT_GOLDEN}/crates.png)
glint_cli_test(compare_unwritable_diff 5 "glint: error: /dev/null/diff.png: cannot write: Not a directory"
               compare ${GLINT_GOLDEN}/crates_no_msaa.png ${GLINT_GOLDEN}/crates.png --diff /dev/null/diff.png)

# The artefacts, --json, --junit and the golden workflow end to end (missing golden, accepting it, a failing case
# with its heat map, mask and HTML report).
add_test(NAME cli.compare_artefacts_and_golden_workflow
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/compare_cli_test.sh $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/compare
                 ${GLINT_GOLDEN})
set_tests_properties(cli.compare_artefacts_and_golden_workflow PROPERTIES LABELS cli)
# The reference engine through the CLI: the same outputs and report, its own renderer string and statistics.
glint_cli_test(reference_engine 0 "\"renderer\": \"glint reference engine \\(CPU ray caster, double precision, 2x2 centred"
               render --engine reference --reference-samples 2 -W 64 --json -o ${GLINT_CLI_WORK}/reference.png)
glint_cli_test(reference_engine_reports_its_work 0 "^    \"triangles\": 60,?$"
               render --engine reference --reference-samples 1 -W 32 --json -o ${GLINT_CLI_WORK}/reference1.exr)
glint_cli_test(bad_reference_samples 2 "glint: error: --reference-samples: must be between 1 and 64, got 65"
               render --engine reference --reference-samples 65 -o ${GLINT_CLI_WORK}/never.png)
glint_cli_test(bad_engine 2 "glint: error: --engine: unknown value 'referense' \\(did you mean 'reference'\\?\\)"
               render --engine referense -o ${GLINT_CLI_WORK}/never.png)
# glint tradeoff: the CSV and JSON tables and the plot (tests/tools/tradeoff_test.py).
# Debian's python3 where there is one: the plot needs its python3-matplotlib.
if(EXISTS /usr/bin/python3)
  set(GLINT_DEBIAN_PYTHON /usr/bin/python3)
else()
  set(GLINT_DEBIAN_PYTHON python3)
endif()
add_test(NAME cli.tradeoff_table COMMAND ${GLINT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/tradeoff_test.py
                                         $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/tradeoff)
set_tests_properties(cli.tradeoff_table PROPERTIES LABELS cli TIMEOUT 300)
glint_cli_test(auto_quality_reports_its_choice 0 "glint: auto-quality psnr:30: --quality draft"
               render --auto-quality psnr:30 -W 64 -o ${GLINT_CLI_WORK}/auto.png)
glint_cli_test(bad_auto_quality 2 "glint: error: --auto-quality: expected psnr:DB \\(above 0\\) or levels:N"
               render --auto-quality psnr -o ${GLINT_CLI_WORK}/never.png)

# glint batch (docs/batch.md, "Batch rendering"): JSON lines, failures, a manifest refused whole, templates, resume,
# shards, the job recorded in each image, SIGTERM, memory over thousands of jobs (tests/tools/batch_test.py).
add_test(NAME cli.batch COMMAND ${GLINT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/batch_test.py
                                $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/batch)
set_tests_properties(cli.batch PROPERTIES LABELS cli TIMEOUT 300)
# Issue 13.4a: 4 shards under GNU parallel give the one-process batch's images, byte for byte.
add_test(NAME cli.batch_gnu_parallel COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/batch_parallel_test.sh
                                             $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/batch_parallel)
set_tests_properties(cli.batch_gnu_parallel PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
glint_cli_test(batch_needs_a_manifest 2 "glint: error: manifest is required" batch)
glint_cli_test(batch_bad_shard 2 "glint: error: --shard '5': expected I/N" batch - --shard 5)
# Issue 13.4b: a single-node Slurm cluster started by the test runs the same 40 jobs as a 4-task array job.
add_test(NAME cli.batch_slurm_array COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/batch_slurm_test.sh
                                            $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/batch_slurm)
set_tests_properties(cli.batch_slurm_array PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
# Several images from one glint render: scenes, --orbit, --camera all, templates, clashes (tests/tools/render_views_test.py).
add_test(NAME cli.render_views COMMAND ${GLINT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_views_test.py
                                       $<TARGET_FILE:glint> ${GLINT_CLI_WORK}/views ${GLINT_SHARED_ASSETS})
set_tests_properties(cli.render_views PROPERTIES LABELS cli TIMEOUT 120)
# Issue 13.5: cmake --install into a temporary prefix renders from there, its module found relative to the
# executable; cpack builds a .deb with Debian's runtime packages as its dependencies (tests/tools/install_test.sh).
add_test(NAME cli.install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/install_test.sh ${PROJECT_BINARY_DIR}
                                  ${GLINT_CLI_WORK}/install)
set_tests_properties(cli.install PROPERTIES LABELS cli TIMEOUT 300)
# Issue 13.5: the Dockerfile's image runs the Kubernetes Indexed Job's command and makes the host batch's images.
# Opt-in (GLINT_DOCKER_TEST=1 and a Docker daemon; it builds the image), else it skips and says why.
add_test(NAME cli.docker_image COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/docker_test.sh $<TARGET_FILE:glint>
                                       ${PROJECT_SOURCE_DIR} ${GLINT_CLI_WORK}/docker)
set_tests_properties(cli.docker_image PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 3600 RUN_SERIAL TRUE)
