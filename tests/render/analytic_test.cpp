// The analytic test (docs/coding-style.md, "Tests"): a plane facing the camera under one point light has a closed-form
// value at every pixel centre. The GPU's float EXR must match a double-precision evaluation of the very
// same equations (docs/shading.md, "The Phong model") there, which catches what a golden image would bless.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/glm.hpp>

#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "tests/render/analytic_plane.h"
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

}  // namespace
}  // namespace glint
