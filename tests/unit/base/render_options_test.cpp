// The render options table: every derived use (merging, resolving, render blocks, reports, help defaults,
// applicability) works for every row, so a new row cannot be half-wired.
#include "renderer/base/render_options.h"

#include <gtest/gtest.h>

#include <set>

#include "renderer/base/errors.h"

namespace glint {
namespace {

using nlohmann::json;

// A value other than the default for every option, as a batch job would write it. A row added to the table
// without a sample here fails EveryOptionHasASample.
json every_option() {
  return {{"set", {"lights[0].attenuation=0.5"}},
          {"scene", 1},
          {"camera", "front"},
          {"allow_external", true},
          {"light_falloff", "phong"},
          {"time", 0.25},
          {"animation", "walk"},
          {"segments", 128},
          {"max_texture_pixels", 4096},
          {"max_vertices", 1000},
          {"width", 64},
          {"height", 48},
          {"quality", "draft"},
          {"auto_quality", "psnr:45"},
          {"engine", "reference"},
          {"reference_samples", 4},
          {"reference_jitter", true},
          {"look_from", {1, 2, 3}},
          {"look_at", {0, 0, 0}},
          {"up", {0, 0, 1}},
          {"fov", 30},
          {"msaa", 8},
          {"ssaa", 3},
          {"precision", "rgba16f"},
          {"lighting", "vertex"},
          {"texture_lod_bias", -1.5},
          {"texture_filter", "nearest"},
          {"transfer", "gamma"},
          {"gamma", 1.8},
          {"bit_depth", 16},
          {"png_level", 6},
          {"dither", false},
          {"exr_type", "float"},
          {"exposure", -1},
          {"tone_map", "khronos-neutral"},
          {"depth_range", {0.5, 20}},
          {"background", {0.1, 0.2, 0.3, 0.5}},
          {"transparent", true},
          {"pass", {"depth", "instance_id"}},
          {"normal_space", "view"},
          {"depth_background", -1.0},
          {"backend", "egl-device"},
          {"device", 2},
          {"threads", 3}};
}

TEST(RenderOptionsTable, EveryRowIsComplete) {
  std::set<std::string_view> names;
  for (const OptionRow& row : render_option_table()) {
    EXPECT_TRUE(names.insert(row.name).second) << "duplicate " << row.name;
    EXPECT_FALSE(row.help.empty()) << row.name;
    EXPECT_TRUE(row.flag || !row.value_name.empty()) << row.name;
    EXPECT_TRUE(row.is_set && row.take && row.from_text && row.from_json && row.problem && row.resolve && row.report &&
                row.text)
        << row.name;
    EXPECT_EQ(find_render_option(row.name), &row);
  }
  EXPECT_EQ(find_render_option("no_such_option"), nullptr);
}

TEST(RenderOptionsTable, DeviceNeedsABackendWithDevices) {
  EXPECT_THROW(parse_render_block({{"backend", "osmesa"}, {"device", 1}}, "job.json", ""), InputError);
  EXPECT_NO_THROW(parse_render_block({{"backend", "auto"}, {"device", 1}}, "job.json", ""));
}

TEST(RenderOptionsTable, EveryOptionHasASample) {
  for (const OptionRow& row : render_option_table()) EXPECT_TRUE(every_option().contains(row.name)) << row.name;
}

TEST(RenderOptionsTable, MergeResolveAndReportCoverEveryRow) {
  const RenderOptions all = parse_render_block(every_option(), "job.json", "", /*allow_before_load=*/true);
  RenderOptions merged;
  merged.merge(all);
  const RenderSettings defaults;
  const RenderSettings resolved = resolve_settings(merged);
  const json report = settings_json(resolved);
  for (const OptionRow& row : render_option_table()) {
    EXPECT_TRUE(row.is_set(all)) << row.name << " not parsed";
    EXPECT_TRUE(row.is_set(merged)) << row.name << " not merged";
    EXPECT_NE(row.text(resolved), row.text(defaults)) << row.name << " not resolved into its settings member";
    EXPECT_EQ(report.contains(row.name), row.reported) << row.name;
  }
  EXPECT_EQ(resolved.load.set_overrides, std::vector<std::string>{"lights[0].attenuation=0.5"});
  EXPECT_EQ(resolved.frame.msaa, 8);
  EXPECT_EQ(resolved.output.bit_depth, 16);
  EXPECT_EQ(resolved.backend.kind, BackendKind::egl_device);
  EXPECT_EQ(report["exr_type"], "float");
  EXPECT_EQ(report["look_from"], json({1.0, 2.0, 3.0}));
}

TEST(RenderOptionsTable, PassesAreRepeatableOrCommaSeparatedAndEachOnce) {
  const OptionRow* pass = find_render_option("pass");
  ASSERT_NE(pass, nullptr);
  EXPECT_TRUE(pass->repeatable);
  RenderOptions layer;
  set_option_from_text(*pass, layer, "--pass", {"depth", "normal,instance_id"});
  const RenderSettings settings = resolve_settings(layer);
  EXPECT_EQ(settings.frame.passes, (std::vector<PassKind>{PassKind::depth, PassKind::normal, PassKind::instance_id}));
  EXPECT_TRUE(settings.frame.wants(PassKind::normal));
  EXPECT_FALSE(settings.frame.wants(PassKind::uv));
  EXPECT_EQ(pass->text(settings), "depth,normal,instance_id") << "the command line's spelling, read back the same";
  EXPECT_EQ(settings_json(settings)["pass"], json({"depth", "normal", "instance_id"}));
  try {
    set_option_from_text(*pass, layer, "--pass", {"dpeth"});
    FAIL() << "an unknown pass was taken";
  } catch (const UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("did you mean 'depth'"), std::string::npos) << error.what();
  }
  RenderOptions twice;
  set_option_from_text(*pass, twice, "--pass", {"depth", "uv,depth"});
  const std::optional<OptionProblem> problem = find_option_problem(twice);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(problem->option, "pass");
  EXPECT_NE(problem->message.find("depth is asked for twice"), std::string::npos) << problem->message;
  // A render block takes one name or a list.
  EXPECT_EQ(parse_render_block(json{{"pass", "albedo"}}, "s.json", "/render").passes,
            std::vector<PassKind>{PassKind::albedo});
  EXPECT_THROW(parse_render_block(json{{"pass", json::array()}}, "s.json", "/render"), InputError);
  EXPECT_THROW(parse_render_block(json{{"pass", {"depth", 3}}}, "s.json", "/render"), InputError);
}

TEST(RenderOptionsTable, TimeTakesSecondsOrASequence) {
  const OptionRow* time = find_render_option("time");
  ASSERT_NE(time, nullptr);
  RenderOptions layer;
  set_option_from_text(*time, layer, "--time", {"0:1:0.25"});
  ASSERT_TRUE(layer.time_sequence.has_value());
  EXPECT_FALSE(layer.time.has_value());
  EXPECT_EQ(layer.time_sequence->frames(), 5u);
  EXPECT_DOUBLE_EQ(layer.time_sequence->time(4), 1.0);
  EXPECT_EQ((TimeSequence{0.0, 1.0, 0.3}).frames(), 4u) << "0, 0.3, 0.6, 0.9: END is not passed";
  EXPECT_EQ((TimeSequence{0.0, 0.3, 0.1}).frames(), 4u) << "END itself, within float error of 3 steps";
  set_option_from_text(*time, layer, "--time", {"0.5"});
  EXPECT_EQ(layer.time, 0.5);
  EXPECT_FALSE(layer.time_sequence.has_value()) << "the last value given wins";
  EXPECT_THROW(set_option_from_text(*time, layer, "--time", {"0:1"}), UsageError);
  EXPECT_THROW(set_option_from_text(*time, layer, "--time", {"0:1:0"}), UsageError);
  EXPECT_THROW(set_option_from_text(*time, layer, "--time", {"0:1e9:0.001"}), UsageError) << "too many frames";
  RenderOptions merged;
  RenderOptions sequence;
  sequence.time_sequence = TimeSequence{0.0, 2.0, 1.0};
  merged.time = 3.0;
  merged.merge(sequence);
  EXPECT_TRUE(merged.time_sequence.has_value());
  EXPECT_FALSE(merged.time.has_value());
}

TEST(RenderOptionsTable, TheUpperLayerWinsOnlyWhereItIsSet) {
  RenderOptions scene;
  scene.msaa = 8;
  scene.gamma = 2.4;
  RenderOptions command_line;
  command_line.msaa = 1;
  scene.merge(command_line);
  EXPECT_EQ(scene.msaa, 1);
  EXPECT_EQ(scene.gamma, 2.4);
}

TEST(RenderOptionsTable, ASceneRenderBlockRefusesWhatChoosesTheSceneItself) {
  try {
    parse_render_block(json{{"time", 1.0}}, "scene.json", "/render");
    FAIL() << "a render block accepted time";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/render/time");
    EXPECT_NE(error.message().find("a render block has no \"time\""), std::string::npos) << error.message();
  }
  EXPECT_NO_THROW(parse_render_block(json{{"time", 1.0}}, "job.json", "/jobs/0", /*allow_before_load=*/true));
}

TEST(RenderOptionsTable, RenderBlockValuesAreCheckedWithTheirPointer) {
  try {
    parse_render_block(json{{"exposure", 100}}, "scene.json", "/render");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/render/exposure");
    EXPECT_NE(error.message().find("between -64 and 64"), std::string::npos) << error.message();
  }
  try {
    parse_render_block(json{{"precision", "rgba9"}}, "scene.json", "/render");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/render/precision");
    EXPECT_NE(error.message().find("did you mean \"rgba8\"?"), std::string::npos) << error.message();
  }
}

TEST(RenderOptionsTable, CommandLineTextIsParsedPerKind) {
  RenderOptions layer;
  const auto set = [&layer](std::string_view name, const std::vector<std::string>& values) {
    set_option_from_text(*find_render_option(name), layer, option_flag(name), values);
  };
  set("msaa", {"8"});
  set("look_from", {"1,2,3"});
  set("background", {"0.5,0.5,0.5"});
  set("precision", {"rgba8"});
  set("dither", {"off"});
  set("transparent", {"on"});
  set("set", {"a=1", "b=2"});
  set("width", {"10", "20"});  // the last occurrence of a single-valued option counts
  EXPECT_EQ(layer.msaa, 8);
  EXPECT_EQ(layer.look_from, glm::dvec3(1, 2, 3));
  EXPECT_EQ(layer.background, glm::dvec4(0.5, 0.5, 0.5, 1.0));
  EXPECT_EQ(layer.precision, Precision::rgba8);
  EXPECT_EQ(layer.dither, false);
  EXPECT_EQ(layer.transparent, true);
  EXPECT_EQ(layer.set, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_EQ(layer.width, 20);

  const auto message = [&set](std::string_view name, std::string text) {
    try {
      set(name, {std::move(text)});
    } catch (const UsageError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("msaa", "four"), "--msaa: 'four' is not a whole number");
  EXPECT_EQ(message("look_at", "1,2"), "--look-at: expected 3 comma-separated numbers, got 2");
  EXPECT_EQ(message("precision", "rgba9"), "--precision: unknown value 'rgba9' (did you mean 'rgba8'?)");
  EXPECT_EQ(message("dither", "maybe"), "--dither: expected on or off, got 'maybe'");
  // Beyond an int is out of the option's range, not "not an integer" (issue 29).
  EXPECT_EQ(message("width", "99999999999"),
            "--width: 99999999999 is out of range: must be between 1 and 65536 pixels");
  EXPECT_EQ(message("png_level", "-99999999999"),
            "--png-level: -99999999999 is out of range: must be a zlib level from 0 to 9");
  // Blanks after the commas, as a user quotes "1, 2, 3" in a shell, are not part of the numbers.
  EXPECT_EQ(message("look_from", " 4, 5,\t6 "), "accepted");
  EXPECT_EQ(layer.look_from, glm::dvec3(4, 5, 6));
  EXPECT_EQ(message("look_from", "1,,3"), "--look-from: '' is not a finite number");
}

TEST(RenderOptionsTable, HelpDefaultsComeFromTheDefaultSettings) {
  EXPECT_EQ(option_default_text(*find_render_option("msaa")), "4");
  EXPECT_EQ(option_default_text(*find_render_option("precision")), "rgba32f");
  EXPECT_EQ(option_default_text(*find_render_option("gamma")), "2.2");
  EXPECT_EQ(option_default_text(*find_render_option("dither")), "on");
  EXPECT_EQ(option_default_text(*find_render_option("light_falloff")), "gltf");
  EXPECT_EQ(option_default_text(*find_render_option("width")), "the scene's, else 800x600");
  EXPECT_EQ(option_default_text(*find_render_option("transparent")), "");
  EXPECT_EQ(option_default_text(*find_render_option("look_from")), "");
}

TEST(RenderOptionsTable, TheSummaryNamesWhatMadeThePixels) {
  // Only what made the pixels (issue 29): no gamma under the sRGB curve, no GL knobs for the reference engine.
  EXPECT_EQ(settings_summary(RenderSettings{}),
            "msaa=4 precision=rgba32f texture_lod_bias=-1 transfer=srgb bit_depth=8 dither=on exr_type=half "
            "exposure=0");
  RenderSettings supersampled;
  supersampled.frame.ssaa = 2;
  EXPECT_EQ(settings_summary(supersampled),
            "msaa=4 ssaa=2 precision=rgba32f texture_lod_bias=-1 transfer=srgb bit_depth=8 dither=on "
            "exr_type=half exposure=0");
  RenderSettings reference;
  reference.frame.engine = Engine::reference;
  reference.frame.reference_samples = 16;
  EXPECT_EQ(settings_summary(reference),
            "engine=reference reference_samples=16 texture_lod_bias=-1 transfer=srgb bit_depth=8 dither=on "
            "exr_type=half exposure=0");
  RenderSettings tutorial;
  tutorial.output.transfer = Transfer::gamma;
  EXPECT_EQ(settings_summary(tutorial),
            "msaa=4 precision=rgba32f texture_lod_bias=-1 transfer=gamma gamma=2.2 bit_depth=8 dither=on "
            "exr_type=half exposure=0");
}

TEST(RenderOptionsTable, AnOptionForAnotherKindOfSceneIsAnError) {
  const auto refusal = [](const RenderOptions& options, SceneKind kind) {
    try {
      check_options_apply(options, kind, "x");
    } catch (const UsageError& error) {
      return std::string(error.what());
    }
    return std::string("applies");
  };
  RenderOptions gltf_only;
  gltf_only.light_falloff = LightFalloff::gltf;  // even the default, when asked for, is refused
  EXPECT_EQ(refusal(gltf_only, SceneKind::json), "--light-falloff applies to glTF files only (x is a JSON scene)");
  EXPECT_EQ(refusal(gltf_only, SceneKind::builtin),
            "--light-falloff applies to glTF files only (x is the built-in JSON scene)");
  EXPECT_EQ(refusal(gltf_only, SceneKind::gltf), "applies");
  RenderOptions json_only;
  json_only.set = std::vector<std::string>{"a=1"};
  EXPECT_EQ(refusal(json_only, SceneKind::gltf), "--set applies to JSON scenes only (x is a glTF file)");
  EXPECT_EQ(refusal(json_only, SceneKind::builtin), "applies");
  RenderOptions anywhere;
  anywhere.allow_external = true;  // JSON scenes may hold glTF meshes
  anywhere.msaa = 1;
  for (SceneKind kind : {SceneKind::builtin, SceneKind::json, SceneKind::gltf}) {
    EXPECT_EQ(refusal(anywhere, kind), "applies");
  }
}

}  // namespace
}  // namespace glint
