// The settings tree: enum spellings (docs/dev/architecture.md, "The render options table"), layer merging and the range
// checks of resolve_settings.
#include "renderer/base/settings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/base/render_options.h"

namespace glint {
namespace {

TEST(Settings, EnumSpellingsAreThoseOfTheCommandLine) {
  EXPECT_EQ(to_string(Precision::rgba8), "rgba8");
  EXPECT_EQ(to_string(Precision::rgba16f), "rgba16f");
  EXPECT_EQ(to_string(Precision::rgba32f), "rgba32f");
  EXPECT_EQ(to_string(Transfer::srgb), "srgb");
  EXPECT_EQ(to_string(Transfer::gamma), "gamma");
  EXPECT_EQ(to_string(ExrType::half), "half");
  EXPECT_EQ(to_string(ExrType::float32), "float");
  EXPECT_EQ(to_string(BackendKind::automatic), "auto");
  EXPECT_EQ(to_string(BackendKind::egl_device), "egl-device");
  EXPECT_EQ(to_string(BackendKind::egl_surfaceless), "egl-surfaceless");
  EXPECT_EQ(to_string(BackendKind::egl_pbuffer), "egl-pbuffer");
  EXPECT_EQ(to_string(BackendKind::osmesa), "osmesa");
}

TEST(Settings, ParsingInvertsToString) {
  for (Precision p : {Precision::rgba8, Precision::rgba16f, Precision::rgba32f})
    EXPECT_EQ(parse_precision(to_string(p)), p);
  for (Transfer t : {Transfer::srgb, Transfer::gamma}) EXPECT_EQ(parse_transfer(to_string(t)), t);
  for (ExrType e : {ExrType::half, ExrType::float32}) EXPECT_EQ(parse_exr_type(to_string(e)), e);
  for (BackendKind b : {BackendKind::automatic, BackendKind::egl_device, BackendKind::egl_surfaceless,
                        BackendKind::egl_pbuffer, BackendKind::osmesa}) {
    EXPECT_EQ(parse_backend(to_string(b)), b);
  }
}

TEST(Settings, ParsingRejectsOtherSpellings) {
  EXPECT_EQ(parse_precision("rgba16"), std::nullopt);
  EXPECT_EQ(parse_precision("RGBA8"), std::nullopt) << "spellings are case-sensitive";
  EXPECT_EQ(parse_transfer("sRGB"), std::nullopt);
  EXPECT_EQ(parse_exr_type("float32"), std::nullopt);
  EXPECT_EQ(parse_backend("automatic"), std::nullopt);
  EXPECT_EQ(parse_backend("egl_device"), std::nullopt);
  EXPECT_EQ(parse_backend(""), std::nullopt);
}

TEST(Settings, MergeTakesWhatTheUpperLayerSets) {
  RenderOptions scene;
  scene.msaa = 8;
  scene.gamma = 2.4;
  scene.background = glm::dvec4(1, 0, 0, 1);
  RenderOptions command_line;
  command_line.msaa = 1;
  command_line.precision = Precision::rgba8;
  scene.merge(command_line);
  EXPECT_EQ(scene.msaa, 1);
  EXPECT_EQ(scene.precision, Precision::rgba8);
  EXPECT_EQ(scene.gamma, 2.4) << "unset values of the upper layer keep the lower layer's";
  EXPECT_EQ(scene.background, glm::dvec4(1, 0, 0, 1));
  EXPECT_FALSE(scene.width.has_value());
}

TEST(Settings, ResolvingAnEmptyLayerGivesTheDefaults) {
  const RenderSettings s = resolve_settings({});
  EXPECT_EQ(s.frame.msaa, 4);
  EXPECT_EQ(s.frame.precision, Precision::rgba32f);
  EXPECT_EQ(s.output.transfer, Transfer::srgb);
  EXPECT_EQ(s.output.gamma, 2.2);
  EXPECT_EQ(s.output.bit_depth, 8);
  EXPECT_TRUE(s.output.dither);
  EXPECT_EQ(s.output.exr_type, ExrType::half);
  EXPECT_EQ(s.output.exposure, 0.0);
  EXPECT_FALSE(s.frame.transparent);
  EXPECT_EQ(s.backend.kind, BackendKind::automatic);
  EXPECT_FALSE(s.backend.device);  // unset: auto may fall back past the devices
  EXPECT_FALSE(s.frame.width || s.frame.height || s.camera.look_from || s.camera.look_at || s.camera.up ||
               s.camera.fov || s.frame.background);
  EXPECT_TRUE(s.load.set_overrides.empty());
  EXPECT_FALSE(s.load.scene_index || s.load.camera || s.load.time || s.load.allow_external);
  EXPECT_EQ(s.load.light_falloff, LightFalloff::gltf);
}

TEST(Settings, ResolvingCopiesEverySetValue) {
  RenderOptions o;
  o.width = 640;
  o.height = 480;
  o.look_from = glm::dvec3(1, 2, 3);
  o.look_at = glm::dvec3(0, 0, 0);
  o.up = glm::dvec3(0, 0, 1);
  o.fov = 30;
  o.msaa = 16;
  o.precision = Precision::rgba16f;
  o.transfer = Transfer::gamma;
  o.gamma = 1.8;
  o.bit_depth = 16;
  o.exr_type = ExrType::float32;
  o.exposure = -1.5;
  o.background = glm::dvec4(0.1, 0.2, 0.3, 0.5);
  o.transparent = true;
  o.backend = BackendKind::egl_device;
  o.device = 2;
  o.dither = false;
  o.set = std::vector<std::string>{"a=1", "b=2"};
  o.scene = 1;
  o.camera = "front";
  o.allow_external = true;
  o.light_falloff = LightFalloff::phong;
  o.time = 0.5;
  const RenderSettings s = resolve_settings(o);
  EXPECT_EQ(s.frame.width, 640);
  EXPECT_EQ(s.frame.height, 480);
  EXPECT_EQ(s.camera.look_from, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.camera.look_at, glm::dvec3(0, 0, 0));
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 0, 1));
  EXPECT_EQ(s.camera.fov, 30.0);
  EXPECT_EQ(s.frame.msaa, 16);
  EXPECT_EQ(s.frame.precision, Precision::rgba16f);
  EXPECT_EQ(s.output.transfer, Transfer::gamma);
  EXPECT_EQ(s.output.gamma, 1.8);
  EXPECT_EQ(s.output.bit_depth, 16);
  EXPECT_EQ(s.output.exr_type, ExrType::float32);
  EXPECT_EQ(s.output.exposure, -1.5);
  EXPECT_FALSE(s.output.dither);
  EXPECT_EQ(s.frame.background, glm::dvec4(0.1, 0.2, 0.3, 0.5));
  EXPECT_TRUE(s.frame.transparent);
  EXPECT_EQ(s.backend.kind, BackendKind::egl_device);
  EXPECT_EQ(s.backend.device, 2);
  EXPECT_EQ(s.load.set_overrides, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_EQ(s.load.scene_index, 1);
  EXPECT_EQ(s.load.camera, "front");
  EXPECT_TRUE(s.load.allow_external);
  EXPECT_EQ(s.load.light_falloff, LightFalloff::phong);
  EXPECT_EQ(s.load.time, 0.5);
}

// Each case: a layer with one bad value, the flag the UsageError must name.
struct BadOption {
  const char* name;
  RenderOptions options;
  const char* flag;
};

RenderOptions with(void (*set)(RenderOptions&)) {
  RenderOptions o;
  set(o);
  return o;
}

const double inf = std::numeric_limits<double>::infinity();
const double nan = std::numeric_limits<double>::quiet_NaN();

class SettingsRange : public ::testing::TestWithParam<BadOption> {};

TEST_P(SettingsRange, OutOfRangeIsAUsageErrorNamingTheFlag) {
  const BadOption& bad = GetParam();
  try {
    resolve_settings(bad.options);
    FAIL() << bad.name << " was accepted";
  } catch (const UsageError& error) {
    EXPECT_EQ(error.code(), ExitCode::usage);
    EXPECT_EQ(std::string(error.what()).rfind(bad.flag, 0), 0u) << error.what();
  }
  const auto problem = find_option_problem(bad.options);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(option_flag(problem->option), bad.flag);
}

INSTANTIATE_TEST_SUITE_P(
    Values, SettingsRange,
    ::testing::Values(
        BadOption{"width0", with([](RenderOptions& o) { o.width = 0; }), "--width"},
        BadOption{"width65537", with([](RenderOptions& o) { o.width = 65537; }), "--width"},
        BadOption{"heightNegative", with([](RenderOptions& o) { o.height = -5; }), "--height"},
        BadOption{"msaa3", with([](RenderOptions& o) { o.msaa = 3; }), "--msaa"},
        BadOption{"msaa0", with([](RenderOptions& o) { o.msaa = 0; }), "--msaa"},
        BadOption{"msaa32", with([](RenderOptions& o) { o.msaa = 32; }), "--msaa"},
        BadOption{"gamma0", with([](RenderOptions& o) { o.gamma = 0; }), "--gamma"},
        BadOption{"gammaNegative", with([](RenderOptions& o) { o.gamma = -2.2; }), "--gamma"},
        BadOption{"gammaInf", with([](RenderOptions& o) { o.gamma = inf; }), "--gamma"},
        BadOption{"gammaNan", with([](RenderOptions& o) { o.gamma = nan; }), "--gamma"},
        BadOption{"bitDepth12", with([](RenderOptions& o) { o.bit_depth = 12; }), "--bit-depth"},
        BadOption{"exposureInf", with([](RenderOptions& o) { o.exposure = inf; }), "--exposure"},
        BadOption{"backgroundNan", with([](RenderOptions& o) { o.background = glm::dvec4(0, nan, 0, 1); }),
                  "--background"},
        BadOption{"backgroundAlpha2", with([](RenderOptions& o) { o.background = glm::dvec4(0, 0, 0, 2); }),
                  "--background"},
        BadOption{"deviceNegative", with([](RenderOptions& o) { o.device = -1; }), "--device"},
        BadOption{"fov0", with([](RenderOptions& o) { o.fov = 0; }), "--fov"},
        BadOption{"fov180", with([](RenderOptions& o) { o.fov = 180; }), "--fov"},
        BadOption{"upZero", with([](RenderOptions& o) { o.up = glm::dvec3(0); }), "--up"},
        BadOption{"lookFromInf", with([](RenderOptions& o) { o.look_from = glm::dvec3(inf, 0, 0); }), "--look-from"},
        BadOption{"lookAtEqualsLookFrom", with([](RenderOptions& o) {
                    o.look_from = glm::dvec3(1, 2, 3);
                    o.look_at = glm::dvec3(1, 2, 3);
                  }),
                  "--look-at"}),
    [](const ::testing::TestParamInfo<BadOption>& case_info) { return std::string(case_info.param.name); });

TEST(Settings, BoundaryValuesAreAccepted) {
  for (int size : {1, 65536}) {
    RenderOptions o;
    o.width = size;
    o.height = size;
    EXPECT_NO_THROW(resolve_settings(o)) << size;
  }
  for (int samples : {1, 2, 4, 8, 16}) {
    RenderOptions o;
    o.msaa = samples;
    EXPECT_EQ(resolve_settings(o).frame.msaa, samples);
  }
  RenderOptions o;
  o.gamma = 1e-3;
  o.exposure = -20;
  o.fov = 179.5;
  o.background = glm::dvec4(4, 0, 0, 0);  // linear colour may exceed 1; alpha may be 0
  EXPECT_NO_THROW(resolve_settings(o));
}

TEST(Settings, OptionFlagSpellsTheLongOption) {
  EXPECT_EQ(option_flag("bit_depth"), "--bit-depth");
  EXPECT_EQ(option_flag("look_from"), "--look-from");
  EXPECT_EQ(option_flag("msaa"), "--msaa");
}

}  // namespace
}  // namespace glint
