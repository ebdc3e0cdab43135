// The JSON scene loader: values of the tutorial scene (docs/dev/shading.md, "The default scene"), defaults, every class
// of error with its pointer and message (--set overrides and the render block: json_scene_set_test.cpp).
#include "renderer/loaders/json_scene.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <thread>

#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"
#include "renderer/base/strict_json.h"
#include "renderer/loaders/set_overrides.h"
#include "tests/unit/loaders/json_scene_test_support.h"

namespace glint::embedded {
extern const std::string_view crates_json;
}

namespace glint {
namespace {

using namespace json_scene_test;

TEST(JsonScene, AGltfMeshPlacesEveryPartOfTheFileUnderTheInstanceTransform) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "glint-json-gltf-test";
  write_two_node_gltf(folder);
  json doc = crates_document();
  doc["meshes"]["model"] = {{"gltf", "two.gltf"}};
  doc["instances"] =
      json::array({{{"mesh", "model"}, {"translate", {0, 0, -3}}}, {{"mesh", "model"}, {"material", "crate"}}});
  const Scene scene = load_json_scene_text(doc.dump(), "scene.json", folder);
  std::filesystem::remove_all(folder);
  ASSERT_EQ(scene.instances.size(), 4u);  // two instances x two glTF nodes
  EXPECT_EQ(glm::dvec3(scene.instances[0].world[3]), glm::dvec3(2, 0, -3));
  EXPECT_EQ(glm::dvec3(scene.instances[1].world[3]), glm::dvec3(2, 1, -3));
  EXPECT_EQ(scene.instances[0].mesh, scene.instances[1].mesh) << "the shared glTF mesh is built once";
  const Material& own = scene.materials.at(scene.instances[0].material);
  EXPECT_EQ(own.name, "red");
  EXPECT_EQ(own.color, glm::dvec3(1, 0, 0));
  EXPECT_EQ(scene.materials.at(scene.instances[2].material).name, "crate") << "\"material\" replaces the glTF's";
}

TEST(JsonScene, ASpotWithAnInnerAngleGetsTheSmoothFalloff) {
  json doc = json::parse(read_file(scenes_dir / "three_lights.json"));
  doc["lights"][2]["inner_cone_angle_deg"] = 12.5;
  const Scene scene = load_json_scene_text(doc.dump(), "smooth.json", scenes_dir);
  ASSERT_TRUE(scene.lights[2].inner_cone_angle_deg);
  EXPECT_EQ(*scene.lights[2].inner_cone_angle_deg, 12.5);
}

TEST(JsonScene, AMissingGltfMeshFileNamesThatFile) {
  json doc = crates_document();
  doc["meshes"]["model"] = {{"gltf", "missing.glb"}};
  try {
    load_json_scene_text(doc.dump(), "scene.json", std::filesystem::temp_directory_path());
    ADD_FAILURE() << "accepted a missing glTF file";
  } catch (const InputError& error) {
    EXPECT_NE(error.file().find("missing.glb"), std::string::npos) << error.what();
  }
}

TEST(JsonSceneErrors, AnInstanceOfABuiltinMeshStillNeedsAMaterial) {
  expect_crates_rejected([](json& d) { d["instances"][0].erase("material"); }, "/instances/0",
                         "missing required key \"material\"");
}

// The instances are read as they are parsed (docs/robustness.md, "Bad and hostile files"): names resolve whatever the
// sections' order in the file, the scene is the one --set (which reads the whole document) would load, and a problem in
// an instance is reported in the section's turn, after an earlier section's, and after an earlier instance's unknown
// name.
TEST(JsonScene, StreamedInstancesLoadWhatTheWholeDocumentWould) {
  const std::string instances_first = R"({"glint": 1, "instances": [
      {"mesh": "cube", "material": "red", "translate": [1, 2, 3]},
      {"mesh": "cube", "material": "red", "matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 4, 5, 6, 1]},
      {"mesh": "ball", "material": "blue", "rotate": {"axis": [0, 1, 0], "deg": 30}, "scale": [1, 2, 3]}],
    "camera": {"position": [0, 0, 5]},
    "materials": {"red": {"color": [1, 0, 0]}, "blue": {"color": [0, 0, 1]}},
    "meshes": {"cube": {"builtin": "cube"}, "ball": {"builtin": "sphere"}}})";
  const Scene streamed = load_text(instances_first);
  // An assignment into the instances reads them from the whole document, as every other section is read.
  const Scene whole = load_text(instances_first, {"instances[0].translate=[1, 2, 3]"});
  ASSERT_EQ(streamed.instances.size(), 3u);
  ASSERT_EQ(whole.instances.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(streamed.instances[i].source_path, "/instances/" + std::to_string(i));
    EXPECT_EQ(streamed.instances[i].source_path, whole.instances[i].source_path);
    EXPECT_EQ(streamed.instances[i].mesh, whole.instances[i].mesh);
    EXPECT_EQ(streamed.instances[i].material, whole.instances[i].material);
    EXPECT_EQ(streamed.instances[i].world, whole.instances[i].world);
  }
  EXPECT_EQ(streamed.meshes.at(streamed.instances[2].mesh).name, "ball");
  EXPECT_EQ(streamed.materials.at(streamed.instances[2].material).name, "blue");
  EXPECT_EQ(glm::dvec3(streamed.instances[0].world[3]), glm::dvec3(1, 2, 3));
  EXPECT_EQ(glm::dvec3(streamed.instances[1].world[3]), glm::dvec3(4, 5, 6));
  EXPECT_EQ(streamed.instances[1].world[0][0], 2.0);
  EXPECT_EQ(streamed.instances[2].world[1][1] * streamed.instances[2].world[1][1], 4.0)
      << "scaled 2 in y, turned about y";

  json doc = json::parse(instances_first);
  doc["instances"][2]["translate"] = {0, "x", 0};
  doc["lights"] = {{{"type", "point"}, {"positon", {0, 0, 0}}}};
  expect_input_error([&] { load_doc(doc); }, "/lights/0/positon", "unknown key");
  doc.erase("lights");
  expect_input_error([&] { load_doc(doc); }, "/instances/2/translate/1", "expected a number");
  doc["instances"][1]["material"] = "green";
  expect_input_error([&] { load_doc(doc); }, "/instances/1/material", "no material named \"green\"");
  doc["instances"][0].erase("material");
  expect_input_error([&] { load_doc(doc); }, "/instances/0", "missing required key \"material\"");
  // The same problems, read from the whole document, in the same order.
  expect_input_error([&] { load_doc(doc, {"instances[2].mesh=cube"}); }, "/instances/0",
                     "missing required key \"material\"");
}

