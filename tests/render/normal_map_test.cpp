// Normal textures on a sphere, in the spirit of Khronos' NormalTangentTest: a texel that tilts the normal towards
// +u (east at the sphere's front) or +v (north, for a texture whose UV origin is its bottom-left corner) must
// brighten the front under a light from that side and darken it under the opposite one, with the frame from
// derivatives and from tangents alike. The analytic plane tests (analytic_test.cpp) check the exact values.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/render/feature_scenes.h"

namespace glint::test {
namespace {

constexpr int size = 48;

// The mean red channel of the 6 x 6 pixels about the image's centre (symmetric about it): the sphere's front, where
// T = +x, B = +y, N = +z.
double front_brightness(const Image& image) {
  double sum = 0.0;
  for (int y = size / 2 - 3; y < size / 2 + 3; ++y) {
    for (int x = size / 2 - 3; x < size / 2 + 3; ++x) sum += image.pixel(x, y)[0];
  }
  return sum / 36.0;
}

// A sphere with a constant normal texture of tangent-space normal `m`, under one directional light from `from`.
Scene normal_mapped_sphere(const glm::dvec3& m, const glm::dvec3& from, bool tangents) {
  Scene scene = square_view(size);
  Light light;
  light.type = LightType::directional;
  light.direction = -from;  // the way the light travels
  light.intensities = glm::dvec3(1.0);
  scene.lights.push_back(light);
  const glm::vec4 texel(
      glm::vec3(srgb_decode(0.5 + 0.5 * m.x), srgb_decode(0.5 + 0.5 * m.y), srgb_decode(0.5 + 0.5 * m.z)), 1.0f);
  Material material;
  material.color = glm::dvec3(1.0);
  material.normal_texture = TextureBinding{
      add_embedded_texture(scene, texel_image(2, 2, std::vector(4, texel)), nearest_sampler(Wrap::repeat)), 0,
      glm::dmat3(1.0)};
  scene.textures.back().srgb = false;
  Mesh sphere = make_sphere(64);
  if (tangents) {
    // dp/du of make_sphere, which sweeps u the same way everywhere: the tangent east, w = +1 (B = N x T, north).
    for (const Vertex& vertex : sphere.vertices) {
      const glm::vec3 east = glm::cross(glm::vec3(0, 1, 0), vertex.normal);
      const float length = glm::length(east);
      sphere.tangents.push_back(length > 1e-6f ? glm::vec4(east / length, 1.0f) : glm::vec4(1, 0, 0, 1));
    }
  }
  add_instance(scene, add_mesh(scene, sphere, "sphere"), add_material(scene, material, "bumpy"),
               scaling(0.9, 0.9, 0.9));
  return scene;
}

TEST(NormalTexture, TiltsTheSphereTowardsTheLightOnTheSideItSays) {
  const double tilt = 0.6;
  const glm::dvec3 towards_u(std::sin(tilt), 0.0, std::cos(tilt)), towards_v(0.0, std::sin(tilt), std::cos(tilt));
  for (const bool tangents : {false, true}) {
    SCOPED_TRACE(tangents ? "file tangents" : "frame from derivatives");
    const auto brightness = [&](const glm::dvec3& m, const glm::dvec3& from) {
      return front_brightness(shared_renderer().render(normal_mapped_sphere(m, from, tangents), exact_settings()));
    };
    const glm::dvec3 east(1, 0, 0.5), west(-1, 0, 0.5), north(0, 1, 0.5), south(0, -1, 0.5);
    // Without a tilt the two lights of a pair light the front alike (to the tessellation's asymmetry: its
    // triangles' diagonals all lean one way); the tilt decides which is brighter.
    EXPECT_NEAR(brightness(glm::dvec3(0, 0, 1), east), brightness(glm::dvec3(0, 0, 1), west), 0.02);
    EXPECT_GT(brightness(towards_u, east), brightness(towards_u, west) + 0.2) << "tilted towards +u: lit from +x";
    EXPECT_GT(brightness(towards_v, north), brightness(towards_v, south) + 0.2) << "tilted towards +v: lit from +y";
  }
}

}  // namespace
}  // namespace glint::test
