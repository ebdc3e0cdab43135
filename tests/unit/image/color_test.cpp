#include "renderer/image/color.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace glint {
namespace {

int to_code8(double encoded) {
  return static_cast<int>(std::floor(encoded * 255.0 + 0.5));
}

TEST(ColorSrgb, EveryEightBitCodeRoundTrips) {
  for (int code = 0; code <= 255; ++code) {
    const double encoded = code / 255.0;
    const double again = srgb_encode(srgb_decode(encoded));
    EXPECT_NEAR(again, encoded, 1e-12) << "code " << code;
    EXPECT_EQ(to_code8(again), code);
  }
}

TEST(ColorSrgb, DecodeOfEncodeIsTheIdentityOverASweep) {
  constexpr int steps = 100000;
  double previous = -1.0;
  for (int i = 0; i <= steps; ++i) {
    const double linear = static_cast<double>(i) / steps;
    const double encoded = srgb_encode(linear);
    EXPECT_NEAR(srgb_decode(encoded), linear, 1e-12 + 1e-12 * linear) << "linear " << linear;
    EXPECT_GT(encoded, previous) << "encode must be strictly increasing, at " << linear;
    previous = encoded;
  }
}

TEST(ColorSrgb, KnownValues) {
  EXPECT_NEAR(srgb_encode(0.0031308), 0.040449936, 1e-12);  // the knee: 12.92 * 0.0031308
  EXPECT_NEAR(srgb_encode(0.18), 0.461356129500, 1e-10);    // middle grey
  EXPECT_NEAR(srgb_encode(0.5), 0.735356983052, 1e-10);
  EXPECT_NEAR(srgb_decode(0.5), 0.214041140482, 1e-10);
  EXPECT_NEAR(srgb_decode(0.04045), 0.04045 / 12.92, 1e-15);
  EXPECT_EQ(srgb_encode(0.0), 0.0);
  EXPECT_EQ(srgb_decode(0.0), 0.0);
  // Exactly 1, although 1.055 - 0.055 is not in double: white must encode to 255 and 65535.
  EXPECT_EQ(srgb_encode(1.0), 1.0);
  EXPECT_EQ(srgb_decode(1.0), 1.0);
}

TEST(ColorSrgb, IsContinuousAtTheKnee) {
  const double knee = 0.0031308;
  const double above = std::nextafter(knee, 1.0);
  EXPECT_LT(std::abs(srgb_encode(above) - srgb_encode(knee)), 1e-7);  // the standard's own constants leave 3e-8
  const double encoded_knee = 0.04045;
  EXPECT_LT(std::abs(srgb_decode(std::nextafter(encoded_knee, 1.0)) - srgb_decode(encoded_knee)), 1e-8);
}

TEST(ColorSrgb, ClampsOutOfRangeAndNaN) {
  EXPECT_EQ(srgb_encode(-0.5), 0.0);
  EXPECT_EQ(srgb_encode(7.0), 1.0);
  EXPECT_EQ(srgb_decode(-0.5), 0.0);
  EXPECT_EQ(srgb_decode(1.5), 1.0);
  EXPECT_EQ(srgb_encode(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(srgb_encode(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(gamma_encode(-1.0, 2.2), 0.0);
  EXPECT_EQ(gamma_encode(3.0, 2.2), 1.0);
}

TEST(ColorGamma, RoundTrips) {
  for (const double gamma : {1.0, 1.8, 2.2, 2.4}) {
    for (int i = 0; i <= 1000; ++i) {
      const double linear = i / 1000.0;
      EXPECT_NEAR(gamma_decode(gamma_encode(linear, gamma), gamma), linear, 1e-12) << "gamma " << gamma;
    }
    for (int code = 0; code <= 255; ++code)
      EXPECT_EQ(to_code8(gamma_encode(gamma_decode(code / 255.0, gamma), gamma)), code) << "gamma " << gamma;
  }
  EXPECT_NEAR(gamma_encode(0.5, 2.2), std::pow(0.5, 1.0 / 2.2), 1e-15);
  EXPECT_EQ(gamma_encode(0.25, 1.0), 0.25);
}

// docs/dev/numerics.md, "Colour curves": the exact curve and pow(x, 1/2.2) differ by up to 8.5 levels at 8 bits, near
// linear 0.002, and 215 of the 256 codes change when decoded exactly and re-encoded with the gamma-2.2 curve.
TEST(ColorSrgb, DiffersFromGamma22ByUpToEightAndAHalfLevels) {
  double largest = 0.0;
  double where = 0.0;
  for (int i = 0; i <= 1000000; ++i) {
    const double linear = i / 1e6;
    const double difference = std::abs(srgb_encode(linear) - gamma_encode(linear, 2.2)) * 255.0;
    if (difference > largest) {
      largest = difference;
      where = linear;
    }
  }
  EXPECT_GT(largest, 8.0);
  EXPECT_LT(largest, 9.0);
  EXPECT_NEAR(where, 0.002, 0.001);

  int changed = 0;
  for (int code = 0; code <= 255; ++code)
    changed += to_code8(gamma_encode(srgb_decode(code / 255.0), 2.2)) != code ? 1 : 0;
  EXPECT_EQ(changed, 215);
}

}  // namespace
}  // namespace glint