// --max-vertices bounds a scene's instances too, checked on the array before any instance is built.
TEST(JsonSceneErrors, InstancesBeyondTheVertexBudgetAreRefused) {
  const std::string text = crates_document().dump();
  EXPECT_EQ(load_json_scene_text(text, "test.json", "/scenes/here", {}, false, {}, disk_files(), 5).instances.size(),
            5u);
  try {
    load_json_scene_text(text, "test.json", "/scenes/here", {}, false, {}, disk_files(), 4);
    ADD_FAILURE() << "over the budget";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/instances");
    EXPECT_EQ(error.message(), "5 instances, more than the budget of 4 (--max-vertices)");
  }
}

// --- the tutorial scene --------------------------------------------------------------------------------

// Issue 29: a JSON texture says how it is sampled, in glTF's vocabulary (docs/scenes.md, "textures").
TEST(JsonScene, TexturesTakeGltfsSamplerVocabulary) {
  json doc = crates_document();
  doc["textures"]["crate"].erase("wrap_s");  // crates.json clamps, as the tutorial does
  doc["textures"]["crate"].erase("wrap_t");
  const Sampler defaults = load_text(doc.dump()).textures.at(0).sampler;
  EXPECT_EQ(defaults, Sampler{}) << "unset: trilinear and repeating, as glTF's default sampler";
  doc["textures"]["crate"]["wrap_s"] = "clamp";
  doc["textures"]["crate"]["wrap_t"] = "mirror";
  doc["textures"]["crate"]["min_filter"] = "linear_mipmap_nearest";
  doc["textures"]["crate"]["mag_filter"] = "nearest";
  const Sampler sampler = load_text(doc.dump()).textures.at(0).sampler;
  EXPECT_EQ(sampler.wrap_s, Wrap::clamp_to_edge);
  EXPECT_EQ(sampler.wrap_t, Wrap::mirrored_repeat);
  EXPECT_EQ(sampler.min, Filter::linear);
  EXPECT_TRUE(sampler.mipmaps);
  EXPECT_EQ(sampler.mip_filter, Filter::nearest);
  EXPECT_EQ(sampler.mag, Filter::nearest);
  doc["textures"]["crate"]["min_filter"] = "nearest";
  const Sampler unmipmapped = load_text(doc.dump()).textures.at(0).sampler;
  EXPECT_EQ(unmipmapped.min, Filter::nearest);
  EXPECT_FALSE(unmipmapped.mipmaps);
  doc["textures"]["crate"]["wrap_s"] = "clamp_to_edge";
  try {
    load_text(doc.dump());
    FAIL() << "an unknown wrap mode was accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/textures/crate/wrap_s");
    EXPECT_NE(std::string(error.what()).find("did you mean \"clamp\""), std::string::npos) << error.what();
  }
}

