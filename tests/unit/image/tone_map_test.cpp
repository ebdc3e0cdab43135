// The tone maps (image/tone_map.h) against their published formulas, written here in the publications' own form,
// at points across their range: 0, the knees, 1, 10^4 and the largest finite half; and as write_image applies them.
#include "renderer/image/tone_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "renderer/image/color.h"
#include "tests/unit/image/image_io_test_support.h"

namespace glint {
namespace {

constexpr double largest_half = 65504.0;

// Narkowicz 2015, "ACES Filmic Tone Mapping Curve": saturate((x*(a*x+b))/(x*(c*x+d)+e)).
double published_aces(double x) {
  const double a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14;
  return std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0, 1.0);
}

// KhronosGroup/ToneMapping, PBR_Neutral/pbrNeutral.glsl, transcribed line by line (GLSL's mix(a, b, t) written out):
// a different arrangement from glint's, which follows the specification's equations.
glm::dvec3 published_khronos_neutral(glm::dvec3 color) {
  const double start_compression = 0.8 - 0.04;
  const double desaturation = 0.15;
  const double x = std::min(color.x, std::min(color.y, color.z));
  const double offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  color -= offset;
  const double peak = std::max(color.x, std::max(color.y, color.z));
  if (peak < start_compression) return color;
  const double d = 1.0 - start_compression;
  const double new_peak = 1.0 - d * d / (peak + d - start_compression);
  color *= new_peak / peak;
  const double g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
  return color * (1.0 - g) + glm::dvec3(new_peak) * g;
}

std::vector<double> sample_points() {
  std::vector<double> points{0.0, 1e-6, 0.01, 0.0799, 0.08, 0.0801, 0.5, 0.76, 0.8, 1.0, 2.0, 10.0, 1e4, largest_half};
  for (double v = 1e-4; v < 1e5; v *= 1.37) points.push_back(v);
  return points;
}

TEST(ToneMap, ReinhardIsCOverOnePlusC) {
  for (const double v : sample_points()) {
    const glm::dvec3 mapped = tone_mapped(ToneMap::reinhard, glm::dvec3(v, 0.5 * v, 2.0 * v));
    EXPECT_DOUBLE_EQ(mapped.x, v / (1.0 + v)) << v;
    EXPECT_DOUBLE_EQ(mapped.y, 0.5 * v / (1.0 + 0.5 * v)) << v;
    EXPECT_DOUBLE_EQ(mapped.z, 2.0 * v / (1.0 + 2.0 * v)) << v;
  }
  EXPECT_EQ(tone_mapped(ToneMap::reinhard, glm::dvec3(1.0)).x, 0.5);
  EXPECT_NEAR(tone_mapped(ToneMap::reinhard, glm::dvec3(largest_half)).x, 1.0, 2e-5);
}

TEST(ToneMap, AcesIsNarkowiczsFit) {
  for (const double v : sample_points()) {
    EXPECT_DOUBLE_EQ(tone_mapped(ToneMap::aces, glm::dvec3(v)).x, published_aces(v)) << v;
  }
  EXPECT_EQ(tone_mapped(ToneMap::aces, glm::dvec3(0.0)).x, 0.0);
  EXPECT_NEAR(tone_mapped(ToneMap::aces, glm::dvec3(1.0)).x, 2.54 / 3.16, 1e-15);  // (2.51 + 0.03) / (2.43 + 0.73)
  EXPECT_EQ(tone_mapped(ToneMap::aces, glm::dvec3(1e4)).x, 1.0) << "saturates: the fit tends to 2.51 / 2.43";
  EXPECT_EQ(tone_mapped(ToneMap::aces, glm::dvec3(largest_half)).x, 1.0);
}

TEST(ToneMap, KhronosNeutralIsThePublishedOperator) {
  for (const double v : sample_points()) {
    for (const glm::dvec3& colour : {glm::dvec3(v), glm::dvec3(v, 0.3 * v, 0.05 * v), glm::dvec3(0.02, v, 0.5 * v)}) {
      const glm::dvec3 mapped = tone_mapped(ToneMap::khronos_neutral, colour);
      const glm::dvec3 published = published_khronos_neutral(colour);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(mapped[c], published[c], 1e-12 * std::max(1.0, std::abs(published[c])))
            << "(" << colour.x << ", " << colour.y << ", " << colour.z << ") channel " << c;
        EXPECT_GE(mapped[c], 0.0);
        EXPECT_LE(mapped[c], 1.0);
      }
    }
  }
  // Grey 1: the offset is 0.04, the peak 0.96 is compressed to 1 - 0.24^2 / 0.44, and grey stays grey.
  const glm::dvec3 grey = tone_mapped(ToneMap::khronos_neutral, glm::dvec3(1.0));
  EXPECT_NEAR(grey.x, 1.0 - 0.0576 / 0.44, 1e-15);
  EXPECT_EQ(grey.x, grey.y);
  EXPECT_EQ(grey.y, grey.z);
  EXPECT_NEAR(tone_mapped(ToneMap::khronos_neutral, glm::dvec3(0.5)).x, 0.46, 1e-15) << "below the knee: c - 0.04";
  EXPECT_EQ(tone_mapped(ToneMap::khronos_neutral, glm::dvec3(0.0)).x, 0.0);
  EXPECT_NEAR(tone_mapped(ToneMap::khronos_neutral, glm::dvec3(largest_half, 0.0, 0.0)).x, 1.0, 1e-4);
}

