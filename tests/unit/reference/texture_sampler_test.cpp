// Texture lookups as OpenGL 4.6 §8.14-8.15 define them: wrap modes, nearest and linear filters, the level of detail
// and the blend between mip levels, with texels decoded by the exact sRGB curve.
#include "renderer/reference/texture_sampler.h"

#include <gtest/gtest.h>

#include "renderer/image/color.h"

namespace glint::reference {
namespace {

// A level whose red channel holds code (x + y * width) * step, so every texel is told apart.
Rgba8Image coded_level(int width, int height, int step) {
  Rgba8Image image;
  image.width = width;
  image.height = height;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const auto code = static_cast<unsigned char>(((x + y * width) * step) % 256);
      image.rgba.insert(image.rgba.end(), {code, 0, 0, 255});
    }
  }
  return image;
}

Rgba8Image uniform_level(int size, unsigned char code) {
  Rgba8Image image;
  image.width = image.height = size;
  image.rgba.assign(static_cast<std::size_t>(size * size) * 4, code);
  return image;
}

double decoded(int code) {
  return srgb_decode(code / 255.0);
}

TEST(TextureSampler, WrapModesFollowTheSpecTable) {
  // Size 4: repeat wraps modulo 4, clamp stays at the edge texels, mirrored repeat reflects every period.
  const int expected_repeat[] = {2, 3, 0, 1, 2, 3, 0, 1, 2};
  const int expected_clamp[] = {0, 0, 0, 1, 2, 3, 3, 3, 3};
  const int expected_mirror[] = {1, 0, 0, 1, 2, 3, 3, 2, 1};
  for (int i = -2; i <= 6; ++i) {
    EXPECT_EQ(wrap_texel(i, 4, Wrap::repeat), expected_repeat[i + 2]) << i;
    EXPECT_EQ(wrap_texel(i, 4, Wrap::clamp_to_edge), expected_clamp[i + 2]) << i;
    EXPECT_EQ(wrap_texel(i, 4, Wrap::mirrored_repeat), expected_mirror[i + 2]) << i;
  }
}

TEST(TextureSampler, NearestAndLinearMagnification) {
  Sampler sampler;
  sampler.mipmaps = false;
  sampler.mag = Filter::nearest;
  const TextureSampler nearest({coded_level(4, 4, 10)}, sampler, 0.0);
  const glm::dvec2 tiny(1e-6, 0.0);  // magnified: lambda far below 0
  // Texel (2, 1) spans u in [0.5, 0.75), v in [0.25, 0.5): code (2 + 4) * 10.
  EXPECT_DOUBLE_EQ(nearest.sample({0.6, 0.3}, tiny, tiny).x, decoded(60));
  EXPECT_DOUBLE_EQ(nearest.sample({0.6, 0.3}, tiny, tiny).w, 1.0);

  sampler.mag = Filter::linear;
  const TextureSampler linear({coded_level(4, 4, 10)}, sampler, 0.0);
  // At a texel centre, that texel alone; midway between two, their decoded mean (filtering after decoding).
  EXPECT_DOUBLE_EQ(linear.sample({2.5 / 4, 1.5 / 4}, tiny, tiny).x, decoded(60));
  EXPECT_NEAR(linear.sample({3.0 / 4, 1.5 / 4}, tiny, tiny).x, 0.5 * (decoded(60) + decoded(70)), 1e-15);
  // Across the repeat seam: texel 3 and texel 0 of row 0.
  EXPECT_NEAR(linear.sample({0.0, 0.5 / 4}, tiny, tiny).x, 0.5 * (decoded(30) + decoded(0)), 1e-15);
}

TEST(TextureSampler, LevelOfDetailIsLog2OfTheLongerFootprintAxisPlusBias) {
  Sampler sampler;
  const TextureSampler texture({uniform_level(8, 0)}, sampler, 0.0);
  // One texel per step along x, a quarter along y: rho = 1 texel.
  EXPECT_DOUBLE_EQ(texture.level_of_detail({1.0 / 8, 0.0}, {0.0, 0.25 / 8}), 0.0);
  // 4 texels along the diagonal of a step: rho = 4 * sqrt(2)... as the exact length, not an approximation.
  EXPECT_DOUBLE_EQ(texture.level_of_detail({4.0 / 8, 4.0 / 8}, {0.0, 0.0}), std::log2(4.0 * std::sqrt(2.0)));
  const TextureSampler biased({uniform_level(8, 0)}, sampler, -0.5);
  EXPECT_DOUBLE_EQ(biased.level_of_detail({2.0 / 8, 0.0}, {0.0, 0.0}), 0.5);
}

TEST(TextureSampler, TrilinearBlendsTheTwoLevelsAroundLambda) {
  Sampler sampler;  // linear, mipmapped, linear between levels
  const std::vector<Rgba8Image> levels = {uniform_level(4, 200), uniform_level(2, 100), uniform_level(1, 0)};
  const TextureSampler texture(levels, sampler, 0.0);
  const auto at_lambda = [&](double lambda) {
    const glm::dvec2 step(std::exp2(lambda) / 4.0, 0.0);
    return texture.sample({0.3, 0.7}, step, glm::dvec2(0.0)).x;
  };
  EXPECT_DOUBLE_EQ(at_lambda(-1.0), decoded(200)) << "magnified: level 0";
  EXPECT_NEAR(at_lambda(0.25), 0.75 * decoded(200) + 0.25 * decoded(100), 1e-15);
  EXPECT_NEAR(at_lambda(1.5), 0.5 * decoded(100) + 0.5 * decoded(0), 1e-15);
  EXPECT_DOUBLE_EQ(at_lambda(5.0), decoded(0)) << "beyond the last level: the last level";

  sampler.mip_filter = Filter::nearest;
  const TextureSampler nearest_level(levels, sampler, 0.0);
  const auto level_at = [&](double lambda) {
    const glm::dvec2 step(std::exp2(lambda) / 4.0, 0.0);
    return nearest_level.sample({0.3, 0.7}, step, glm::dvec2(0.0)).x;
  };
  EXPECT_DOUBLE_EQ(level_at(0.4), decoded(200)) << "lambda <= 1/2: level 0";
  EXPECT_DOUBLE_EQ(level_at(0.6), decoded(100)) << "ceil(lambda + 1/2) - 1 = 1";
  EXPECT_DOUBLE_EQ(level_at(1.6), decoded(0));
}

}  // namespace
}  // namespace glint::reference
