#include "renderer/scene/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

namespace glint {

Camera effective_camera(const Camera& camera, const CameraSettings& settings) {
  Camera result = camera;
  if (result.camera_to_world && (settings.look_from || settings.look_at || settings.up)) {
    // A node camera overridden from the command line becomes a look-at camera with the node's eye, gaze
    // and up, so that --look-from alone keeps the gaze and --look-at alone keeps the eye.
    const glm::dmat4& to_world = *result.camera_to_world;
    result.position = glm::dvec3(to_world[3]);
    result.look_at = result.position + glm::dvec3(to_world * glm::dvec4(0, 0, -1, 0));
    result.up = glm::dvec3(to_world * glm::dvec4(0, 1, 0, 0));
    result.camera_to_world.reset();
  }
  if (settings.look_from) result.position = *settings.look_from;
  if (settings.look_at) result.look_at = *settings.look_at;
  if (settings.up) result.up = *settings.up;
  if (settings.fov) result.fov_y_deg = *settings.fov;
  if (settings.look_from && result.derived_clip != Camera::DerivedClip::none) {
    const ClipPlanes planes = clip_planes_around(result.position, result.bounds_center, result.bounds_radius);
    if (result.derived_clip == Camera::DerivedClip::near_and_far) {
      result.near_plane = planes.near_plane;
      result.far_plane = planes.far_plane;
    } else {
      result.far_plane = std::max(result.near_plane * 1e4, planes.far_plane);
    }
  }
  return result;
}

ClipPlanes clip_planes_around(const glm::dvec3& eye, const glm::dvec3& center, double radius) {
  const double distance = glm::length(eye - center);
  const double far_side = distance + radius;
  return {std::max((distance - radius) * 0.5, far_side * 1e-4), far_side * 2.0};
}

glm::dmat4 view_matrix(const Camera& camera) {
  if (camera.camera_to_world) return glm::inverse(*camera.camera_to_world);
  if (camera.look_at) return glm::lookAt(camera.position, *camera.look_at, camera.up);
  glm::dmat4 orientation(1.0);
  orientation = glm::rotate(orientation, glm::radians(camera.pitch_deg), glm::dvec3(1, 0, 0));
  orientation = glm::rotate(orientation, glm::radians(camera.yaw_deg), glm::dvec3(0, 1, 0));
  return orientation * glm::translate(glm::dmat4(1.0), -camera.position);
}

Bounds world_bounds(const Scene& scene) {
  Bounds bounds;
  for (const Instance& instance : scene.instances) {
    for (const Vertex& v : scene.meshes[instance.mesh].vertices) {
      bounds.add(glm::dvec3(instance.world * glm::dvec4(glm::dvec3(v.position), 1.0)));
    }
  }
  return bounds;
}

std::vector<OrbitView> orbit_views(const Scene& scene, const Camera& camera, int views) {
  const Bounds bounds = world_bounds(scene);
  const glm::dvec3 centre = bounds.empty() ? glm::dvec3(0.0) : (bounds.low + bounds.high) * 0.5;
  const glm::dmat4 to_world = glm::inverse(view_matrix(camera));
  const glm::dvec3 eye(to_world[3]);
  const glm::dvec3 forward = -glm::normalize(glm::dvec3(to_world[2]));
  const glm::dvec3 up = glm::normalize(glm::dvec3(to_world[1]));
  const double reach = glm::length(centre - eye);
  const glm::dvec3 target = eye + forward * (reach > 0.0 ? reach : 1.0);
  const glm::dvec3 axis = glm::normalize(camera.up);
  std::vector<OrbitView> orbit;
  orbit.reserve(static_cast<std::size_t>(std::max(views, 0)));
  for (int view = 0; view < views; ++view) {
    const double angle = 2.0 * std::numbers::pi * view / views;
    const glm::dmat3 turn(glm::rotate(glm::dmat4(1.0), angle, axis));
    orbit.push_back({centre + turn * (eye - centre), centre + turn * (target - centre), turn * up});
  }
  return orbit;
}

double view_space_unit(const Camera& camera) {
  const double scale = camera.projection == Projection::orthographic
                           ? camera.ortho_height
                           : std::sqrt(camera.near_plane) * std::sqrt(camera.far_plane);  // no overflow at 1e300
  if (!(scale > 0.0) || !std::isfinite(scale)) return 1.0;
  return std::exp2(std::round(std::log2(scale)));
}

Camera in_view_units(const Camera& camera, double unit) {
  Camera scaled = camera;
  scaled.near_plane /= unit;
  scaled.far_plane /= unit;
  scaled.ortho_height /= unit;
  return scaled;
}

glm::dmat4 projection_matrix(const Camera& camera, double aspect, DepthConvention depth) {
  const double n = camera.near_plane;
  const double f = camera.far_plane;
  if (camera.projection == Projection::orthographic) {
    const double half_height = camera.ortho_height / 2.0;
    const double half_width = half_height * aspect;
    if (depth == DepthConvention::standard) {
      return glm::ortho(-half_width, half_width, -half_height, half_height, n, f);
    }
    glm::dmat4 m(0.0);
    m[0][0] = 1.0 / half_width;
    m[1][1] = 1.0 / half_height;
    m[2][2] = 1.0 / (f - n);  // z_view = -n -> depth 1, z_view = -f -> depth 0
    m[3][2] = f / (f - n);
    m[3][3] = 1.0;
    return m;
  }
  const double fov = glm::radians(camera.fov_y_deg);
  if (depth == DepthConvention::standard) return glm::perspective(fov, aspect, n, f);
  const double focal = 1.0 / std::tan(fov / 2.0);
  glm::dmat4 m(0.0);
  m[0][0] = focal / aspect;
  m[1][1] = focal;
  m[2][2] = n / (f - n);  // z_view = -n -> depth 1, z_view = -f -> depth 0
  m[2][3] = -1.0;
  m[3][2] = f * n / (f - n);
  return m;
}

glm::dmat3 normal_matrix(const glm::dmat3& m) {
  // cofactor(M)[c][r] in glm's column-major indexing: the cofactor of element (row r, column c).
  glm::dmat3 cofactor;
  cofactor[0] = glm::cross(m[1], m[2]);
  cofactor[1] = glm::cross(m[2], m[0]);
  cofactor[2] = glm::cross(m[0], m[1]);
  // cofactor(M) = det(M) * inverse(M)^T; for det < 0 that points normals inwards, so flip the sign.
  const double det = glm::dot(m[0], cofactor[0]);
  if (det < 0.0) cofactor = -cofactor;
  double largest = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(cofactor[c][r]));
  }
  if (largest > 0.0 && std::isfinite(largest)) cofactor /= largest;
  return cofactor;
}

bool flattens(const glm::dmat4& world) {
  // Relative to the largest determinant columns of these lengths could have (Hadamard's bound): a zero scale between
  // two rotations (a parent's, a child's) leaves a determinant of rounding size, not 0.
  const glm::dmat3 m(world);
  const double bound = glm::length(m[0]) * glm::length(m[1]) * glm::length(m[2]);
  return std::abs(glm::determinant(m)) <= 1e-12 * bound;
}

glm::dmat4 compose_transform(const glm::dvec3& translate, const glm::dvec3& rotation_axis, double rotation_deg,
                             const glm::dvec3& scale) {
  glm::dmat4 world = glm::translate(glm::dmat4(1.0), translate);
  if (rotation_deg != 0.0) world = glm::rotate(world, glm::radians(rotation_deg), glm::normalize(rotation_axis));
  return glm::scale(world, scale);
}

}  // namespace glint
