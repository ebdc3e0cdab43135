#include "renderer/image/resample.h"

#include <gtest/gtest.h>

namespace glint {
namespace {

TEST(Resample, EachPixelIsTheMeanOfItsBlock) {
  Image image(4, 2);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = static_cast<float>(i);
  const Image half = box_filter_down(image, 2);
  ASSERT_EQ(half.width, 2);
  ASSERT_EQ(half.height, 1);
  // Pixel (0, 0) averages pixels (0, 0), (1, 0), (0, 1), (1, 1): values 0, 4, 16, 20 in channel 0.
  for (int c = 0; c < 4; ++c) {
    EXPECT_FLOAT_EQ(half.pixel(0, 0)[c], (0 + 4 + 16 + 20) / 4.0f + static_cast<float>(c));
    EXPECT_FLOAT_EQ(half.pixel(1, 0)[c], (8 + 12 + 24 + 28) / 4.0f + static_cast<float>(c));
  }
}

TEST(Resample, FactorOneIsTheImageItself) {
  Image image(3, 3);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = 0.5f * static_cast<float>(i);
  EXPECT_EQ(box_filter_down(image, 1).rgba, image.rgba);
}

TEST(Resample, AConstantBlockStaysExactlyConstant) {
  Image image(16, 16);
  std::fill(image.rgba.begin(), image.rgba.end(), 0.1f);
  for (float value : box_filter_down(image, 16).rgba) EXPECT_EQ(value, 0.1f);
}

}  // namespace
}  // namespace glint
