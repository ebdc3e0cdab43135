// The JSON scene loader's --set overrides and its render block: values set by path, errors for assignments that do
// not fit, and every render option read from a scene (docs/scenes.md).
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/loaders/set_overrides.h"
#include "tests/unit/loaders/json_scene_test_support.h"

namespace glint {
namespace {

using namespace json_scene_test;

TEST(JsonSceneOverrides, SetValuesByPath) {
  const Scene scene =
      load_json_scene(scenes_dir / "crates.json",
                      {"lights[0].attenuation=0.5", "camera.position=[1,2,3]", "materials.crate.shininess=10",
                       "image.width=320", "render.msaa=8", "lights[0].intensities=[2, 2, 2]"});
  EXPECT_EQ(scene.lights[0].attenuation, 0.5);
  EXPECT_EQ(scene.camera.position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(scene.materials[0].shininess, 10.0);
  EXPECT_EQ(scene.image.width, 320);
  EXPECT_EQ(scene.render_defaults.msaa, 8) << "missing objects on the path are created";
  EXPECT_EQ(scene.lights[0].intensities, glm::dvec3(2));
}

TEST(JsonSceneOverrides, LaterAssignmentsWin) {
  const Scene scene =
      load_json_scene(scenes_dir / "crates.json", {"lights[0].attenuation=0.5", "lights[0].attenuation=0.7"});
  EXPECT_EQ(scene.lights[0].attenuation, 0.7);
}

TEST(JsonSceneOverrides, ValuesThatAreNotJsonAreStrings) {
  json doc = crates_document();
  apply_set_override(doc, "textures.crate.file=wood.png", "test.json");
  EXPECT_EQ(doc["textures"]["crate"]["file"], "wood.png");
  apply_set_override(doc, "camera.fov_y_deg=30", "test.json");
  EXPECT_EQ(doc["camera"]["fov_y_deg"], 30);
  apply_set_override(doc, "lights[0].type=\"spot\"", "test.json");
  EXPECT_EQ(doc["lights"][0]["type"], "spot");
  apply_set_override(doc, "render={\"msaa\": 1}", "test.json");
  EXPECT_EQ(doc["render"]["msaa"], 1);
  apply_set_override(doc, "image.background=", "test.json");
  EXPECT_EQ(doc["image"]["background"], "") << "an empty value is the empty string";
  apply_set_override(doc, "meshes.cube.builtin=sphere", "test.json");
  EXPECT_EQ(doc["meshes"]["cube"]["builtin"], "sphere");
}

TEST(JsonSceneOverrides, MalformedAssignmentsAreUsageErrors) {
  json doc = crates_document();
  const auto set = [&](const std::string& assignment) {
    return [&doc, assignment] { apply_set_override(doc, assignment, "scene.json"); };
  };
  expect_usage_error(set("lights[0].attenuation"), "expected PATH=VALUE");
  expect_usage_error(set("=5"), "empty path");
  expect_usage_error(set("lights[0]..attenuation=1"), "empty key");
  expect_usage_error(set(".lights=1"), "empty key");
  expect_usage_error(set("camera.=1"), "ends with '.'");
  expect_usage_error(set("lights[x].attenuation=1"), "not an array index");
  expect_usage_error(set("lights[0.attenuation=1"), "unclosed '['");
  expect_usage_error(set("lights[-1].attenuation=1"), "not an array index");
  expect_usage_error(set("[0]=1"), "must start with a key");
  expect_usage_error(set("lights[0]attenuation=1"), "expected '.' or '['");
  expect_usage_error(set("lights]=1"), "unexpected ']'");
}

TEST(JsonSceneOverrides, PathsThatDoNotFitTheDocumentAreUsageErrors) {
  json doc = crates_document();
  const auto set = [&](const std::string& assignment) {
    return [&doc, assignment] { apply_set_override(doc, assignment, "scene.json"); };
  };
  expect_usage_error(set("lights[1].attenuation=0.5"), "/lights in scene.json has 1 element, so [1] does not exist");
  expect_usage_error(set("lights.attenuation=0.5"), "not an object");
  expect_usage_error(set("glint[0]=1"), "not an array");
  expect_usage_error(set("camera.position.x=1"), "/camera/position in scene.json is an array, not an object");
  expect_usage_error(set("cameras[0].near=1"), "missing, not an array");
  EXPECT_EQ(doc, crates_document()) << "a failed assignment leaves the document as it was";
}

// A --set value that is not JSON is taken as a string, and need not be UTF-8: the error quotes it with U+FFFD for the
// bad byte (json_text) instead of throwing nlohmann::json's type_error (a json_scene_fuzzer finding, kept in
// tests/fuzz/regressions/json_scene_fuzzer/).
TEST(JsonSceneOverrides, AValueThatIsNotUtf8IsQuotedInTheError) {
  try {
    load_json_scene(scenes_dir / "crates.json", {"lights[0].attenuation=0.\xf4"
                                                 "5"});
    FAIL() << "a string attenuation was accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/lights/0/attenuation");
    EXPECT_EQ(error.message(),
              "expected a number, got the string \"0.\xef\xbf\xbd"
              "5\"");
  }
  EXPECT_EQ(json_text(json("a\xff")), "\"a\xef\xbf\xbd\"");
  EXPECT_EQ(json_text(json::object({{"k", 1}}), 2), "{\n  \"k\": 1\n}");
}

TEST(JsonSceneOverrides, TyposInOverridesAreCaughtByTheStrictParser) {
  try {
    load_json_scene(scenes_dir / "crates.json", {"lights[0].atenuation=0.5"});
    FAIL() << "a misspelt key was accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/lights/0/atenuation");
    EXPECT_NE(error.message().find("did you mean \"attenuation\"?"), std::string::npos) << error.what();
    EXPECT_EQ(error.hint(), "the value comes from --set lights[0].atenuation=0.5");
  }
  try {
    load_json_scene(scenes_dir / "crates.json", {"materials.crate.shininess=shiny"});
    FAIL() << "a string shininess was accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/materials/crate/shininess");
    EXPECT_NE(error.message().find("expected a number, got the string \"shiny\""), std::string::npos);
    EXPECT_NE(error.hint().find("--set"), std::string::npos);
  }
  try {
    load_json_scene(scenes_dir / "crates.json", {"materials.crate.shininess=-3"});
    FAIL() << "a negative shininess was accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/materials/crate/shininess");
    EXPECT_NE(error.hint().find("--set materials.crate.shininess=-3"), std::string::npos);
  }
  try {
    load_json_scene(scenes_dir / "crates.json", {"lights[0].attenuation=0.5", "materials.crate.shininess=-3"});
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(error.hint().find("shininess"), std::string::npos) << "the hint names the override that wrote the value";
  }
}

