#include "renderer/render/covered_pixels.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace glint {
namespace {

constexpr int m = covered_pixels_margin;

TEST(CoveredPixels, AnOrthographicBoxCoversItsProjectionAndTheMargin) {
  // NDC [-1, 1]^2 onto 100 x 50: the box [-0.5, 0.5] x [0, 0.5] spans x 25..75, y 25..37.5.
  const PixelRect rect = pixels_reached({-0.5, 0.0, -1.0}, {0.5, 0.5, 1.0}, glm::dmat4(1.0), 100, 50);
  EXPECT_EQ(rect.x0, 25 - m);
  EXPECT_EQ(rect.x1, 75 + m);
  EXPECT_EQ(rect.y0, 25 - m);
  EXPECT_EQ(rect.y1, 38 + m);  // 37.5 rounded up
  EXPECT_EQ(rect.width(), 50 + 2 * m);
}

TEST(CoveredPixels, ItStaysInsideTheViewportAndIsEmptyBeyondIt) {
  const PixelRect clipped = pixels_reached({0.5, -3.0, 0.0}, {3.0, 3.0, 0.0}, glm::dmat4(1.0), 100, 100);
  EXPECT_EQ(clipped.x0, 75 - m);
  EXPECT_EQ(clipped.x1, 100);
  EXPECT_EQ(clipped.y0, 0);
  EXPECT_EQ(clipped.y1, 100);
  EXPECT_TRUE(pixels_reached({2.0, 2.0, 0.0}, {3.0, 3.0, 0.0}, glm::dmat4(1.0), 100, 100).empty());
}

TEST(CoveredPixels, APerspectiveBoxIsHeldByItsCornersProjections) {
  const glm::dmat4 projection = glm::perspective(glm::radians(90.0), 1.0, 0.1, 100.0);
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0), glm::dvec3(0, 1, 0));
  const glm::dmat4 clip_from_model = projection * view;
  const glm::dvec3 low(-1.0, -1.0, -1.0), high(1.0, 1.0, 1.0);
  const PixelRect rect = pixels_reached(low, high, clip_from_model, 200, 200);
  ASSERT_FALSE(rect.empty());
  // Every point of the box, sampled on a grid, projects inside the rectangle.
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      for (int k = 0; k <= 10; ++k) {
        const glm::dvec4 clip = clip_from_model * glm::dvec4(glm::mix(low, high, glm::dvec3(i, j, k) / 10.0), 1.0);
        const double x = (clip.x / clip.w + 1.0) * 100.0, y = (clip.y / clip.w + 1.0) * 100.0;
        EXPECT_GE(x, rect.x0 + m);
        EXPECT_LE(x, rect.x1 - m);
        EXPECT_GE(y, rect.y0 + m);
        EXPECT_LE(y, rect.y1 - m);
      }
    }
  }
  // The nearer face (z = 1, at distance 4) is the widest: tan 45 * 4 = 4 units is half the view, so 1 unit 25 px.
  EXPECT_EQ(rect.x0, 75 - m);
  EXPECT_EQ(rect.x1, 125 + m);
}

TEST(CoveredPixels, ACornerAtOrBehindTheEyeTakesTheWholeViewport) {
  const glm::dmat4 projection = glm::perspective(glm::radians(60.0), 1.0, 0.1, 100.0);
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0, 0, 0.5), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0));
  const PixelRect rect = pixels_reached({-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}, projection * view, 64, 48);
  EXPECT_EQ(rect.x0, 0);
  EXPECT_EQ(rect.y0, 0);
  EXPECT_EQ(rect.x1, 64);
  EXPECT_EQ(rect.y1, 48);
  const double huge = std::numeric_limits<double>::infinity();
  EXPECT_EQ(pixels_reached({0, 0, 0}, {huge, 1, 1}, glm::dmat4(1.0), 64, 48).width(), 64) << "not finite";
}

TEST(CoveredPixels, ABoxBehindTheEyeOrBeyondASideIsNotSeen) {
  const glm::dmat4 projection = glm::perspective(glm::radians(60.0), 1.0, 0.1, 100.0);
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0, 0, 10), glm::dvec3(0, 1, 0));
  EXPECT_TRUE(pixels_reached({-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}, projection * view, 64, 48).empty()) << "behind";
  const glm::dmat4 ahead = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0));
  // Far to the left, and with corners behind the eye too: still wholly outside x = -w.
  EXPECT_TRUE(pixels_reached({-60.0, -1.0, -1.0}, {-50.0, 1.0, 8.0}, projection * ahead, 64, 48).empty());
}

TEST(CoveredPixels, UnitedHoldsBothAndIgnoresTheEmpty) {
  const PixelRect a{10, 20, 30, 40}, b{25, 5, 60, 35};
  const PixelRect both = united(a, b);
  EXPECT_EQ(both.x0, 10);
  EXPECT_EQ(both.y0, 5);
  EXPECT_EQ(both.x1, 60);
  EXPECT_EQ(both.y1, 40);
  EXPECT_EQ(united(PixelRect{}, a).x1, 30);
  EXPECT_EQ(united(a, PixelRect{}).y0, 20);
  EXPECT_TRUE(united(PixelRect{}, PixelRect{}).empty());
}

}  // namespace
}  // namespace glint