TEST(JsonScene, CratesSceneHasTheTutorialsValues) {
  const std::filesystem::path file = scenes_dir / "crates.json";
  const Scene scene = load_json_scene(file);
  EXPECT_EQ(scene.file, file.string());
  EXPECT_EQ(scene.image.width, 800);
  EXPECT_EQ(scene.image.height, 600);
  EXPECT_EQ(scene.image.background, glm::dvec4(0, 0, 0, 1));

  EXPECT_EQ(scene.camera.position, glm::dvec3(-4, 0, 17));
  EXPECT_EQ(scene.camera.yaw_deg, 0.0);
  EXPECT_EQ(scene.camera.pitch_deg, 0.0);
  EXPECT_FALSE(scene.camera.look_at.has_value());
  EXPECT_EQ(scene.camera.projection, Projection::perspective);
  EXPECT_EQ(scene.camera.fov_y_deg, 50.0);
  EXPECT_EQ(scene.camera.near_plane, 0.5);
  EXPECT_EQ(scene.camera.far_plane, 100.0);

  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_EQ(scene.textures[0].name, "crate");
  EXPECT_EQ(scene.textures[0].source_path, "/textures/crate");
  EXPECT_TRUE(scene.textures[0].builtin_crate);
  // The tutorial's Texture clamps to the edge (GL_CLAMP_TO_EDGE on both axes).
  EXPECT_EQ(scene.textures[0].sampler.wrap_s, Wrap::clamp_to_edge);
  EXPECT_EQ(scene.textures[0].sampler.wrap_t, Wrap::clamp_to_edge);

  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& crate = scene.materials[0];
  EXPECT_EQ(crate.name, "crate");
  EXPECT_EQ(crate.source_path, "/materials/crate");
  EXPECT_EQ(crate.texture, std::optional<std::size_t>(0));
  EXPECT_EQ(crate.color, glm::dvec3(1));
  EXPECT_EQ(crate.shininess, 80.0);
  EXPECT_EQ(crate.specular_color, glm::dvec3(1));
  EXPECT_EQ(crate.emissive, glm::dvec3(0));

  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].name, "cube");
  EXPECT_EQ(scene.meshes[0].source_path, "/meshes/cube");
  EXPECT_EQ(scene.meshes[0].vertices.size(), 24u);
  EXPECT_EQ(scene.meshes[0].indices.size(), 36u);

  ASSERT_EQ(scene.lights.size(), 1u);
  const Light& light = scene.lights[0];
  EXPECT_EQ(light.type, LightType::point);
  EXPECT_EQ(light.source_path, "/lights/0");
  EXPECT_EQ(light.position, glm::dvec3(-4, 0, 4));
  EXPECT_EQ(light.intensities, glm::dvec3(1));
  EXPECT_EQ(light.attenuation, 0.2);
  EXPECT_EQ(light.ambient_coefficient, 0.005);

  ASSERT_EQ(scene.instances.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(scene.instances[i].source_path, "/instances/" + std::to_string(i));
    EXPECT_EQ(scene.instances[i].mesh, 0u);
    EXPECT_EQ(scene.instances[i].material, 0u);
  }
  EXPECT_EQ(scene.instances[0].world, glm::dmat4(1.0));
  // translate(0,-4,0) * scale(1,2,1): the columns are the scaled axes, then the translation.
  const glm::dmat4 expected{{1, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 1, 0}, {0, -4, 0, 1}};
  EXPECT_EQ(scene.instances[1].world, expected);
  EXPECT_EQ(scene.instances[4].world[0][0], 2.0);
  EXPECT_EQ(scene.instances[4].world[2][2], 0.8);
  EXPECT_EQ(scene.instances[4].world[3], glm::dvec4(-6, 0, 0, 1));

  EXPECT_FALSE(scene.render_defaults.msaa.has_value()) << "crates.json has no render block";
}

TEST(JsonScene, BuiltinSceneIsCratesJson) {
  EXPECT_EQ(embedded::crates_json, read_file(scenes_dir / "crates.json")) << "the embedded copy is the file";
  const Scene builtin = builtin_crates_scene();
  const Scene file = load_json_scene(scenes_dir / "crates.json");
  EXPECT_EQ(builtin.file, "builtin:crates");
  EXPECT_EQ(builtin.camera.position, file.camera.position);
  EXPECT_EQ(builtin.materials[0].shininess, file.materials[0].shininess);
  ASSERT_EQ(builtin.instances.size(), file.instances.size());
  for (std::size_t i = 0; i < builtin.instances.size(); ++i) {
    EXPECT_EQ(builtin.instances[i].world, file.instances[i].world);
  }
  EXPECT_EQ(builtin.lights[0].attenuation, file.lights[0].attenuation);
}

TEST(JsonScene, BuiltinSceneTakesOverrides) {
  const Scene scene = builtin_crates_scene({"lights[0].attenuation=0.5"});
  EXPECT_EQ(scene.lights[0].attenuation, 0.5);
  expect_usage_error([] { builtin_crates_scene({"lights[1].attenuation=0.5"}); }, "builtin:crates");
}

