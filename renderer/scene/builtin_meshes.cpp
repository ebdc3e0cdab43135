#include "renderer/scene/builtin_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "renderer/base/errors.h"

namespace glint {
namespace {

struct Corner {
  glm::vec3 position;
  glm::vec2 uv;
};

// One face of the tutorial's cube (docs/dev/shading.md, "The tutorial"): its four corners and its two triangles as
// indices into them. The corner order and UVs reproduce the tutorial's 36-vertex table, so textures land exactly as
// they did there (including its mirrored front and back faces).
struct CubeFace {
  glm::vec3 normal;
  std::array<Corner, 4> corners;
  std::array<std::uint32_t, 6> triangles;
};

const std::array<CubeFace, 6>& cube_faces() {
  static const std::array<CubeFace, 6> faces{{
      // bottom
      {{0, -1, 0},
       {{{{-1, -1, -1}, {0, 0}}, {{1, -1, -1}, {1, 0}}, {{-1, -1, 1}, {0, 1}}, {{1, -1, 1}, {1, 1}}}},
       {0, 1, 2, 1, 3, 2}},
      // top
      {{0, 1, 0},
       {{{{-1, 1, -1}, {0, 0}}, {{-1, 1, 1}, {0, 1}}, {{1, 1, -1}, {1, 0}}, {{1, 1, 1}, {1, 1}}}},
       {0, 1, 2, 2, 1, 3}},
      // front
      {{0, 0, 1},
       {{{{-1, -1, 1}, {1, 0}}, {{1, -1, 1}, {0, 0}}, {{-1, 1, 1}, {1, 1}}, {{1, 1, 1}, {0, 1}}}},
       {0, 1, 2, 1, 3, 2}},
      // back
      {{0, 0, -1},
       {{{{-1, -1, -1}, {0, 0}}, {{-1, 1, -1}, {0, 1}}, {{1, -1, -1}, {1, 0}}, {{1, 1, -1}, {1, 1}}}},
       {0, 1, 2, 2, 1, 3}},
      // left
      {{-1, 0, 0},
       {{{{-1, -1, 1}, {0, 1}}, {{-1, 1, -1}, {1, 0}}, {{-1, -1, -1}, {0, 0}}, {{-1, 1, 1}, {1, 1}}}},
       {0, 1, 2, 0, 3, 1}},
      // right
      {{1, 0, 0},
       {{{{1, -1, 1}, {1, 1}}, {{1, -1, -1}, {1, 0}}, {{1, 1, -1}, {0, 0}}, {{1, 1, 1}, {0, 1}}}},
       {0, 1, 2, 0, 2, 3}},
  }};
  return faces;
}

}  // namespace

Mesh make_cube() {
  Mesh mesh;
  mesh.vertices.reserve(24);
  mesh.indices.reserve(36);
  for (const CubeFace& face : cube_faces()) {
    const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
    for (const Corner& corner : face.corners) mesh.vertices.push_back({corner.position, face.normal, corner.uv});
    for (std::uint32_t index : face.triangles) mesh.indices.push_back(first + index);
  }
  return mesh;
}

Mesh make_plane() {
  Mesh mesh;
  const glm::vec3 normal{0, 0, 1};
  mesh.vertices = {{{-1, -1, 0}, normal, {0, 0}},
                   {{1, -1, 0}, normal, {1, 0}},
                   {{1, 1, 0}, normal, {1, 1}},
                   {{-1, 1, 0}, normal, {0, 1}}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

Mesh make_sphere(int segments) {
  GLINT_CHECK(segments >= min_sphere_segments && segments <= max_sphere_segments);
  const int slices = segments;
  const int rings = std::max(2, segments / 2);
  const auto slice_count = static_cast<std::uint32_t>(slices);

  // Row r runs from the south pole (r = 0) to the north pole (r = rings). The poles have one vertex per
  // slice, at the middle of the slice's u range; the rows between have slices + 1 vertices so that the
  // seam has u = 0 on one side and u = 1 on the other.
  auto row_start = [&](int r) -> std::uint32_t {
    if (r == 0) return 0;
    return slice_count + static_cast<std::uint32_t>(r - 1) * (slice_count + 1);
  };

  Mesh mesh;
  const std::size_t vertex_count =
      2 * static_cast<std::size_t>(slices) + static_cast<std::size_t>(rings - 1) * static_cast<std::size_t>(slices + 1);
  mesh.vertices.reserve(vertex_count);

  for (int s = 0; s < slices; ++s) {
    const float u = (static_cast<float>(s) + 0.5f) / static_cast<float>(slices);
    mesh.vertices.push_back({{0, -1, 0}, {0, -1, 0}, {u, 0}});
  }
  for (int r = 1; r < rings; ++r) {
    const double v = static_cast<double>(r) / rings;
    const double theta = std::numbers::pi * v;  // polar angle from the south pole
    const double y = -std::cos(theta);
    const double radius = std::sin(theta);
    for (int s = 0; s <= slices; ++s) {
      // The seam vertex reuses slice 0's angle so both sides of the seam have bit-identical positions.
      const double phi = 2.0 * std::numbers::pi * static_cast<double>(s % slices) / slices;
      const glm::dvec3 p{-radius * std::sin(phi), y, -radius * std::cos(phi)};
      const glm::vec3 position(glm::normalize(p));
      const float u = static_cast<float>(s) / static_cast<float>(slices);
      mesh.vertices.push_back({position, position, {u, static_cast<float>(v)}});
    }
  }
  for (int s = 0; s < slices; ++s) {
    const float u = (static_cast<float>(s) + 0.5f) / static_cast<float>(slices);
    mesh.vertices.push_back({{0, 1, 0}, {0, 1, 0}, {u, 1}});
  }
  GLINT_CHECK(mesh.vertices.size() == vertex_count);

  // u grows to the right seen from outside and v grows upwards, so (r, s) -> (r, s+1) -> (r+1, s+1) is
  // counter-clockwise from outside.
  mesh.indices.reserve(6 * static_cast<std::size_t>(slices) * static_cast<std::size_t>(rings - 1));
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < slices; ++s) {
      const auto column = static_cast<std::uint32_t>(s);
      const std::uint32_t bottom_left = row_start(r) + column;
      const std::uint32_t top_left = row_start(r + 1) + column;
      if (r == 0) {
        // The bottom edge is the south pole: one triangle per slice.
        mesh.indices.insert(mesh.indices.end(), {bottom_left, top_left + 1, top_left});
      } else if (r == rings - 1) {
        // The top edge is the north pole.
        mesh.indices.insert(mesh.indices.end(), {bottom_left, bottom_left + 1, top_left});
      } else {
        mesh.indices.insert(mesh.indices.end(),
                            {bottom_left, bottom_left + 1, top_left + 1, bottom_left, top_left + 1, top_left});
      }
    }
  }
  return mesh;
}

}  // namespace glint
