#include "renderer/scene/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace glint {
namespace {

glm::dvec3 project(const glm::dmat4& m, const glm::dvec3& p) {
  const glm::dvec4 clip = m * glm::dvec4(p, 1.0);
  return glm::dvec3(clip) / clip.w;
}

TEST(Camera, YawPitchZeroLooksDownNegativeZ) {
  Camera camera;
  camera.position = {-4, 0, 17};
  const glm::dmat4 view = view_matrix(camera);
  const glm::dvec3 ahead = glm::dvec3(view * glm::dvec4(-4, 0, 7, 1));
  EXPECT_NEAR(ahead.x, 0.0, 1e-12);
  EXPECT_NEAR(ahead.y, 0.0, 1e-12);
  EXPECT_NEAR(ahead.z, -10.0, 1e-12);
}

TEST(Camera, PositiveYawTurnsTheViewRight) {
  // The tutorial's camera (docs/dev/shading.md, "The tutorial"): view = Rx(pitch) Ry(yaw) T(-p). A point to the right
  // of the view axis comes closer to the centre when the camera yaws right.
  Camera camera;
  camera.yaw_deg = 90;
  const glm::dvec3 right = glm::dvec3(view_matrix(camera) * glm::dvec4(1, 0, 0, 1));
  EXPECT_NEAR(right.x, 0.0, 1e-12);
  EXPECT_NEAR(right.z, -1.0, 1e-12);
}

TEST(Camera, LookAtCentresTheTarget) {
  Camera camera;
  camera.position = {3, 4, 5};
  camera.look_at = glm::dvec3(-1, 2, 0);
  const glm::dvec3 target = glm::dvec3(view_matrix(camera) * glm::dvec4(-1, 2, 0, 1));
  EXPECT_NEAR(target.x, 0.0, 1e-12);
  EXPECT_NEAR(target.y, 0.0, 1e-12);
  EXPECT_LT(target.z, 0.0);
}

TEST(Camera, ReversedZMapsNearToOneAndFarToZero) {
  Camera camera;
  camera.near_plane = 0.5;
  camera.far_plane = 100;
  const glm::dmat4 p = projection_matrix(camera, 4.0 / 3.0, DepthConvention::reversed_zero_to_one);
  EXPECT_NEAR(project(p, {0, 0, -0.5}).z, 1.0, 1e-12);
  EXPECT_NEAR(project(p, {0, 0, -100}).z, 0.0, 1e-12);
  // x and y agree with glm::perspective.
  const glm::dmat4 reference = glm::perspective(glm::radians(50.0), 4.0 / 3.0, 0.5, 100.0);
  const glm::dvec3 point{1.5, -0.7, -7};
  EXPECT_NEAR(project(p, point).x, project(reference, point).x, 1e-12);
  EXPECT_NEAR(project(p, point).y, project(reference, point).y, 1e-12);
}

TEST(Camera, OrthographicReversedZAndHeight) {
  Camera camera;
  camera.projection = Projection::orthographic;
  camera.ortho_height = 4;
  camera.near_plane = 1;
  camera.far_plane = 11;
  const glm::dmat4 p = projection_matrix(camera, 2.0, DepthConvention::reversed_zero_to_one);
  EXPECT_NEAR(project(p, {0, 2, -1}).y, 1.0, 1e-12);  // half the height is the top edge
  EXPECT_NEAR(project(p, {4, 0, -1}).x, 1.0, 1e-12);  // aspect 2: half width 4
  EXPECT_NEAR(project(p, {0, 0, -1}).z, 1.0, 1e-12);
  EXPECT_NEAR(project(p, {0, 0, -11}).z, 0.0, 1e-12);
}

TEST(Camera, OverridesReplaceSceneValues) {
  Camera camera;
  RenderSettings settings;
  settings.camera.look_from = glm::dvec3(1, 2, 3);
  settings.camera.look_at = glm::dvec3(0, 0, 0);
  settings.camera.fov = 30;
  const Camera result = effective_camera(camera, settings.camera);
  EXPECT_EQ(result.position, glm::dvec3(1, 2, 3));
  ASSERT_TRUE(result.look_at.has_value());
  EXPECT_EQ(result.fov_y_deg, 30);
}

// Clip planes glint derived from a bounding sphere follow the eye that --look-from moves; the file's own do not.
TEST(Camera, DerivedClipPlanesFollowTheOverriddenEye) {
  Camera framed;
  framed.position = {0, 0, 10};
  framed.look_at = glm::dvec3(1, 2, 3);
  framed.derived_clip = Camera::DerivedClip::near_and_far;
  framed.bounds_center = {1, 2, 3};
  framed.bounds_radius = 2.0;
  const ClipPlanes original = clip_planes_around(framed.position, framed.bounds_center, framed.bounds_radius);
  framed.near_plane = original.near_plane;
  framed.far_plane = original.far_plane;
  const double framing = glm::length(framed.position - framed.bounds_center);
  for (const double times : {1.0, 2.0, 10.0, 100.0, 0.5, 0.1, 0.0}) {  // 0.5 and below: inside the sphere
    SCOPED_TRACE(times);
    CameraSettings settings;
    settings.look_from = framed.bounds_center + glm::dvec3(0, 0, framing * times);
    const Camera moved = effective_camera(framed, settings);
    const double distance = framing * times;
    EXPECT_GT(moved.near_plane, 0.0);
    EXPECT_LE(moved.near_plane, std::max(distance - 2.0, 0.0) + 1e-4 * (distance + 2.0));
    EXPECT_GE(moved.far_plane, distance + 2.0);
    EXPECT_LE(moved.far_plane / moved.near_plane, 2.0e4 + 1e-6) << "depth precision";
  }
  // Without --look-from nothing is derived again; a file's own clip planes are never touched.
  CameraSettings aim_only;
  aim_only.look_at = glm::dvec3(0.0);
  EXPECT_EQ(effective_camera(framed, aim_only).near_plane, framed.near_plane);
  Camera from_file = framed;
  from_file.derived_clip = Camera::DerivedClip::none;
  CameraSettings far_away;
  far_away.look_from = glm::dvec3(0, 0, 1e4);
  EXPECT_EQ(effective_camera(from_file, far_away).far_plane, framed.far_plane);
  // glTF's infinite projection keeps the file's znear and derives only far.
  Camera infinite = framed;
  infinite.derived_clip = Camera::DerivedClip::far;
  infinite.near_plane = 0.01;
  const Camera moved = effective_camera(infinite, far_away);
  EXPECT_EQ(moved.near_plane, 0.01);
  EXPECT_GE(moved.far_plane, 1e4 + 2.0);
}

TEST(NormalMatrix, MatchesInverseTransposeDirectionForScaleAndRotation) {
  const glm::dmat4 model = glm::rotate(glm::scale(glm::dmat4(1.0), glm::dvec3(1, 6, 0.8)), 0.3, glm::dvec3(0, 1, 0));
  const glm::dmat3 expected = glm::transpose(glm::inverse(glm::dmat3(model)));
  const glm::dmat3 actual = normal_matrix(glm::dmat3(model));
  for (const glm::dvec3 n : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0.3, -0.4, 0.866)}) {
    const glm::dvec3 a = glm::normalize(actual * n);
    const glm::dvec3 e = glm::normalize(expected * n);
    EXPECT_NEAR(glm::dot(a, e), 1.0, 1e-12);
  }
}