TEST(JsonScene, EveryShippedSceneLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scenes_dir)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "schema.json") continue;
    EXPECT_NO_THROW(load_json_scene(entry.path())) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
}

TEST(JsonScene, OrthographicSceneValues) {
  const Scene scene = load_json_scene(scenes_dir / "orthographic.json");
  EXPECT_EQ(scene.camera.projection, Projection::orthographic);
  EXPECT_EQ(scene.camera.ortho_height, 6.0);
  EXPECT_EQ(scene.camera.look_at, glm::dvec3(0));
  // Names are sorted: "blue" before "crate".
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[0].name, "blue");
  EXPECT_EQ(scene.materials[1].name, "crate");
  EXPECT_EQ(scene.instances[1].material, 0u);
  // The matrix is column-major: its 13th..15th numbers are the translation.
  EXPECT_EQ(scene.instances[1].world[3], glm::dvec4(2.5, -0.5, 0, 1));
  EXPECT_EQ(scene.instances[1].world[0][0], 0.5);
}

TEST(JsonScene, ThreeLightsSceneValues) {
  const Scene scene = load_json_scene(scenes_dir / "three_lights.json");
  ASSERT_EQ(scene.lights.size(), 3u);
  EXPECT_EQ(scene.lights[0].type, LightType::point);
  EXPECT_EQ(scene.lights[1].type, LightType::directional);
  EXPECT_EQ(scene.lights[1].direction, glm::dvec3(-0.3, -1, -0.5));
  EXPECT_EQ(scene.lights[1].attenuation, 0.0);
  EXPECT_EQ(scene.lights[2].type, LightType::spot);
  EXPECT_EQ(scene.lights[2].direction, glm::dvec3(0.6, -1, -0.2));
  EXPECT_EQ(scene.lights[2].cone_angle_deg, 20.0);
  EXPECT_FALSE(scene.lights[2].inner_cone_angle_deg) << "a JSON spot without an inner angle keeps the hard edge";
  // The floor plane is rotated -90 degrees about x: its normal +z becomes +y.
  const glm::dmat4& floor = scene.instances[0].world;
  const glm::dvec3 normal = glm::dvec3(floor * glm::dvec4(0, 0, 1, 0));
  EXPECT_NEAR(normal.x, 0, 1e-12);
  EXPECT_NEAR(normal.y, 1, 1e-12);
  EXPECT_NEAR(normal.z, 0, 1e-12);
  const std::size_t ball = scene.instances[1].mesh;
  EXPECT_EQ(scene.meshes[ball].name, "ball");
  EXPECT_EQ(scene.meshes[ball].vertices.size(), static_cast<std::size_t>(2 * 48 + 23 * 49));
}

// --- defaults, order, paths ----------------------------------------------------------------------------

