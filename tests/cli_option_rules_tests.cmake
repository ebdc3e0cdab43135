# Issue 29 §3 and §5: no option silently does nothing, and parsing that helps (docs/cli.md, "Options that cannot
# apply"). An option that cannot apply to the command is an error naming it and why (exit 2); a value the machine
# cannot give is a warning. Each case below was accepted without a word, or answered unhelpfully, before.
set(GLINT_RULES_WORK ${GLINT_CLI_WORK}/option_rules)
file(MAKE_DIRECTORY ${GLINT_RULES_WORK})

# Options that cannot change the image or its files.
glint_cli_test(rule_reference_engine_takes_no_ssaa 2 "--ssaa does nothing with --engine reference"
               render --engine reference --ssaa 2 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
glint_cli_test(rule_reference_engine_takes_no_msaa 2 "--msaa does nothing with --engine reference"
               render --engine reference --msaa 8 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
glint_cli_test(rule_reference_preset_takes_no_precision 2 "--precision does nothing with --engine reference"
               render --quality reference --precision rgba16f -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
glint_cli_test(rule_gl_engine_takes_no_reference_samples 2
               "--reference-samples applies to the reference engine only"
               render --reference-samples 2 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
glint_cli_test(rule_gamma_needs_transfer_gamma 2 "--gamma applies to --transfer gamma only"
               render --gamma 2.0 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
glint_cli_test(rule_gamma_with_transfer_gamma_renders 0 "wrote"
               render --transfer gamma --gamma 2.0 -W 8 -H 6 -o ${GLINT_RULES_WORK}/gamma.png)
glint_cli_test(rule_bit_depth_needs_png_or_tiff 2 "--bit-depth applies to PNG and TIFF outputs only"
               render --bit-depth 16 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.jpg)
glint_cli_test(rule_bit_depth_with_a_png_among_outputs 0 "wrote"
               render --bit-depth 16 -W 8 -H 6 -o ${GLINT_RULES_WORK}/deep.png -o ${GLINT_RULES_WORK}/deep.jpg)
glint_cli_test(rule_png_level_needs_png 2 "--png-level applies to PNG outputs only"
               render --png-level 6 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.exr)
glint_cli_test(rule_exr_type_needs_exr 2 "--exr-type applies to EXR outputs only"
               render --exr-type float -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
glint_cli_test(rule_dither_needs_an_encoded_output 2 "--dither applies to PNG, TIFF and JPEG outputs only"
               render --dither off -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.exr)
glint_cli_test(rule_tone_map_needs_a_display_output 2 "--tone-map applies to PNG, TIFF and JPEG outputs only"
               render --tone-map aces -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.exr)
glint_cli_test(rule_tone_map_with_a_png_among_outputs 0 "wrote"
               render --tone-map aces -W 8 -H 6 -o ${GLINT_RULES_WORK}/mapped.png -o ${GLINT_RULES_WORK}/linear.exr)
glint_cli_test(rule_auto_quality_chooses_the_engine 2 "--engine cannot be given with --auto-quality"
               render --auto-quality psnr:30 --engine gl -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
# An explicit --device is that EGL device or an error, never a quiet fall back to another back-end (exit 4).
glint_cli_test(rule_missing_device_is_an_error 4 "--device 99 does not exist"
               render --device 99 -W 8 -H 6 -o ${GLINT_RULES_WORK}/never.png)
# A value the machine cannot give is a warning, in --json's warnings too (llvmpipe has 4 samples at most; a GPU
# with 16 fails this test, saying so).
glint_cli_test(rule_msaa_beyond_the_gl_warns 0 "\"--msaa 16: this GL gives at most"
               render --msaa 16 --json -W 8 -H 6 -o ${GLINT_RULES_WORK}/msaa.png)
# glint tradeoff measures the presets and engines itself and writes no images: those options are not its own.
glint_cli_test(rule_tradeoff_has_no_quality 2 "glint tradeoff has no --quality: it measures every preset"
               tradeoff --quality final)
glint_cli_test(rule_tradeoff_has_no_bit_depth 2 "glint tradeoff has no --bit-depth: it writes no images"
               tradeoff --bit-depth 16)
glint_cli_test(rule_camera_all_is_gltf_only 2 "--camera applies to glTF files only"
               render ${PROJECT_SOURCE_DIR}/scenes/crates.json --camera all -o ${GLINT_RULES_WORK}/never_{index}.png)

# Parsing that helps.
glint_cli_test(rule_mistyped_option_suggests 2 "glint render: unknown option --msa \\(did you mean --msaa\\?\\)"
               render --msa 4)
glint_cli_test(rule_mistyped_batch_option_suggests 2 "unknown option --skip-existin \\(did you mean --skip-existing\\?\\)"
               batch - --skip-existin)
glint_cli_test(rule_orbit_word_is_not_a_number 2 "--orbit: 'abc' is not a whole number" render --orbit abc)
glint_cli_test(rule_orbit_zero_is_out_of_range 2 "--orbit: 0 is out of range \\(1 to 100000\\)" render --orbit 0)
glint_cli_test(rule_width_beyond_an_int_is_out_of_range 2
               "--width: 99999999999 is out of range: must be between 1 and 65536 pixels" render -W 99999999999)
glint_cli_test(rule_vector_with_blanks 0 "wrote"
               render --look-from "1, 2, 17" -W 8 -H 6 -o ${GLINT_RULES_WORK}/blanks.png)
glint_cli_test(rule_job_timeout_nan 2 "--job-timeout: 'nan' is not a finite number of seconds" batch - --job-timeout nan)
glint_cli_test(rule_job_timeout_zero 2 "--job-timeout: must be more than 0 seconds, got 0$" batch - --job-timeout 0)
glint_cli_test(rule_info_calls_an_unnamed_mesh_by_index 0 "mesh       mesh 0: 4 vertices, 2 triangles"
               info ${GLINT_GLTF_FIXTURES_DIR}/base_color.gltf)
# --help gives ranges in words: never CLI11's "INT:INT in [1 - 100000]", nor a 309-digit double.
foreach(subcommand render batch info compare probe tradeoff)
  add_test(NAME cli.rule_${subcommand}_help_in_words COMMAND $<TARGET_FILE:glint> ${subcommand} --help)
  set_tests_properties(cli.rule_${subcommand}_help_in_words PROPERTIES LABELS cli
                       FAIL_REGULAR_EXPRESSION "in \\[|INT:|FLOAT|[0-9]{12}|--camera NAME\\|INDEX ")
endforeach()

# Issue 29 §9: threads from the CPUs glint may run on (affinity mask, cgroup quota), --threads N over them, never a
# change in the output (tests/tools/threads_test.sh).
add_test(NAME cli.threads COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/threads_test.sh $<TARGET_FILE:glint>
                                  ${GLINT_RULES_WORK}/threads)
set_tests_properties(cli.threads PROPERTIES LABELS cli TIMEOUT 120)
glint_cli_test(rule_threads_out_of_range 2 "--threads: must be between 1 and 1024, got 0" render --threads 0)

# Checks before work (issue 29 §5): glint tradeoff reserves its outputs and checks the plot's format before it
# measures anything (its progress lines, "tradeoff: reference", must not appear).
glint_cli_test(rule_tradeoff_checks_its_outputs_first 5 "/dev/null/x/t.csv: .*Not a directory"
               tradeoff -W 16 -H 12 --frames 1 --csv /dev/null/x/t.csv)
glint_cli_test(rule_tradeoff_checks_the_plot_format_first 2 "--plot .*t.bmp: the plot is drawn as PNG, SVG or PDF"
               tradeoff -W 16 -H 12 --frames 1 --plot ${GLINT_RULES_WORK}/t.bmp)
set_tests_properties(cli.rule_tradeoff_checks_its_outputs_first cli.rule_tradeoff_checks_the_plot_format_first
                     PROPERTIES FAIL_REGULAR_EXPRESSION "tradeoff: reference")

# Every requested comparison has its --json object, an unreadable input's too (issue 29 §4: nothing on stdout).
glint_cli_test(rule_compare_missing_input_has_its_json 3 "\"reason\": \"missing_input\""
               compare ${PROJECT_SOURCE_DIR}/golden/crates.png ${GLINT_RULES_WORK}/no-such-image.png --json)

# Issue 29 §4: an image's glint:command makes it again byte for byte; glint:settings names only what made the pixels.
add_test(NAME cli.metadata_reproduces_the_image
         COMMAND ${GLINT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/metadata_reproduces_test.py
                 $<TARGET_FILE:glint> ${GLINT_RULES_WORK}/reproduce)
set_tests_properties(cli.metadata_reproduces_the_image PROPERTIES LABELS cli TIMEOUT 120)

# The auto-quality ladder is the measured front (issue 29 §5): psnr:48 on the crates' trial is met by --ssaa 2
# --msaa 1 (48.3 dB), which the old fixed ladder skipped for --ssaa 3.
glint_cli_test(rule_auto_quality_ladder_is_the_front 0 "auto-quality psnr:48: --ssaa 2 --msaa 1 \\("
               render --auto-quality psnr:48 -o ${GLINT_RULES_WORK}/auto48.png)

# Progress on long work (issue 29 §6; docs/cli.md, "Progress"): --progress shows each stage even into a log, and
# without it a pipe sees no progress (the default shows it on a terminal only, after a second).
glint_cli_test(rule_progress_names_the_drawing 0 "^glint: drawing 64x48, "
               render --progress -W 64 -H 48 -o ${GLINT_RULES_WORK}/progress.png)
glint_cli_test(rule_progress_names_the_encoding 0 "^glint: encoding .*progress_encoding.png, "
               render --progress -W 64 -H 48 -o ${GLINT_RULES_WORK}/progress_encoding.png)
glint_cli_test(rule_progress_names_the_reference_engine 0 "glint: reference engine, 16x12"
               render --progress --engine reference --reference-samples 1 -W 16 -H 12
               -o ${GLINT_RULES_WORK}/progress_reference.png)
add_test(NAME cli.rule_no_progress_into_a_pipe COMMAND $<TARGET_FILE:glint> render --engine reference
                                                       --reference-samples 1 -W 16 -H 12 -o ${GLINT_RULES_WORK}/quiet.png)
set_tests_properties(cli.rule_no_progress_into_a_pipe PROPERTIES LABELS cli
                     FAIL_REGULAR_EXPRESSION "glint: drawing|glint: reference engine|glint: encoding")
# An option CLI11 took with its value attached (-W800) is not blamed for the unknown one after it; dashes alone are
# a usage error, not an internal one.
glint_cli_test(rule_unknown_option_after_an_attached_value 2 "glint render: unknown option --bogus"
               render -W800 --bogus)
glint_cli_test(rule_dashes_alone_are_a_usage_error 2 "glint: error: .*---" probe ---)
