// The analytic test (docs/dev/coding-style.md, "Tests"): a plane facing the camera under one point light has a
// closed-form value at every pixel centre. The GPU's float EXR must match a double-precision evaluation of the very
// same equations (docs/dev/shading.md, "The Phong model") there, which catches what a golden image would bless.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/glm.hpp>

#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "tests/render/analytic_plane.h"
#include "tests/render/feature_scenes.h"
#include "tests/render/test_support.h"

namespace glint {
namespace {

TEST(Analytic, PlaneUnderPointLightMatchesDoubleEvaluation) {
  const PlaneSetup setup;
  const int width = 160, height = 120;
  const Scene scene = plane_scene(setup, width, height);
  RenderSettings settings;
  settings.frame.msaa = 1;  // pixel centres only: MSAA would blend neighbouring sample positions
  settings.frame.precision = Precision::rgba32f;
  settings.output.exr_type = ExrType::float32;

  Renderer renderer(BackendKind::automatic, 0);
  const Image rendered = renderer.render(scene, settings);
  const TempFolder folder;
  const std::filesystem::path exr = folder.path() / "plane.exr";
  EncodeOptions encode;
  encode.exr_type = ExrType::float32;
  write_image(rendered, exr, ImageFormat::exr, encode);
  const Image image = read_image(exr);
  ASSERT_EQ(image.width, width);
  ASSERT_EQ(image.height, height);

  // The error budget, per channel, relative to the expected value. The GPU evaluates in float the view-space
  // position interpolated across the triangle (~1e-6 relative), normalises it and computes the lobe as
  // exp(s * log(cos)): the lobe's relative error is about s times the error of cos, 16 x ~3e-7 ~ 5e-6, and
  // float exp/log (within a few ulp) add ~1e-6. 5e-5 covers that with a margin of ~5 and is still 40x below
  // one 8-bit level in the darkest value here (ambient 0.05 x 0.4 = 0.02, one level ~ 0.0008 relative 0.04).
  const double relative_bound = 5e-5;
  const double tan_half = std::tan(glm::radians(setup.fov_y_deg) / 2.0);
  int compared = 0;
  double worst = 0.0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::dvec3 p = plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5);
      // Leave out the pixels whose footprint touches the plane's edge.
      const double margin = 2.0 * setup.camera.z * tan_half * 2.0 / height;
      if (std::abs(p.x) > setup.half_size - margin || std::abs(p.y) > setup.half_size - margin) continue;
      const glm::dvec3 expected = expected_radiance(setup, p);
      const float* actual = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        const double error = std::abs(actual[c] - expected[c]) / expected[c];
        worst = std::max(worst, error);
        ASSERT_LE(error, relative_bound) << "pixel (" << x << ", " << y << ") channel " << c << ": expected "
                                         << expected[c] << ", rendered " << actual[c];
      }
      EXPECT_FLOAT_EQ(actual[3], 1.0f);
      ++compared;
    }
  }
  EXPECT_GT(compared, width * height / 2) << "the plane should cover most of the image";
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("analytic plane: %d pixels compared, worst relative error %.3g (bound %.3g)\n", compared, worst,
              relative_bound);
}

// A spot light with glTF's smooth falloff (KHR_lights_punctual: full inside the inner cone, saturate((cos - cos(outer))
// / (cos(inner) - cos(outer)))^2 between the cones, nothing but ambient outside) against its double evaluation.
TEST(Analytic, PlaneUnderSmoothSpotLightMatchesDoubleEvaluation) {
  PlaneSetup setup;
  setup.spot_axis = glm::dvec3(0.2, -0.1, -1.0);
  setup.attenuation = 0.05;
  const int width = 160, height = 120;
  const Scene scene = plane_scene(setup, width, height);
  RenderSettings settings;
  settings.frame.msaa = 1;
  settings.frame.precision = Precision::rgba32f;
  Renderer renderer(BackendKind::automatic, 0);
  const Image image = renderer.render(scene, settings);
  // The point light's budget (above), plus the falloff's own: the GPU's cosine carries ~4e-7 of float error, which
  // the falloff multiplies by its scale and squaring doubles relative to t.
  const double relative_bound = 5e-5, cosine_error = 4e-7;
  const double tan_half = std::tan(glm::radians(setup.fov_y_deg) / 2.0);
  int inside = 0, between = 0, outside = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::dvec3 p = plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5);
      const double margin = 2.0 * setup.camera.z * tan_half * 2.0 / height;
      if (std::abs(p.x) > setup.half_size - margin || std::abs(p.y) > setup.half_size - margin) continue;
      const SpotFactor spot = spot_factor(setup, p);
      const glm::dvec3 expected = expected_radiance(setup, p);
      PlaneSetup full = setup;
      full.spot_axis.reset();  // the lit term without the falloff, for the falloff's share of the error
      const glm::dvec3 lit = expected_radiance(full, p) - setup.ambient * setup.color * setup.intensities;
      const float* actual = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        const double bound = relative_bound * expected[c] + 2.0 * spot.t * spot.scale * cosine_error * lit[c];
        ASSERT_LE(std::abs(actual[c] - expected[c]), bound)
            << "pixel (" << x << ", " << y << ") channel " << c << ": t " << spot.t << ", expected " << expected[c]
            << ", rendered " << actual[c];
      }
      (spot.t >= 1.0 ? inside : spot.t > 0.0 ? between : outside) += 1;
    }
  }
  // The three regions are all there, the band between the cones with enough pixels to mean something.
  EXPECT_GT(inside, 200);
  EXPECT_GT(between, 1000);
  EXPECT_GT(outside, 200);
  std::printf("smooth spot: %d pixels inside the inner cone, %d between the cones, %d outside\n", inside, between,
              outside);
}