TEST(JsonScene, DefaultsOfTheFormat) {
  json doc = minimal_document();
  doc["materials"]["plain"] = json::object();
  doc["meshes"]["ball"] = {{"builtin", "sphere"}};
  doc["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}}});
  doc["instances"] = json::array({{{"mesh", "ball"}, {"material", "plain"}}});
  const Scene scene = load_doc(doc);
  EXPECT_EQ(scene.image.width, 800);
  EXPECT_EQ(scene.image.height, 600);
  EXPECT_EQ(scene.image.background, glm::dvec4(0, 0, 0, 1));
  EXPECT_EQ(scene.camera.fov_y_deg, 50.0);
  EXPECT_EQ(scene.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(scene.camera.near_plane, 0.5);
  EXPECT_EQ(scene.camera.far_plane, 100.0);
  const Material& plain = scene.materials[0];
  EXPECT_FALSE(plain.texture.has_value());
  EXPECT_EQ(plain.color, glm::dvec3(1));
  EXPECT_EQ(plain.shininess, 0.0);
  EXPECT_EQ(plain.specular_color, glm::dvec3(0));
  EXPECT_EQ(plain.emissive, glm::dvec3(0));
  EXPECT_EQ(scene.meshes[0].vertices.size(), static_cast<std::size_t>(2 * 64 + 31 * 65)) << "64 segments by default";
  EXPECT_EQ(scene.lights[0].intensities, glm::dvec3(1));
  EXPECT_EQ(scene.lights[0].attenuation, 0.0);
  EXPECT_EQ(scene.lights[0].ambient_coefficient, 0.0);
  EXPECT_EQ(scene.instances[0].world, glm::dmat4(1.0));
}

TEST(JsonScene, BackgroundAlphaDefaultsToOne) {
  json doc = minimal_document();
  doc["image"]["background"] = {0.25, 0.5, 0.75};
  EXPECT_EQ(load_doc(doc).image.background, glm::dvec4(0.25, 0.5, 0.75, 1));
}

TEST(JsonScene, NamedElementsAreSortedByName) {
  json doc = minimal_document();
  doc["meshes"] = {{"zeta", {{"builtin", "plane"}}}, {"alpha", {{"builtin", "cube"}}}, {"Mid", {{"builtin", "cube"}}}};
  doc["materials"] = {{"b", json::object()}, {"a", json::object()}};
  doc["instances"] = json::array({{{"mesh", "zeta"}, {"material", "b"}}});
  const Scene scene = load_doc(doc);
  ASSERT_EQ(scene.meshes.size(), 3u);
  EXPECT_EQ(scene.meshes[0].name, "Mid");  // byte order: upper case first
  EXPECT_EQ(scene.meshes[1].name, "alpha");
  EXPECT_EQ(scene.meshes[2].name, "zeta");
  EXPECT_EQ(scene.materials[0].name, "a");
  EXPECT_EQ(scene.instances[0].mesh, 2u);
  EXPECT_EQ(scene.instances[0].material, 1u);
}

TEST(JsonScene, TexturePathsAreRelativeToTheSceneFolder) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("glint-texture-path-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder / "images");
  std::ofstream(folder / "images" / "wood.png") << "not decoded at load";
  json doc = minimal_document();
  doc["textures"]["wood"] = {{"file", "images/wood.png"}};
  const Scene scene = load_json_scene_text(doc.dump(), "test.json", folder, {});
  EXPECT_FALSE(scene.textures[0].builtin_crate);
  EXPECT_EQ(scene.textures[0].file, folder / "images" / "wood.png");
  // A texture file that does not exist is refused at load, with the system's reason.
  std::filesystem::remove_all(folder);
  expect_input_error([&] { load_json_scene_text(doc.dump(), "test.json", folder, {}); }, "/textures/wood/file",
                     "No such file or directory");
}

TEST(JsonScene, PointerTokensAreEscaped) {
  json doc = minimal_document();
  doc["materials"]["a/b~c"] = {{"shininess", -1}};
  expect_input_error([&] { load_doc(doc); }, "/materials/a~1b~0c/shininess", ">= 0");
}

// --- errors ----------------------------------------------------------------------------------------------

TEST(JsonSceneErrors, UnknownKeysAreRejectedWithASuggestion) {
  expect_crates_rejected([](json& d) { d["lights"][0]["atenuation"] = 0.5; }, "/lights/0/atenuation",
                         "unknown key (did you mean \"attenuation\"?)");
  expect_crates_rejected([](json& d) { d["camra"] = json::object(); }, "/camra", "did you mean \"camera\"?");
  expect_crates_rejected([](json& d) { d["materials"]["crate"]["shinyness"] = 1; }, "/materials/crate/shinyness",
                         "did you mean \"shininess\"?");
  expect_crates_rejected([](json& d) { d["instances"][3]["colour"] = 1; }, "/instances/3/colour", "unknown key");
  expect_crates_rejected([](json& d) { d["image"]["xyzzy"] = 1; }, "/image/xyzzy", "image takes: width, height");
  expect_crates_rejected([](json& d) { d["textures"]["crate"]["wrap"] = "repeat"; }, "/textures/crate/wrap",
                         "unknown key");
  expect_crates_rejected(
      [](json& d) {
        d["instances"][0]["rotate"] = {{"axis", {0, 1, 0}}, {"degrees", 5}};
      },
      "/instances/0/rotate/degrees", "did you mean \"deg\"?");
}

TEST(JsonSceneErrors, KeysOfAnotherLightTypeAreNamedAsSuch) {
  expect_crates_rejected(
      [](json& d) {
        d["lights"][0] = {{"type", "directional"}, {"direction", {0, -1, 0}}, {"attenuation", 0.1}};
      },
      "/lights/0/attenuation", "a directional light has no \"attenuation\"");
  expect_crates_rejected([](json& d) { d["lights"][0]["cone_angle_deg"] = 10; }, "/lights/0/cone_angle_deg",
                         "a point light has no");
}

TEST(JsonSceneErrors, WrongTypes) {
  expect_crates_rejected([](json& d) { d["materials"]["crate"]["shininess"] = "80"; }, "/materials/crate/shininess",
                         "expected a number, got the string \"80\"");
  expect_crates_rejected(
      [](json& d) {
        d["camera"]["position"] = {1, 2};
      },
      "/camera/position", "expected 3 numbers, got 2");
  expect_crates_rejected([](json& d) { d["camera"]["position"][1] = true; }, "/camera/position/1",
                         "expected a number, got true");
  expect_crates_rejected([](json& d) { d["image"]["width"] = 800.5; }, "/image/width", "expected an integer");
  expect_crates_rejected([](json& d) { d["lights"] = json::object(); }, "/lights", "expected an array of lights");
  expect_crates_rejected([](json& d) { d["meshes"]["cube"] = "cube"; }, "/meshes/cube", "expected an object");
  expect_crates_rejected([](json& d) { d["instances"][0]["mesh"] = 0; }, "/instances/0/mesh", "expected a string");
  expect_crates_rejected([](json& d) { d["lights"][0]["type"] = "area"; }, "/lights/0/type",
                         "expected one of: point, directional, spot");
  expect_crates_rejected([](json& d) { d["meshes"]["cube"]["builtin"] = "cub"; }, "/meshes/cube/builtin",
                         "did you mean \"cube\"?");
  expect_crates_rejected([](json& d) { d["image"]["background"] = {0, 0}; }, "/image/background", "3 to 4 numbers");
  expect_input_error([] { load_text("[1, 2]"); }, "", "expected an object");
  // An integral float is an integer, as in JSON Schema.
  json doc = crates_document();
  doc["image"]["width"] = 320.0;
  EXPECT_EQ(load_doc(doc).image.width, 320);
}

TEST(JsonSceneErrors, NegativeValues) {
  expect_crates_rejected([](json& d) { d["materials"]["crate"]["shininess"] = -1; }, "/materials/crate/shininess",
                         "must be >= 0, got -1");
  expect_crates_rejected([](json& d) { d["lights"][0]["attenuation"] = -0.2; }, "/lights/0/attenuation",
                         "must be >= 0");
  expect_crates_rejected([](json& d) { d["lights"][0]["intensities"] = {1, -1, 1}; }, "/lights/0/intensities", ">= 0");
  expect_crates_rejected([](json& d) { d["lights"][0]["ambient_coefficient"] = -0.005; },
                         "/lights/0/ambient_coefficient", ">= 0");
  expect_crates_rejected(
      [](json& d) {
        d["materials"]["crate"]["specular_color"] = {1, 1, -1};
      },
      "/materials/crate/specular_color", ">= 0");
}

TEST(JsonSceneErrors, MissingReferences) {
  expect_crates_rejected([](json& d) { d["instances"][2]["mesh"] = "cub"; }, "/instances/2/mesh",
                         "no mesh named \"cub\" (did you mean \"cube\"?)");
  expect_crates_rejected([](json& d) { d["instances"][4]["material"] = "wood"; }, "/instances/4/material",
                         "no material named \"wood\"");
  expect_crates_rejected([](json& d) { d["materials"]["crate"]["texture"] = "crates"; }, "/materials/crate/texture",
                         "no texture named \"crates\"");
  expect_crates_rejected([](json& d) { d.erase("textures"); }, "/materials/crate/texture",
                         "the scene has no \"textures\"");
  expect_crates_rejected([](json& d) { d["instances"][0].erase("material"); }, "/instances/0",
                         "missing required key \"material\"");
}

TEST(JsonSceneErrors, OverflowingNumbersNameTheirPlace) {
  std::string text = read_file(scenes_dir / "crates.json");
  const std::string shininess = "\"shininess\": 80";
  text.replace(text.find(shininess), shininess.size(), "\"shininess\": 1e999");
  expect_input_error([&] { load_text(text); }, "/materials/crate/shininess", "number 1e999 is out of range (line 8");
  expect_input_error([] { load_text(R"({"glint": 1, "camera": {"position": [0, -1e400, 0]}})"); }, "/camera/position/1",
                     "out of range");
  expect_input_error([] { load_text(R"({"glint": 1, "lights": [{}, {"position": [1e309]}]})"); },
                     "/lights/1/position/0", "out of range");
}

TEST(JsonSceneErrors, NonFiniteNumbersInADocumentAreRejected) {
  // JSON text has no literal for them, but a document built in code (a batch manifest) can hold them.
  const json block = {{"gamma", std::numeric_limits<double>::infinity()}};
  expect_input_error([&] { (void)parse_render_block(block, "test.json", "/render"); }, "/render/gamma", "finite");
  const json look = {{"look_from", {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}}};
  expect_input_error([&] { (void)parse_render_block(look, "test.json", "/render"); }, "/render/look_from/1", "finite");
}

TEST(JsonSceneErrors, CameraOrientationIsEitherAnglesOrLookAt) {
  expect_crates_rejected(
      [](json& d) {
        d["camera"]["look_at"] = {0, 0, 0};
      },
      "/camera/yaw_deg", "yaw_deg and look_at exclude each other");
  expect_crates_rejected(
      [](json& d) {
        d["camera"].erase("yaw_deg");
        d["camera"]["look_at"] = {0, 0, 0};
      },
      "/camera/pitch_deg", "exclude each other");
  expect_crates_rejected([](json& d) { d["camera"]["up"] = {0, 1, 0}; }, "/camera/up", "only with look_at");
  expect_crates_rejected([](json& d) { d["camera"]["height"] = 5; }, "/camera/height", "orthographic");
  expect_crates_rejected([](json& d) { d["camera"]["projection"] = "orthographic"; }, "/camera/fov_y_deg",
                         "no fov_y_deg");
  expect_crates_rejected([](json& d) { d["camera"]["projection"] = "fisheye"; }, "/camera/projection",
                         "unknown value \"fisheye\"");
  expect_crates_rejected([](json& d) { d["camera"].erase("position"); }, "/camera",
                         "missing required key \"position\"");
  // The validator's checks surface with the same pointers.
  expect_crates_rejected(
      [](json& d) {
        d["camera"] = {{"position", {1, 2, 3}}, {"look_at", {1, 2, 3}}};
      },
      "/camera/look_at", "must differ from position");
  expect_crates_rejected(
      [](json& d) {
        d["camera"] = {{"position", {0, 5, 0}}, {"look_at", {0, 0, 0}}};
      },
      "/camera/up", "parallel");
  expect_crates_rejected([](json& d) { d["camera"]["near"] = 0; }, "/camera/near", "> 0");
  expect_crates_rejected([](json& d) { d["camera"]["far"] = 0.1; }, "/camera/far", "greater than near");
  expect_crates_rejected([](json& d) { d["camera"]["fov_y_deg"] = 180; }, "/camera/fov_y_deg", "less than 180");
  expect_crates_rejected([](json& d) { d.erase("camera"); }, "", "missing required key \"camera\"");
}

TEST(JsonSceneErrors, SyntaxErrorsGiveLineAndColumn) {
  expect_input_error([] { load_text("{\n  \"glint\": 1,\n  \"camera\": }\n"); }, "",
                     "invalid JSON at line 3, column 13");
  expect_input_error([] { load_text("{\n  \"glint\": 1,\n"); }, "", "line 3");
  expect_input_error([] { load_text(""); }, "", "invalid JSON at line 1");
  expect_input_error([] { load_text("{\"glint\": 1} trailing"); }, "", "invalid JSON");
  expect_input_error([] { load_text("{\"glint\": 1, // comment\n}"); }, "", "invalid JSON at line 1");
}

TEST(JsonSceneErrors, DuplicateKeysAreRejected) {
  expect_input_error([] { load_text(R"({"glint": 1, "camera": {"position": [0, 0, 1], "position": [0, 0, 2]}})"); },
                     "/camera/position", "duplicate key");
  expect_input_error([] { load_text(R"({"glint": 1, "lights": [{"type": "point", "type": "spot"}]})"); },
                     "/lights/0/type", "duplicate key");
}

TEST(JsonSceneErrors, FormatVersion) {
  expect_crates_rejected([](json& d) { d.erase("glint"); }, "", "missing required key \"glint\"");
  expect_crates_rejected([](json& d) { d["glint"] = 2; }, "/glint", "unsupported format version 2");
  expect_crates_rejected([](json& d) { d["glint"] = "1"; }, "/glint", "expected the format version 1");
}

TEST(JsonSceneErrors, Meshes) {
  expect_crates_rejected(
      [](json& d) {
        d["meshes"]["cube"] = {{"gltf", "model.glb"}, {"segments", 3}};
      },
      "/meshes/cube/segments", "a glTF mesh takes: gltf");
  expect_crates_rejected([](json& d) { d["meshes"]["cube"]["segments"] = 8; }, "/meshes/cube/segments",
                         "only to the built-in sphere");
  expect_crates_rejected(
      [](json& d) {
        d["meshes"]["cube"] = {{"builtin", "sphere"}, {"segments", 2}};
      },
      "/meshes/cube/segments", "between 3 and 4096");
  expect_crates_rejected(
      [](json& d) {
        d["meshes"]["cube"] = {{"builtin", "sphere"}, {"segments", 4097}};
      },
      "/meshes/cube/segments", "between 3 and 4096");
  expect_crates_rejected([](json& d) { d["meshes"]["cube"] = json::object(); }, "/meshes/cube",
                         "missing required key \"builtin\"");
}

TEST(JsonSceneErrors, Instances) {
  expect_crates_rejected(
      [](json& d) { d["instances"][1]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; },
      "/instances/1/translate", "translate and matrix exclude each other");
  expect_crates_rejected([](json& d) { d["instances"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0}; },
                         "/instances/0/matrix", "expected 16 numbers, got 15");
  expect_crates_rejected(
      [](json& d) { d["instances"][0]["matrix"] = {1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; },
      "/instances/0/matrix", "affine");
  expect_crates_rejected(
      [](json& d) {
        d["instances"][0]["rotate"] = {{"axis", {0, 0, 0}}, {"deg", 5}};
      },
      "/instances/0/rotate/axis", "zero vector");
  expect_crates_rejected(
      [](json& d) {
        d["instances"][0]["rotate"] = {{"axis", {0, 1, 0}}};
      },
      "/instances/0/rotate", "missing required key \"deg\"");
  expect_crates_rejected([](json& d) { d["instances"][0] = 5; }, "/instances/0", "expected an object");
}

// A zero scale component flattens an instance, as in glTF (where animations use it to hide parts): accepted, the
// normals coming from the cofactor matrix (docs/dev/numerics.md, "Normal matrix"; rendered in
// tests/stability/transform_test.cpp).
TEST(JsonScene, AZeroScaleComponentFlattensTheInstance) {
  json doc = crates_document();
  doc["instances"][1]["scale"] = {0.4, 0.4, 0};
  const glm::dmat4 world = load_doc(doc).instances[1].world;
  EXPECT_EQ(glm::dvec3(world[2]), glm::dvec3(0.0));
  EXPECT_NEAR(glm::length(glm::dvec3(world[0])), 0.4, 1e-15);
}

TEST(JsonScene, InstanceRotationComposesTranslateRotateScale) {
  json doc = crates_document();
  doc["instances"] = json::array({{{"mesh", "cube"},
                                   {"material", "crate"},
                                   {"translate", {1, 2, 3}},
                                   {"rotate", {{"axis", {0, 0, 2}}, {"deg", 90}}},
                                   {"scale", {2, 1, 1}}}});
  const glm::dmat4 world = load_doc(doc).instances[0].world;
  // x is scaled by 2, then rotated onto y, then translated.
  const glm::dvec4 x = world * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(x.x, 1, 1e-12);
  EXPECT_NEAR(x.y, 4, 1e-12);
  EXPECT_NEAR(x.z, 3, 1e-12);
}

TEST(JsonSceneErrors, Textures) {
  expect_crates_rejected([](json& d) { d["textures"]["crate"]["file"] = "builtin:brick"; }, "/textures/crate/file",
                         "unknown built-in texture");
  expect_crates_rejected([](json& d) { d["textures"]["crate"]["file"] = ""; }, "/textures/crate/file",
                         "must name an image file");
  expect_crates_rejected([](json& d) { d["textures"]["crate"] = json::object(); }, "/textures/crate",
                         "missing required key \"file\"");
}

TEST(JsonSceneErrors, LightsNeedTheirKeys) {
  expect_crates_rejected([](json& d) { d["lights"][0].erase("position"); }, "/lights/0",
                         "missing required key \"position\"");
  expect_crates_rejected([](json& d) { d["lights"][0].erase("type"); }, "/lights/0", "missing required key \"type\"");
  expect_crates_rejected(
      [](json& d) {
        d["lights"][0] = {{"type", "spot"}, {"position", {0, 0, 0}}, {"cone_direction", {0, 0, -1}}};
      },
      "/lights/0", "missing required key \"cone_angle_deg\"");
  expect_crates_rejected(
      [](json& d) {
        d["lights"][0] = {
            {"type", "spot"}, {"position", {0, 0, 0}}, {"cone_direction", {0, 0, -1}}, {"cone_angle_deg", 120}};
      },
      "/lights/0/cone_angle_deg", "at most 90");
  expect_crates_rejected(
      [](json& d) {
        d["lights"][0] = {{"type", "spot"},
                          {"position", {0, 0, 0}},
                          {"cone_direction", {0, 0, -1}},
                          {"cone_angle_deg", 30},
                          {"inner_cone_angle_deg", 35}};
      },
      "/lights/0/inner_cone_angle_deg", "less than cone_angle_deg");
  expect_crates_rejected(
      [](json& d) {
        d["lights"][0] = {{"type", "directional"}, {"direction", {0, 0, 0}}};
      },
      "/lights/0/direction", "non-zero");
}

TEST(JsonSceneErrors, ImageSize) {
  expect_crates_rejected([](json& d) { d["image"]["width"] = 0; }, "/image/width", "between 1 and 65536");
  expect_crates_rejected([](json& d) { d["image"]["height"] = 100000; }, "/image/height", "between 1 and 65536");
}

TEST(JsonSceneErrors, MissingFile) {
  const std::filesystem::path missing = scenes_dir / "does_not_exist.json";
  try {
    load_json_scene(missing);
    FAIL() << "a missing file loaded";
  } catch (const InputError& error) {
    EXPECT_EQ(error.code(), ExitCode::invalid_input);
    EXPECT_EQ(error.file(), missing.string());
    EXPECT_EQ(error.path(), "");
    EXPECT_EQ(error.message().rfind("cannot read: ", 0), 0u) << error.what();
    EXPECT_NE(error.message().find("No such file"), std::string::npos) << error.what();
  }
  try {
    load_json_scene(scenes_dir);
    FAIL() << "a directory loaded";
  } catch (const InputError& error) {
    EXPECT_EQ(error.message().rfind("cannot read: ", 0), 0u) << error.what();
  }
}

// --- --set ---------------------------------------------------------------------------------------------

}  // namespace
}  // namespace glint
