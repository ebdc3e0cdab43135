#include "renderer/image/mipmap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "renderer/image/color.h"

namespace glint {
namespace {

Rgba8Image checker(int width, int height) {
  Rgba8Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  std::size_t offset = 0;  // row by row, four bytes a texel
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x, offset += 4) {
      unsigned char* texel = &image.rgba[offset];
      const unsigned char value = (x + y) % 2 ? 255 : 0;
      texel[0] = texel[1] = texel[2] = value;
      texel[3] = 255;
    }
  }
  return image;
}

TEST(Mipmap, ChainEndsAtOneByOneWithGlSizes) {
  const std::vector<Rgba8Image> chain = build_mip_chain(checker(211, 64));
  ASSERT_EQ(chain.size(), 8u);  // 211 -> 105 -> 52 -> 26 -> 13 -> 6 -> 3 -> 1
  EXPECT_EQ(chain[1].width, 105);
  EXPECT_EQ(chain[1].height, 32);
  EXPECT_EQ(chain.back().width, 1);
  EXPECT_EQ(chain.back().height, 1);
}

TEST(Mipmap, AveragesInLinearLight) {
  // Black and white texels average to linear 0.5, which is sRGB code 188, not the naive 128.
  const std::vector<Rgba8Image> chain = build_mip_chain(checker(2, 2));
  ASSERT_EQ(chain.size(), 2u);
  const int expected = static_cast<int>(std::lround(srgb_encode(0.5) * 255.0));
  EXPECT_EQ(expected, 188);
  EXPECT_EQ(chain[1].rgba[0], expected);
  EXPECT_EQ(chain[1].rgba[3], 255);
}

TEST(Mipmap, OddSizesKeepEveryTexel) {
  // A 3x1 row white-white-black halves to one texel covering all three: 2/3 linear.
  Rgba8Image row;
  row.width = 3;
  row.height = 1;
  row.rgba = {255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255};
  const std::vector<Rgba8Image> chain = build_mip_chain(row);
  ASSERT_EQ(chain.size(), 2u);
  EXPECT_EQ(chain[1].rgba[0], static_cast<int>(std::lround(srgb_encode(2.0 / 3.0) * 255.0)));
}

TEST(Mipmap, TableEncodingIsTheExactCurve) {
  const auto exact = [](double linear) {
    return static_cast<int>(std::lround(std::clamp(srgb_encode(linear), 0.0, 1.0) * 255.0));
  };
  int mismatches = 0;
  for (int i = -1000; i <= 1'001'000; ++i) {  // a dense sweep, a little beyond [0, 1] at both ends
    const double linear = i / 1e6;
    mismatches += mip_encode(linear) != exact(linear);
  }
  // Every code's boundary and a few ulps either side, where a table built from the inverse would be off by one.
  for (int code = 1; code <= 255; ++code) {
    double linear = srgb_decode((code - 0.5) / 255.0);
    for (int step = 0; step < 8; ++step) linear = std::nextafter(linear, -1.0);
    for (int step = 0; step < 16; ++step, linear = std::nextafter(linear, 2.0))
      mismatches += mip_encode(linear) != exact(linear);
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace glint