// The ORM plane (analytic_plane.h): metallic-roughness and occlusion textures mapped per pixel as the factors are.
TEST(Analytic, MetallicRoughnessAndOcclusionTexturesMapPerPixelAsTheFactorsDo) {
  PlaneSetup setup;
  setup.ambient = 0.2;
  const OrmPlane orm;
  const int width = 160, height = 120;
  std::vector<glm::vec4> texels;
  for (const glm::dvec4& texel : orm_texels(orm)) texels.emplace_back(texel);
  const Scene scene =
      orm_plane_scene(setup, orm, width, height, test::encoded_image(test::texel_image(2, 2, texels), "png"));
  RenderSettings settings;
  settings.frame.msaa = 1;
  settings.frame.precision = Precision::rgba32f;
  Renderer renderer(BackendKind::automatic, 0);
  const Image image = renderer.render(scene, settings);
  int compared = 0;
  double worst = 0.0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::optional<glm::ivec3> code = orm_code_at(setup, orm, width, height, x, y, 2.0);
      if (!code) continue;
      const OrmExpectation expected =
          expected_orm_radiance(setup, orm, plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5), *code);
      const float* actual = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        // The point light's budget, plus the lobe's: its relative error is about the shininess times the float
        // error of the cosine (~4e-7).
        const double bound = 5e-5 * expected.radiance[c] + expected.shininess * 4e-7 * expected.highlight[c];
        const double error = std::abs(actual[c] - expected.radiance[c]);
        worst = std::max(worst, error / bound);
        ASSERT_LE(error, bound) << "pixel (" << x << ", " << y << ") channel " << c << " codes " << code->x << " "
                                << code->y << " " << code->z << ": expected " << expected.radiance[c] << ", rendered "
                                << actual[c];
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, width * height / 2);
  std::printf("metallic-roughness and occlusion: %d pixels compared, worst error %.2f of its bound\n", compared, worst);
}

// The normal-mapped plane (analytic_plane.h): a constant normal texture tilts N by a known angle, with the frame
// from derivatives, from a file tangent of either handedness, and at half the scale.
TEST(Analytic, NormalTextureTiltsTheNormalByItsTexel) {
  const PlaneSetup setup;
  const int width = 160, height = 120;
  struct Case {
    const char* label;
    NormalMappedPlane plane;
  };
  NormalMappedPlane derived, tangent_minus, tangent_plus, half, mirrored, back;
  tangent_minus.tangent_w = -1.0;
  tangent_plus.tangent_w = 1.0;
  half.scale = 0.5;
  mirrored.mirrored_u = true;
  back.back_face = true;
  const Case cases[] = {{"a double-sided back face: the mapped normal reversed", back},
                        {"frame from derivatives", derived},
                        {"file tangent, w = -1 (the same frame)", tangent_minus},
                        {"file tangent, w = +1 (mirrored: B = +y)", tangent_plus},
                        {"scale 0.5", half},
                        {"UVs mirrored in u: T = -x from the derivatives", mirrored}};
  Renderer renderer(BackendKind::automatic, 0);
  RenderSettings settings;
  settings.frame.msaa = 1;
  settings.frame.precision = Precision::rgba32f;
  const double tan_half = std::tan(glm::radians(setup.fov_y_deg) / 2.0);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.label);
    const std::vector<glm::vec4> texels(4, glm::vec4(normal_texel_value(c.plane)));
    const Scene scene = normal_mapped_plane_scene(setup, c.plane, width, height,
                                                  test::encoded_image(test::texel_image(2, 2, texels), "png"));
    const Image image = renderer.render(scene, settings);
    const glm::dvec3 normal = mapped_plane_normal(c.plane);
    int compared = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const glm::dvec3 p = plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5);
        const double margin = 2.0 * setup.camera.z * tan_half * 2.0 / height;
        if (std::abs(p.x) > setup.half_size - margin || std::abs(p.y) > setup.half_size - margin) continue;
        const PhongExpectation expected = expected_radiance_with_normal(setup, p, normal);
        const float* actual = image.pixel(x, y);
        for (int c2 = 0; c2 < 3; ++c2) {
          // The point light's budget, plus the float error of the mapped normal (a few ulp of each of its terms)
          // in the diffuse cosine and, s times over, in the lobe.
          const double bound = 1e-4 * expected.radiance[c2] + setup.shininess * 2e-6 * expected.highlight[c2];
          ASSERT_LE(std::abs(actual[c2] - expected.radiance[c2]), bound)
              << "pixel (" << x << ", " << y << ") channel " << c2 << ": expected " << expected.radiance[c2]
              << ", rendered " << actual[c2];
        }
        ++compared;
      }
    }
    EXPECT_GT(compared, width * height / 2);
  }
}

}  // namespace
}  // namespace glint
