// The built-in meshes: counts, unit normals, counter-clockwise winding seen from outside (the face normal
// of every triangle, from the cross product of its edges, points along its vertex normals) and UV ranges.
#include "renderer/scene/builtin_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <utility>

namespace glint {
namespace {

struct Triangle {
  const Vertex& a;
  const Vertex& b;
  const Vertex& c;
  glm::dvec3 edge_cross() const {
    const glm::dvec3 pa(a.position), pb(b.position), pc(c.position);
    return glm::cross(pb - pa, pc - pa);
  }
};

Triangle triangle(const Mesh& mesh, std::size_t t) {
  return {mesh.vertices[mesh.indices[3 * t]], mesh.vertices[mesh.indices[3 * t + 1]],
          mesh.vertices[mesh.indices[3 * t + 2]]};
}

void expect_indices_in_range(const Mesh& mesh) {
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  for (std::uint32_t index : mesh.indices) ASSERT_LT(index, mesh.vertices.size());
}

void expect_unit_normals(const Mesh& mesh) {
  for (const Vertex& v : mesh.vertices) EXPECT_NEAR(glm::length(glm::dvec3(v.normal)), 1.0, 1e-6);
}

// Every triangle is non-degenerate and its geometric normal agrees with each of its vertex normals.
void expect_counter_clockwise_from_outside(const Mesh& mesh, double min_cosine) {
  for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
    const Triangle tri = triangle(mesh, t);
    const glm::dvec3 cross = tri.edge_cross();
    ASSERT_GT(glm::length(cross), 0.0) << "degenerate triangle " << t;
    const glm::dvec3 face_normal = glm::normalize(cross);
    for (const Vertex* v : {&tri.a, &tri.b, &tri.c}) {
      EXPECT_GT(glm::dot(face_normal, glm::dvec3(v->normal)), min_cosine) << "triangle " << t;
    }
  }
}

void expect_uvs_in_unit_square(const Mesh& mesh) {
  for (const Vertex& v : mesh.vertices) {
    EXPECT_GE(v.uv.x, 0.0f);
    EXPECT_LE(v.uv.x, 1.0f);
    EXPECT_GE(v.uv.y, 0.0f);
    EXPECT_LE(v.uv.y, 1.0f);
  }
}

TEST(BuiltinMeshes, CubeHasTwentyFourVerticesAndThirtySixIndices) {
  const Mesh cube = make_cube();
  EXPECT_EQ(cube.mode, PrimitiveMode::triangles);
  EXPECT_EQ(cube.vertices.size(), 24u);
  EXPECT_EQ(cube.indices.size(), 36u);
  expect_indices_in_range(cube);
  expect_unit_normals(cube);
  expect_uvs_in_unit_square(cube);
  // Face normals exactly: each triangle's edges are axis-aligned, so the cosine is 1 up to rounding.
  expect_counter_clockwise_from_outside(cube, 1.0 - 1e-12);
}

TEST(BuiltinMeshes, CubeFacesAreAxisAlignedAndCoverTheirUnitSquare) {
  const Mesh cube = make_cube();
  std::set<std::pair<int, int>> seen_normals;
  for (std::size_t face = 0; face < 6; ++face) {
    const glm::vec3 normal = cube.vertices[4 * face].normal;
    std::set<std::pair<float, float>> uvs;
    for (std::size_t corner = 0; corner < 4; ++corner) {
      const Vertex& v = cube.vertices[4 * face + corner];
      EXPECT_EQ(v.normal, normal) << "the four corners of a face share its normal";
      EXPECT_FLOAT_EQ(glm::dot(v.position, normal), 1.0f) << "the face lies on the cube's surface";
      for (int axis = 0; axis < 3; ++axis) EXPECT_FLOAT_EQ(std::abs(v.position[axis]), 1.0f);
      uvs.insert({v.uv.x, v.uv.y});
    }
    EXPECT_EQ(uvs, (std::set<std::pair<float, float>>{{0, 0}, {0, 1}, {1, 0}, {1, 1}}));
    const int axis = normal.x != 0 ? 0 : normal.y != 0 ? 1 : 2;
    seen_normals.insert({axis, normal[axis] > 0 ? 1 : -1});
  }
  EXPECT_EQ(seen_normals.size(), 6u) << "one face per direction";
}

TEST(BuiltinMeshes, CubeKeepsTheTutorialsTextureCoordinates) {
  // Spot checks against the tutorial's vertex table (docs/dev/shading.md, "The tutorial"; including its mirrored front
  // face).
  const Mesh cube = make_cube();
  auto uv_at = [&](glm::vec3 position, glm::vec3 normal) {
    for (const Vertex& v : cube.vertices) {
      if (v.position == position && v.normal == normal) return v.uv;
    }
    ADD_FAILURE() << "no such corner";
    return glm::vec2(-1);
  };
  EXPECT_EQ(uv_at({-1, -1, 1}, {0, 0, 1}), glm::vec2(1, 0));
  EXPECT_EQ(uv_at({1, 1, 1}, {0, 0, 1}), glm::vec2(0, 1));
  EXPECT_EQ(uv_at({-1, -1, -1}, {0, -1, 0}), glm::vec2(0, 0));
  EXPECT_EQ(uv_at({-1, 1, -1}, {-1, 0, 0}), glm::vec2(1, 0));
  EXPECT_EQ(uv_at({1, 1, -1}, {1, 0, 0}), glm::vec2(0, 0));
  EXPECT_EQ(uv_at({1, 1, -1}, {0, 0, -1}), glm::vec2(1, 1));
}

TEST(BuiltinMeshes, PlaneIsTheUnitSquareFacingPlusZ) {
  const Mesh plane = make_plane();
  EXPECT_EQ(plane.vertices.size(), 4u);
  EXPECT_EQ(plane.indices.size(), 6u);
  expect_indices_in_range(plane);
  expect_unit_normals(plane);
  expect_uvs_in_unit_square(plane);
  expect_counter_clockwise_from_outside(plane, 1.0 - 1e-12);
  for (const Vertex& v : plane.vertices) {
    EXPECT_EQ(v.position.z, 0.0f);
    EXPECT_EQ(v.normal, glm::vec3(0, 0, 1));
    EXPECT_EQ(std::abs(v.position.x), 1.0f);
    EXPECT_EQ(std::abs(v.position.y), 1.0f);
    // UV (0,0) at (-1,-1) and (1,1) at (1,1): u follows x, v follows y.
    EXPECT_EQ(v.uv, glm::vec2((v.position.x + 1) / 2, (v.position.y + 1) / 2));
  }
  for (std::size_t t = 0; t < 2; ++t) EXPECT_GT(triangle(plane, t).edge_cross().z, 0.0);
}

class SphereMesh : public ::testing::TestWithParam<int> {};

TEST_P(SphereMesh, CountsFollowSegmentsAndRings) {
  const int segments = GetParam();
  const int rings = std::max(2, segments / 2);
  const Mesh sphere = make_sphere(segments);
  // One vertex per slice at each pole, slices + 1 (the seam twice) on each ring in between.
  EXPECT_EQ(sphere.vertices.size(), static_cast<std::size_t>(2 * segments + (rings - 1) * (segments + 1)));
  // Two triangles per quad, one per slice in the two rows touching a pole.
  EXPECT_EQ(sphere.indices.size(), static_cast<std::size_t>(3 * 2 * segments * (rings - 1)));
  expect_indices_in_range(sphere);
}

TEST_P(SphereMesh, IsAUnitSphereWithSmoothNormalsWoundOutwards) {
  const int segments = GetParam();
  const Mesh sphere = make_sphere(segments);
  expect_unit_normals(sphere);
  for (const Vertex& v : sphere.vertices) {
    EXPECT_NEAR(glm::length(glm::dvec3(v.position)), 1.0, 1e-6);
    EXPECT_LT(glm::distance(v.normal, v.position), 1e-6f) << "smooth normals point away from the centre";
  }
  // Outward winding: every face normal points away from the centre. With coarse spheres the vertex normals
  // deviate from the face normal by up to half a slice, hence the loose cosine bound.
  for (std::size_t t = 0; t < sphere.indices.size() / 3; ++t) {
    const Triangle tri = triangle(sphere, t);
    const glm::dvec3 centroid =
        (glm::dvec3(tri.a.position) + glm::dvec3(tri.b.position) + glm::dvec3(tri.c.position)) / 3.0;
    ASSERT_GT(glm::dot(tri.edge_cross(), centroid), 0.0) << "triangle " << t << " faces inwards";
  }
  expect_counter_clockwise_from_outside(sphere, segments >= 16 ? 0.9 : 0.0);
}

TEST_P(SphereMesh, UvsRunAroundAndFromSouthToNorth) {
  const Mesh sphere = make_sphere(GetParam());
  expect_uvs_in_unit_square(sphere);
  for (const Vertex& v : sphere.vertices) {
    // v is the polar angle from the south pole over pi.
    EXPECT_NEAR(v.uv.y, std::acos(-std::clamp(v.position.y, -1.0f, 1.0f)) / std::numbers::pi_v<float>, 1e-5);
  }
  EXPECT_EQ(sphere.vertices.front().uv.y, 0.0f);
  EXPECT_EQ(sphere.vertices.front().position, glm::vec3(0, -1, 0));
  EXPECT_EQ(sphere.vertices.back().uv.y, 1.0f);
  EXPECT_EQ(sphere.vertices.back().position, glm::vec3(0, 1, 0));
}

TEST_P(SphereMesh, IsClosed) {
  // The signed volume of a closed, consistently wound surface is the volume it encloses; a hole or a
  // flipped triangle would change it. An inscribed polyhedron is a little smaller than the sphere.
  const int segments = GetParam();
  const Mesh sphere = make_sphere(segments);
  double volume = 0.0;
  for (std::size_t t = 0; t < sphere.indices.size() / 3; ++t) {
    const Triangle tri = triangle(sphere, t);
    volume +=
        glm::dot(glm::dvec3(tri.a.position), glm::cross(glm::dvec3(tri.b.position), glm::dvec3(tri.c.position))) / 6.0;
  }
  const double sphere_volume = 4.0 / 3.0 * std::numbers::pi;
  EXPECT_LT(volume, sphere_volume);
  EXPECT_GT(volume, segments >= 64 ? 0.99 * sphere_volume : 0.1);
}

INSTANTIATE_TEST_SUITE_P(Segments, SphereMesh, ::testing::Values(3, 4, 5, 16, 64, 101));

TEST(BuiltinMeshes, SphereSeamHasIdenticalPositionsOnBothSides) {
  const int segments = 12;
  const Mesh sphere = make_sphere(segments);
  const std::size_t rings = 6;
  for (std::size_t r = 1; r < rings; ++r) {
    const std::size_t start = static_cast<std::size_t>(segments) + (r - 1) * (segments + 1);
    EXPECT_EQ(sphere.vertices[start].position, sphere.vertices[start + segments].position);
    EXPECT_EQ(sphere.vertices[start].uv.x, 0.0f);
    EXPECT_EQ(sphere.vertices[start + segments].uv.x, 1.0f);
  }
}

}  // namespace
}  // namespace glint