TEST(NormalMatrix, StaysExactAtExtremeUniformScales) {
  for (double scale : {1e-13, 1e13}) {
    const glm::dmat3 m = normal_matrix(glm::dmat3(scale));
    EXPECT_DOUBLE_EQ(m[0][0], 1.0);
    EXPECT_DOUBLE_EQ(m[1][1], 1.0);
    EXPECT_DOUBLE_EQ(m[0][1], 0.0);
  }
}

TEST(NormalMatrix, MirrorKeepsNormalsOutward) {
  // x -> -x maps the outward normal (1,0,0) at (1,0,0) to the point (-1,0,0), whose outward normal is (-1,0,0).
  const glm::dmat3 m = normal_matrix(glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)));
  const glm::dvec3 n = m * glm::dvec3(1, 0, 0);
  EXPECT_LT(n.x, 0.0);
  EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
}

TEST(Transform, ComposesTranslateRotateScaleInThatOrder) {
  const glm::dmat4 world = compose_transform({1, 2, 3}, {0, 0, 1}, 90, {2, 1, 1});
  // S first: (1,0,0) -> (2,0,0); R 90 deg about z: -> (0,2,0); T: -> (1,4,3).
  const glm::dvec3 p = glm::dvec3(world * glm::dvec4(1, 0, 0, 1));
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 4.0, 1e-12);
  EXPECT_NEAR(p.z, 3.0, 1e-12);
}