TEST(ToneMap, NoneChangesNothingAndNegativeColourIsBlack) {
  const glm::dvec3 colour(-0.5, 0.25, 7.0);
  EXPECT_EQ(tone_mapped(ToneMap::none, colour), colour);
  for (const ToneMap map : {ToneMap::reinhard, ToneMap::aces, ToneMap::khronos_neutral})
    EXPECT_EQ(tone_mapped(map, glm::dvec3(-1.0, -1e30, 0.0)), glm::dvec3(0.0)) << static_cast<int>(map);
}

using image_io_test::ImageIoTest;

// write_image tone-maps the straight colour of display formats after the exposure, before the sRGB curve; the EXR
// keeps the linear values.
TEST_F(ImageIoTest, DisplayOutputsAreToneMappedAndExrStaysLinear) {
  Image image(4, 1);
  const float values[4] = {0.0f, 0.5f, 1.0f, 1e4f};
  for (int x = 0; x < 4; ++x) {
    for (int c = 0; c < 3; ++c) image.pixel(x, 0)[c] = values[x];
    image.pixel(x, 0)[3] = 1.0f;
  }
  EncodeOptions options;
  options.tone_map = ToneMap::aces;
  options.bit_depth = 16;
  options.exposure = 1.0;  // applied first: the tone map sees twice the values
  write_image(image, file("aces.png"), ImageFormat::png, options);
  write_image(image, file("aces.exr"), ImageFormat::exr, options);
  const Image png = read_image(file("aces.png"));
  const Image exr = read_image(file("aces.exr"));
  for (int x = 0; x < 4; ++x) {
    const double expected = std::round(srgb_encode(published_aces(2.0 * values[x])) * 65535.0);
    EXPECT_EQ(std::round(srgb_encode(png.pixel(x, 0)[0]) * 65535.0), expected) << x;
    EXPECT_EQ(exr.pixel(x, 0)[0], 2.0f * values[x]) << "linear, exposed, not tone-mapped (each a half exactly)";
  }
  options.tone_map = ToneMap::none;
  write_image(image, file("none.png"), ImageFormat::png, options);
  EXPECT_EQ(read_image(file("none.png")).pixel(3, 0)[0], 1.0f) << "without a tone map 2 x 10^4 clips";
}

}  // namespace
}  // namespace glint