// --- the render block ------------------------------------------------------------------------------------

TEST(JsonSceneRender, EveryOptionIsRead) {
  json doc = crates_document();
  doc["render"] = json::parse(R"({
    "width": 320, "height": 240, "look_from": [1, 2, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 30,
    "msaa": 16, "precision": "rgba16f", "transfer": "gamma", "gamma": 2.4, "bit_depth": 16, "exr_type": "float",
    "exposure": -1, "background": [0.5, 0.5, 0.5], "transparent": true, "backend": "egl-device", "device": 1
  })");
  const RenderOptions r = load_doc(doc).render_defaults;
  EXPECT_EQ(r.width, 320);
  EXPECT_EQ(r.height, 240);
  EXPECT_EQ(r.look_from, glm::dvec3(1, 2, 3));
  EXPECT_EQ(r.look_at, glm::dvec3(0));
  EXPECT_EQ(r.up, glm::dvec3(0, 0, 1));
  EXPECT_EQ(r.fov, 30.0);
  EXPECT_EQ(r.msaa, 16);
  EXPECT_EQ(r.precision, Precision::rgba16f);
  EXPECT_EQ(r.transfer, Transfer::gamma);
  EXPECT_EQ(r.gamma, 2.4);
  EXPECT_EQ(r.bit_depth, 16);
  EXPECT_EQ(r.exr_type, ExrType::float32);
  EXPECT_EQ(r.exposure, -1.0);
  EXPECT_EQ(r.background, glm::dvec4(0.5, 0.5, 0.5, 1));
  EXPECT_EQ(r.transparent, true);
  EXPECT_EQ(r.backend, BackendKind::egl_device);
  EXPECT_EQ(r.device, 1);
}

