#include "renderer/render/texture_footprint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace glint {
namespace {

// Two triangles over [-1, 1]^2 in z = 0 with UVs over [0, 1]^2.
Mesh unit_quad() {
  Mesh mesh;
  const glm::vec3 corners[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    Vertex vertex;
    vertex.position = corners[i];
    vertex.uv = uvs[i];
    mesh.vertices.push_back(vertex);
  }
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

TEST(TextureFootprint, AnOrthographicSquareGivesItsExactLevelOfDetail) {
  // NDC [-1, 1]^2 onto 64 x 64 pixels: one UV unit over 64 pixels, rho = 1/64, log2 rho = -6.
  EXPECT_NEAR(least_uv_lod(unit_quad(), glm::dmat4(1.0), 64, 64, 0, glm::dmat3(1.0)), -6.0, 1e-9);
  // A UV transform that repeats the texture 4 times doubles rho twice.
  const glm::dmat3 repeat4(4.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 1.0);
  EXPECT_NEAR(least_uv_lod(unit_quad(), glm::dmat4(1.0), 64, 64, 0, repeat4), -4.0, 1e-9);
}

// The UV a pixel position sees on the quad's triangle (a, b, c) in perspective: screen barycentrics, then
// perspective-correct weights, as the GL interpolates; extrapolated outside the triangle, as for helper pixels.
glm::dvec2 uv_at(glm::dvec2 pixel, const glm::dvec2 (&screen)[3], const double (&w)[3], const glm::dvec2 (&uv)[3]) {
  const glm::dvec2 e1 = screen[1] - screen[0], e2 = screen[2] - screen[0], p = pixel - screen[0];
  const double det = e1.x * e2.y - e1.y * e2.x;
  const double b1 = (p.x * e2.y - p.y * e2.x) / det, b2 = (e1.x * p.y - e1.y * p.x) / det, b0 = 1.0 - b1 - b2;
  const double inverse_w = b0 / w[0] + b1 / w[1] + b2 / w[2];
  return (b0 / w[0] * uv[0] + b1 / w[1] * uv[1] + b2 / w[2] * uv[2]) / inverse_w;
}

TEST(TextureFootprint, TheBoundIsBelowEveryPixelOfATiltedPlaneInPerspective) {
  const Mesh quad = unit_quad();
  const int size = 256;
  for (double tilt_degrees : {0.0, 40.0, 75.0}) {
    const glm::dmat4 model = glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0.2, 0.1, -3.0)),
                                         glm::radians(tilt_degrees), glm::dvec3(1.0, 0.3, 0.0));
    const glm::dmat4 clip_from_model = glm::perspective(glm::radians(50.0), 1.0, 0.1, 100.0) * model;
    const double bound = least_uv_lod(quad, clip_from_model, size, size, 0, glm::dmat3(1.0));
    ASSERT_TRUE(std::isfinite(bound)) << tilt_degrees;
    // The GL's rho at every pixel centre inside the quad: finite differences to the next pixel right and up.
    double least_rho = std::numeric_limits<double>::infinity();
    for (std::size_t first : {0u, 3u}) {
      glm::dvec2 screen[3], uv[3];
      double w[3];
      for (std::size_t i = 0; i < 3; ++i) {
        const Vertex& vertex = quad.vertices[quad.indices[first + i]];
        const glm::dvec4 clip = clip_from_model * glm::dvec4(glm::dvec3(vertex.position), 1.0);
        screen[i] = {(clip.x / clip.w + 1.0) * 0.5 * size, (clip.y / clip.w + 1.0) * 0.5 * size};
        w[i] = clip.w;
        uv[i] = glm::dvec2(vertex.uv);
      }
      for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
          const glm::dvec2 centre(x + 0.5, y + 0.5);
          const glm::dvec2 e1 = screen[1] - screen[0], e2 = screen[2] - screen[0], p = centre - screen[0];
          const double det = e1.x * e2.y - e1.y * e2.x;
          const double b1 = (p.x * e2.y - p.y * e2.x) / det, b2 = (e1.x * p.y - e1.y * p.x) / det;
          if (b1 < 0 || b2 < 0 || b1 + b2 > 1) continue;  // not in this triangle
          const glm::dvec2 here = uv_at(centre, screen, w, uv);
          const double rho = std::max(glm::length(uv_at(centre + glm::dvec2(1, 0), screen, w, uv) - here),
                                      glm::length(uv_at(centre + glm::dvec2(0, 1), screen, w, uv) - here));
          least_rho = std::min(least_rho, rho);
        }
      }
    }
    ASSERT_TRUE(std::isfinite(least_rho)) << "the quad covers no pixel at tilt " << tilt_degrees;
    EXPECT_LE(bound, std::log2(least_rho) + 1e-9) << "tilt " << tilt_degrees;
    EXPECT_GE(bound, std::log2(least_rho) - 2.0) << "a bound too loose to skip anything, tilt " << tilt_degrees;
  }
}

TEST(TextureFootprint, NoBoundForUvsCollapsedToAPointOrAVertexBehindTheEye) {
  Mesh collapsed = unit_quad();
  for (Vertex& vertex : collapsed.vertices) vertex.uv = {0.25f, 0.75f};
  EXPECT_EQ(least_uv_lod(collapsed, glm::dmat4(1.0), 64, 64, 0, glm::dmat3(1.0)),
            -std::numeric_limits<double>::infinity());
  const glm::dmat4 behind = glm::perspective(glm::radians(50.0), 1.0, 0.1, 100.0) *
                            glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, 0.5));  // straddles the eye
  EXPECT_EQ(least_uv_lod(unit_quad(), behind, 64, 64, 0, glm::dmat3(1.0)), -std::numeric_limits<double>::infinity());
}

TEST(TextureFootprint, UvsOnALineStillGiveABound) {
  Mesh line = unit_quad();
  for (Vertex& vertex : line.vertices) vertex.uv.y = 0.5f;  // u spans [0, 1], v is constant: det J = 0
  const double bound = least_uv_lod(line, glm::dmat4(1.0), 64, 64, 0, glm::dmat3(1.0));
  EXPECT_NEAR(bound, -6.5, 1e-9);  // rho = 1/64 along x; the bound is sigma_max / sqrt 2
}

TEST(TextureFootprint, SecondUvSetAndLinesAreHonoured) {
  Mesh quad = unit_quad();
  for (Vertex& vertex : quad.vertices) vertex.uv1 = vertex.uv * 8.0f;
  EXPECT_NEAR(least_uv_lod(quad, glm::dmat4(1.0), 64, 64, 1, glm::dmat3(1.0)), -3.0, 1e-9);
  quad.mode = PrimitiveMode::lines;
  EXPECT_EQ(least_uv_lod(quad, glm::dmat4(1.0), 64, 64, 0, glm::dmat3(1.0)), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace glint