TEST(Camera, ViewSpaceUnitIsThePowerOfTwoNearestTheCamerasScale) {
  Camera camera;
  camera.near_plane = 0.5;
  camera.far_plane = 100.0;  // sqrt(50) = 7.07 -> 8
  EXPECT_EQ(view_space_unit(camera), 8.0);
  camera.near_plane = 0.5e-20;
  camera.far_plane = 100e-20;
  const double tiny = view_space_unit(camera);
  int exponent = 0;
  EXPECT_EQ(std::frexp(tiny, &exponent), 0.5) << "a power of two, so rescaling is exact";
  EXPECT_NEAR(std::log2(tiny), std::log2(std::sqrt(50.0) * 1e-20), 0.5);
  camera.projection = Projection::orthographic;
  camera.ortho_height = 3e15;
  EXPECT_NEAR(std::log2(view_space_unit(camera)), std::log2(3e15), 0.5);
  // The rescaled camera keeps its shape.
  const Camera scaled = in_view_units(camera, 4.0);
  EXPECT_EQ(scaled.ortho_height, 3e15 / 4.0);
  EXPECT_EQ(scaled.near_plane, camera.near_plane / 4.0);
  EXPECT_EQ(scaled.far_plane, camera.far_plane / 4.0);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Two points of geometry, so that the scene's bounding box centre is (1, 2, -3).
Scene scene_centred_at_1_2_minus3() {
  Scene scene;
  Mesh mesh;
  mesh.vertices.resize(2);
  mesh.vertices[0].position = glm::vec3(0, 1, -4);
  mesh.vertices[1].position = glm::vec3(2, 3, -2);
  scene.meshes.push_back(mesh);
  Instance instance;
  scene.instances.push_back(instance);
  return scene;
}

TEST(Orbit, ViewsTurnAboutTheUpAxisThroughTheCentreKeepingDistanceAndHeight) {
  const Scene scene = scene_centred_at_1_2_minus3();
  Camera camera;
  camera.position = glm::dvec3(-4, 5, 17);  // the tutorial's yaw/pitch camera, off the centre's axis
  camera.yaw_deg = 10;
  camera.pitch_deg = 5;
  const glm::dvec3 centre(1, 2, -3);
  const std::vector<OrbitView> views = orbit_views(scene, camera, 4);
  ASSERT_EQ(views.size(), 4u);
  EXPECT_NEAR(glm::length(views[0].eye - camera.position), 0.0, 1e-12) << "view 0 is the camera itself";
  // Its aim is the camera's: the same view direction.
  const glm::dmat4 to_world = glm::inverse(view_matrix(camera));
  const glm::dvec3 forward = -glm::normalize(glm::dvec3(to_world[2]));
  EXPECT_NEAR(glm::length(glm::normalize(views[0].target - views[0].eye) - forward), 0.0, 1e-12);
  for (const OrbitView& view : views) {
    EXPECT_NEAR(glm::length(view.eye - centre), glm::length(camera.position - centre), 1e-9) << "distance kept";
    EXPECT_NEAR(view.eye.y, camera.position.y, 1e-9) << "height kept";
    EXPECT_NEAR(glm::length(view.target - view.eye), glm::length(views[0].target - views[0].eye), 1e-9);
  }
  // A quarter turn about +Y: (x, z) relative to the centre goes to (z, -x).
  const glm::dvec3 offset = camera.position - centre;
  EXPECT_NEAR(glm::length(views[1].eye - (centre + glm::dvec3(offset.z, offset.y, -offset.x))), 0.0, 1e-9);
  EXPECT_NEAR(glm::length(views[2].eye - (centre + glm::dvec3(-offset.x, offset.y, -offset.z))), 0.0, 1e-9);
}

TEST(Orbit, TheAxisIsTheCamerasUp) {
  const Scene scene = scene_centred_at_1_2_minus3();
  Camera camera;
  camera.position = glm::dvec3(11, 2, -3);  // a Z-up scene, seen from +X
  camera.look_at = glm::dvec3(1, 2, -3);
  camera.up = glm::dvec3(0, 0, 1);
  const std::vector<OrbitView> views = orbit_views(scene, camera, 2);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_NEAR(glm::length(views[1].eye - glm::dvec3(-9, 2, -3)), 0.0, 1e-9) << "half a turn about +Z";
  EXPECT_NEAR(glm::length(views[1].up - glm::dvec3(0, 0, 1)), 0.0, 1e-9) << "the up vector turns with it";
  EXPECT_TRUE(orbit_views(scene, camera, 0).empty());
}

}  // namespace
}  // namespace glint