// dither is on|off on the command line: a render block may say it the same way, or as a boolean.
TEST(JsonSceneRender, DitherTakesOnAndOffAsWellAsABoolean) {
  EXPECT_EQ(parse_render_block(json::parse(R"({"dither": "off"})"), "s.json", "/render").dither, false);
  EXPECT_EQ(parse_render_block(json::parse(R"({"dither": "on"})"), "s.json", "/render").dither, true);
  EXPECT_EQ(parse_render_block(json::parse(R"({"dither": false})"), "s.json", "/render").dither, false);
  expect_crates_rejected(
      [](json& d) {
        d["render"] = {{"dither", "maybe"}};
      },
      "/render/dither", "expected true, false, \"on\" or \"off\"");
  // Flags stay booleans: transparent is a flag on the command line, with no on/off.
  expect_crates_rejected(
      [](json& d) {
        d["render"] = {{"transparent", "on"}};
      },
      "/render/transparent", "expected true or false");
}

TEST(JsonSceneRender, UnsetOptionsStayUnset) {
  const RenderOptions r = parse_render_block(json::parse(R"({"msaa": 1})"), "job.json", "/jobs/3/render");
  EXPECT_EQ(r.msaa, 1);
  EXPECT_FALSE(r.width || r.precision || r.background || r.transparent || r.backend);
}

TEST(JsonSceneRender, Errors) {
  expect_crates_rejected([](json& d) { d["render"] = {{"msa", 4}}; }, "/render/msa", "did you mean \"msaa\"?");
  expect_crates_rejected([](json& d) { d["render"] = {{"sharpness", 2}}; }, "/render/sharpness", "unknown key");
  expect_crates_rejected([](json& d) { d["render"] = {{"msaa", 3}}; }, "/render/msaa", "must be one of 1, 2, 4, 8, 16");
  expect_crates_rejected(
      [](json& d) {
        d["render"] = {{"precision", "rgba9"}};
      },
      "/render/precision", "did you mean \"rgba8\"?");
  expect_crates_rejected(
      [](json& d) {
        d["render"] = {{"backend", "vulkan"}};
      },
      "/render/backend", "expected one of: auto, egl-device, egl-surfaceless, egl-pbuffer, osmesa");
  expect_crates_rejected(
      [](json& d) {
        d["render"] = {{"transparent", "yes"}};
      },
      "/render/transparent", "expected true or false");
  expect_crates_rejected([](json& d) { d["render"] = {{"gamma", 0}}; }, "/render/gamma", "greater than 0");
  expect_crates_rejected([](json& d) { d["render"] = {{"bit_depth", 12}}; }, "/render/bit_depth", "8 or 16");
  expect_crates_rejected([](json& d) { d["render"] = {{"background", {1, 2}}}; }, "/render/background", "3 to 4");
  expect_crates_rejected([](json& d) { d["render"] = {{"width", 0}}; }, "/render/width", "between 1 and 65536");
  expect_crates_rejected([](json& d) { d["render"] = {{"device", -1}}; }, "/render/device", ">= 0");
  expect_crates_rejected([](json& d) { d["render"] = 4; }, "/render", "expected an object");
  // A batch job's block reports its own pointer.
  try {
    (void)parse_render_block(json::parse(R"({"exr_type": "double"})"), "jobs.json", "/jobs/3/render");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "jobs.json");
    EXPECT_EQ(error.path(), "/jobs/3/render/exr_type");
  }
}

}  // namespace
}  // namespace glint
