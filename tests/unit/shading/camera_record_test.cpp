// The camera record: K and both extrinsics re-project a world point to the pixel the projection puts it on, and each
// instance's pixels and box come from the ID pass.
#include "renderer/shading/camera_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "renderer/scene/camera.h"
#include "renderer/shading/view_space.h"

namespace glint {
namespace {

Scene two_instances() {
  Scene scene;
  scene.image.width = 64;
  scene.image.height = 48;
  scene.camera.position = {1.0, 2.0, 9.0};
  scene.camera.look_at = glm::dvec3(0.5, 0.0, 0.0);
  scene.camera.fov_y_deg = 40.0;
  scene.meshes.resize(1);
  scene.meshes[0].name = "cube";
  scene.materials.resize(2);
  scene.materials[0].name = "red";
  scene.materials[1].name = "blue";
  Instance a, b;
  a.source_path = "/instances/0";
  b.source_path = "/instances/1";
  b.material = 1;
  scene.instances = {a, b};
  return scene;
}

glm::dmat4 matrix_of(const nlohmann::json& rows) {
  glm::dmat4 m(0.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = rows[r][c].get<double>();
  return m;
}

// Where a world point lands through the camera's own projection, in OpenCV pixel coordinates.
glm::dvec2 projected(const Scene& scene, const RenderSettings& settings, const glm::dvec3& world) {
  const FrameCamera frame = frame_camera(scene, settings.camera, 64.0 / 48.0);
  const glm::dvec4 clip =
      projection_matrix(frame.camera, frame.aspect, DepthConvention::standard) * frame.view * glm::dvec4(world, 1.0);
  return {(clip.x / clip.w + 1.0) / 2.0 * 64 - 0.5, (1.0 - clip.y / clip.w) / 2.0 * 48 - 0.5};
}

TEST(CameraRecord, KAndBothExtrinsicsReprojectAWorldPoint) {
  const Scene scene = two_instances();
  const RenderSettings settings;
  const nlohmann::json record = camera_record(scene, settings, FramePasses{});
  EXPECT_EQ(record["image"]["width"], 64);
  EXPECT_EQ(record["intrinsics"]["projection"], "perspective");
  const nlohmann::json& k = record["intrinsics"]["K"];
  const double fx = k[0][0], fy = k[1][1], cx = k[0][2], cy = k[1][2];
  EXPECT_DOUBLE_EQ(cx, 31.5);
  EXPECT_DOUBLE_EQ(cy, 23.5);
  EXPECT_NEAR(fy, 24.0 / std::tan(glm::radians(20.0)), 1e-9);
  const glm::dmat4 opencv = matrix_of(record["extrinsics"]["opencv"]["world_to_camera"]);
  const glm::dmat4 opengl = matrix_of(record["extrinsics"]["opengl"]["world_to_camera"]);
  for (const glm::dvec3 world : {glm::dvec3(0.3, -0.2, 0.1), glm::dvec3(-1.5, 1.0, -2.0)}) {
    const glm::dvec2 expected = projected(scene, settings, world);
    const glm::dvec3 c = glm::dvec3(opencv * glm::dvec4(world, 1.0));
    EXPECT_GT(c.z, 0.0) << "OpenCV: in front is +z";
    EXPECT_NEAR(fx * c.x / c.z + cx, expected.x, 1e-9);
    EXPECT_NEAR(fy * c.y / c.z + cy, expected.y, 1e-9);
    const glm::dvec3 g = glm::dvec3(opengl * glm::dvec4(world, 1.0));
    EXPECT_LT(g.z, 0.0) << "OpenGL: in front is -z";
    EXPECT_NEAR(cx + fx * g.x / -g.z, expected.x, 1e-9);
    EXPECT_NEAR(cy - fy * g.y / -g.z, expected.y, 1e-9);
  }
  const nlohmann::json& eye = record["extrinsics"]["camera_position"];
  EXPECT_NEAR(eye[2].get<double>(), 9.0, 1e-12);
  EXPECT_NEAR(record["intrinsics"]["near"].get<double>(), scene.camera.near_plane, 1e-12);
  EXPECT_FALSE(record["instances"][0].contains("pixels")) << "no ID pass: no pixels or boxes";
}

TEST(CameraRecord, InstancesGetPixelsAndTightBoxesFromTheIdPass) {
  const Scene scene = two_instances();
  FramePasses passes(64, 48, std::vector<PassKind>{PassKind::instance_id}, 0.0);
  std::vector<std::uint32_t>& ids = passes.find(PassKind::instance_id)->ids;
  for (int y = 10; y < 13; ++y)
    for (int x = 5; x < 9; ++x) ids[static_cast<std::size_t>(y) * 64 + static_cast<std::size_t>(x)] = 1;
  ids[47 * 64 + 63] = 1;  // one stray pixel at the far corner widens the box
  const nlohmann::json record = camera_record(scene, RenderSettings{}, passes);
  const nlohmann::json& first = record["instances"][0];
  EXPECT_EQ(first["id"], 1);
  EXPECT_EQ(first["material"], "red");
  EXPECT_EQ(first["pixels"], 13);
  EXPECT_EQ(first["box_xywh"], nlohmann::json({5, 10, 59, 38}));
  EXPECT_EQ(record["instances"][1]["pixels"], 0);
  EXPECT_TRUE(record["instances"][1]["box_xywh"].is_null());
  EXPECT_EQ(record["instances"][1]["material_id"], 2);
}

TEST(CameraRecord, OrthographicKIsPixelsPerUnit) {
  Scene scene = two_instances();
  scene.camera.projection = Projection::orthographic;
  scene.camera.ortho_height = 4.0;
  const nlohmann::json record = camera_record(scene, RenderSettings{}, FramePasses{});
  EXPECT_EQ(record["intrinsics"]["projection"], "orthographic");
  EXPECT_NEAR(record["intrinsics"]["K"][0][0].get<double>(), 12.0, 1e-9);  // 48 pixels over 4 units
}

}  // namespace
}  // namespace glint
