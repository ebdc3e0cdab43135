// The Scene validator (docs/dev/architecture.md, "scene") on scenes built in code, as any loader would produce them:
// each broken value is reported at its element's source path plus the field.
#include "renderer/scene/scene_validate.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/scene/builtin_meshes.h"

namespace glint {
namespace {

const double inf = std::numeric_limits<double>::infinity();
const double nan = std::numeric_limits<double>::quiet_NaN();

// A small scene that passes: one textured cube, one light of each type, a look_at camera.
Scene valid_scene() {
  Scene scene;
  scene.file = "test.json";
  scene.camera.position = {0, 0, 5};
  scene.camera.look_at = glm::dvec3(0, 0, 0);
  Texture wood;
  wood.name = "wood";
  wood.source_path = "/textures/wood";
  wood.builtin_crate = true;
  scene.textures.push_back(wood);
  Material material;
  material.name = "crate";
  material.source_path = "/materials/crate";
  material.texture = 0;
  material.shininess = 80;
  scene.materials.push_back(material);
  Mesh cube = make_cube();
  cube.name = "cube";
  cube.source_path = "/meshes/cube";
  scene.meshes.push_back(cube);
  Light point;
  point.type = LightType::point;
  point.source_path = "/lights/0";
  point.position = {1, 2, 3};
  point.attenuation = 0.2;
  Light directional;
  directional.type = LightType::directional;
  directional.source_path = "/lights/1";
  directional.direction = {0, -1, 0};
  Light spot;
  spot.type = LightType::spot;
  spot.source_path = "/lights/2";
  spot.position = {0, 3, 0};
  spot.direction = {0, -1, 0};
  spot.cone_angle_deg = 30;
  scene.lights = {point, directional, spot};
  Instance instance;
  instance.source_path = "/instances/0";
  scene.instances.push_back(instance);
  return scene;
}

void expect_rejected(const std::function<void(Scene&)>& mutate, const std::string& path, const std::string& words) {
  Scene scene = valid_scene();
  mutate(scene);
  try {
    validate_scene(scene);
    ADD_FAILURE() << "accepted; expected an error at " << path;
  } catch (const InputError& error) {
    EXPECT_EQ(error.code(), ExitCode::invalid_input);
    EXPECT_EQ(error.file(), "test.json");
    EXPECT_EQ(error.path(), path) << error.what();
    EXPECT_NE(error.message().find(words), std::string::npos) << error.what();
  }
}

TEST(SceneValidate, AValidSceneAndTheBuiltinSceneAreAccepted) {
  EXPECT_NO_THROW(validate_scene(valid_scene()));
  EXPECT_NO_THROW(validate_scene(builtin_crates_scene()));
  Scene ortho = valid_scene();
  ortho.camera.projection = Projection::orthographic;
  ortho.camera.fov_y_deg = 500;  // unused by an orthographic camera
  EXPECT_NO_THROW(validate_scene(ortho));
}

TEST(SceneValidate, ImageSize) {
  expect_rejected([](Scene& s) { s.image.width = 0; }, "/image/width", "between 1 and 65536");
  expect_rejected([](Scene& s) { s.image.height = 65537; }, "/image/height", "between 1 and 65536");
  expect_rejected([](Scene& s) { s.image.background.y = nan; }, "/image/background", "finite");
  expect_rejected([](Scene& s) { s.image.background.w = 1.5; }, "/image/background", "alpha");
}

TEST(SceneValidate, Camera) {
  expect_rejected([](Scene& s) { s.camera.position.x = inf; }, "/camera/position", "finite");
  expect_rejected([](Scene& s) { s.camera.look_at = s.camera.position; }, "/camera/look_at",
                  "must differ from position");
  expect_rejected([](Scene& s) { s.camera.up = {0, 0, -2}; }, "/camera/up", "parallel to the view direction");
  expect_rejected([](Scene& s) { s.camera.up = {0, 0, 0}; }, "/camera/up", "non-zero");
  expect_rejected([](Scene& s) { s.camera.fov_y_deg = 180; }, "/camera/fov_y_deg", "less than 180");
  expect_rejected([](Scene& s) { s.camera.fov_y_deg = 0; }, "/camera/fov_y_deg", "greater than 0");
  expect_rejected([](Scene& s) { s.camera.near_plane = 0; }, "/camera/near", "> 0");
  expect_rejected([](Scene& s) { s.camera.far_plane = 0.25; }, "/camera/far", "greater than near");
  expect_rejected([](Scene& s) { s.camera.yaw_deg = nan; }, "/camera/yaw_deg", "finite");
  expect_rejected(
      [](Scene& s) {
        s.camera.projection = Projection::orthographic;
        s.camera.ortho_height = 0;
      },
      "/camera/height", "> 0");
  expect_rejected(
      [](Scene& s) {
        s.camera.source_path = "/cameras/1";  // a glTF loader names its camera differently
        s.camera.near_plane = -1;
      },
      "/cameras/1/near", "> 0");
}

TEST(SceneValidate, MaterialsAndTextures) {
  expect_rejected([](Scene& s) { s.materials[0].shininess = -1; }, "/materials/crate/shininess", ">= 0");
  expect_rejected([](Scene& s) { s.materials[0].shininess = inf; }, "/materials/crate/shininess", "finite");
  expect_rejected([](Scene& s) { s.materials[0].texture = 1; }, "/materials/crate/texture", "out of range");
  expect_rejected([](Scene& s) { s.materials[0].color.x = -0.5; }, "/materials/crate/color", ">= 0");
  expect_rejected([](Scene& s) { s.materials[0].specular_color.z = nan; }, "/materials/crate/specular_color", "finite");
  expect_rejected([](Scene& s) { s.materials[0].emissive.y = -1; }, "/materials/crate/emissive", ">= 0");
  expect_rejected([](Scene& s) { s.textures[0].builtin_crate = false; }, "/textures/wood/file", "image file");
}

TEST(SceneValidate, Meshes) {
  expect_rejected([](Scene& s) { s.meshes[0].vertices[3].position.y = std::numeric_limits<float>::quiet_NaN(); },
                  "/meshes/cube/vertices/3/position", "finite");
  expect_rejected([](Scene& s) { s.meshes[0].vertices[7].normal.x = std::numeric_limits<float>::infinity(); },
                  "/meshes/cube/vertices/7/normal", "finite");
  expect_rejected([](Scene& s) { s.meshes[0].vertices[0].uv.x = std::numeric_limits<float>::quiet_NaN(); },
                  "/meshes/cube/vertices/0/uv", "finite");
  expect_rejected([](Scene& s) { s.meshes[0].indices[5] = 24; }, "/meshes/cube/indices/5", "out of range");
  expect_rejected([](Scene& s) { s.meshes[0].indices.pop_back(); }, "/meshes/cube/indices", "multiple of 3");
  expect_rejected(
      [](Scene& s) {
        s.meshes[0].indices.clear();
        s.meshes[0].vertices.resize(4);
      },
      "/meshes/cube/vertices", "multiple of 3");
  expect_rejected(
      [](Scene& s) {
        s.meshes[0].mode = PrimitiveMode::lines;
        s.meshes[0].indices.resize(35);
      },
      "/meshes/cube/indices", "multiple of 2");
  Scene points = valid_scene();
  points.meshes[0].mode = PrimitiveMode::points;
  points.meshes[0].indices.resize(35);
  EXPECT_NO_THROW(validate_scene(points)) << "points take any count";
}

TEST(SceneValidate, Lights) {
  expect_rejected([](Scene& s) { s.lights[0].attenuation = -0.1; }, "/lights/0/attenuation", ">= 0");
  expect_rejected([](Scene& s) { s.lights[0].intensities.y = -1; }, "/lights/0/intensities", ">= 0");
  expect_rejected([](Scene& s) { s.lights[0].ambient_coefficient = -0.01; }, "/lights/0/ambient_coefficient", ">= 0");
  expect_rejected([](Scene& s) { s.lights[0].position.z = nan; }, "/lights/0/position", "finite");
  expect_rejected([](Scene& s) { s.lights[1].direction = {0, 0, 0}; }, "/lights/1/direction", "non-zero");
  expect_rejected([](Scene& s) { s.lights[1].intensities.x = inf; }, "/lights/1/intensities", "finite");
  expect_rejected([](Scene& s) { s.lights[2].direction = {0, 0, 0}; }, "/lights/2/cone_direction", "non-zero");
  expect_rejected([](Scene& s) { s.lights[2].cone_angle_deg = 0; }, "/lights/2/cone_angle_deg", "at most 90");
  expect_rejected([](Scene& s) { s.lights[2].cone_angle_deg = 90.5; }, "/lights/2/cone_angle_deg", "at most 90");
  expect_rejected([](Scene& s) { s.lights[2].attenuation = nan; }, "/lights/2/attenuation", "finite");
  expect_rejected([](Scene& s) { s.lights[2].inner_cone_angle_deg = 30; }, "/lights/2/inner_cone_angle_deg",
                  "less than cone_angle_deg (30)");
  expect_rejected([](Scene& s) { s.lights[2].inner_cone_angle_deg = -1; }, "/lights/2/inner_cone_angle_deg",
                  "at least 0");
  expect_rejected([](Scene& s) { s.lights[2].inner_cone_angle_deg = nan; }, "/lights/2/inner_cone_angle_deg", "finite");
  Scene edge = valid_scene();
  edge.lights[2].inner_cone_angle_deg = 29.9;
  edge.lights[2].cone_angle_deg = 90;
  edge.lights[1].position = {nan, nan, nan};  // a directional light has no position
  EXPECT_NO_THROW(validate_scene(edge));
}

TEST(SceneValidate, Instances) {
  expect_rejected([](Scene& s) { s.instances[0].mesh = 1; }, "/instances/0/mesh", "out of range");
  expect_rejected([](Scene& s) { s.instances[0].material = 3; }, "/instances/0/material", "out of range");
  expect_rejected([](Scene& s) { s.instances[0].world[3][1] = inf; }, "/instances/0", "non-finite");
  expect_rejected([](Scene& s) { s.instances[0].world[0][3] = 0.5; }, "/instances/0", "not affine");
  expect_rejected([](Scene& s) { s.materials.clear(); }, "/instances/0/material", "out of range");
}

TEST(SceneValidate, RenderDefaults) {
  expect_rejected([](Scene& s) { s.render_defaults.msaa = 3; }, "/render/msaa", "1, 2, 4, 8, 16");
  expect_rejected([](Scene& s) { s.render_defaults.bit_depth = 10; }, "/render/bit_depth", "8 or 16");
}

TEST(SceneValidate, FloatDenormalColoursAndIntensitiesAreFlushedToZero) {
  Scene scene = valid_scene();
  scene.lights[0].intensities = {1e-40, 2e-39, 1.0};
  scene.lights[0].ambient_coefficient = 1e-45;
  scene.materials[0].color = {-0.0, 1e-39, 0.5};
  scene.materials[0].shininess = 1e-300;
  scene.lights[0].position = {1e-40, 0.0, 0.0};  // positions are rescaled in double, never flushed
  EXPECT_EQ(flush_denormals(scene), 5u);
  EXPECT_EQ(scene.lights[0].intensities, glm::dvec3(0.0, 0.0, 1.0));
  EXPECT_EQ(scene.lights[0].ambient_coefficient, 0.0);
  EXPECT_EQ(scene.materials[0].color, glm::dvec3(0.0, 0.0, 0.5));
  EXPECT_EQ(scene.materials[0].shininess, 0.0);
  EXPECT_EQ(scene.lights[0].position.x, 1e-40);
  // The smallest normal float stays.
  scene.lights[0].intensities.x = static_cast<double>(std::numeric_limits<float>::min());
  EXPECT_EQ(flush_denormals(scene), 0u);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(SceneValidate, GltfMaterialFields) {
  expect_rejected([](Scene& s) { s.materials[0].texture_uv_set = 2; }, "/materials/crate/texture_uv_set", "UV set 2");
  expect_rejected(
      [](Scene& s) {
        s.materials[0].emissive_texture = TextureBinding{5, 0, glm::dmat3(1.0)};
      },
      "/materials/crate/emissiveTexture", "out of range");
  expect_rejected(
      [](Scene& s) {
        s.materials[0].emissive_texture = TextureBinding{0, 3, glm::dmat3(1.0)};
      },
      "/materials/crate/emissiveTexture/texCoord", "UV set 3");
  expect_rejected([](Scene& s) { s.materials[0].alpha = 1.5; }, "/materials/crate/alpha", "between 0 and 1");
  expect_rejected([](Scene& s) { s.materials[0].alpha_cutoff = nan; }, "/materials/crate/alphaCutoff", "finite");
  expect_rejected([](Scene& s) { s.materials[0].ambient_coefficient = -0.1; }, "/materials/crate/ambient_coefficient",
                  ">= 0");
}

TEST(SceneValidate, VertexColorsAndSecondUvSetMustBeFinite) {
  expect_rejected([](Scene& s) { s.meshes[0].vertices[3].uv1.x = static_cast<float>(inf); },
                  "/meshes/cube/vertices/3/uv1", "finite");
  expect_rejected([](Scene& s) { s.meshes[0].vertices[1].color.w = static_cast<float>(nan); },
                  "/meshes/cube/vertices/1/color", "finite");
}

TEST(SceneValidate, LightAmbientScale) {
  expect_rejected([](Scene& s) { s.lights[0].ambient_scale = -1; }, "/lights/0/ambient_scale", ">= 0");
}

}  // namespace
}  // namespace glint
