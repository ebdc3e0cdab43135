#include "renderer/compare/image_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "renderer/image/color.h"

// No published LDR-FLIP values for a synthetic input were found (NVlabs/flip's tests compare whole error
// maps of photographs), so the FLIP tests pin what the paper fixes analytically: 0 for identical images,
// exactly 1 for the green/blue pair that defines cmax, hand-computed values for black/white and for the
// feature term beside a step, the filter support that the paper's radii imply, symmetry, where feature
// errors must appear; and they compare every map with a slow, direct 2D implementation written here.

namespace glint {
namespace {

std::size_t index(int w, int x, int y) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
}

DisplayImage constant(int w, int h, float r, float g, float b) {
  DisplayImage img{w, h, {}};
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * static_cast<std::size_t>(h); ++i)
    img.rgb.insert(img.rgb.end(), {r, g, b});
  return img;
}

void set_pixel(DisplayImage& img, int x, int y, float r, float g, float b) {
  float* p = img.rgb.data() + 3 * index(img.width, x, y);
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

// A seeded, platform-independent noise value in [-1, 1] (a 32-bit integer hash), so that the inputs are the
// same on every machine and standard library.
double noise(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
  std::uint32_t v = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  v ^= v >> 16;
  v *= 0x7feb352du;
  v ^= v >> 15;
  v *= 0x846ca68bu;
  v ^= v >> 16;
  return static_cast<double>(v) / 4294967295.0 * 2.0 - 1.0;
}

// A smooth colour ramp in [0.3, 0.7] with an amplitude of noise added; never clamped for amplitude <= 0.3.
DisplayImage textured(int w, int h, double noise_amplitude, std::uint32_t seed) {
  DisplayImage img{w, h, std::vector<float>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (std::uint32_t c = 0; c < 3; ++c) {
        const double base = 0.3 + 0.4 * (0.5 + 0.5 * std::sin(0.11 * x + 0.07 * y + 2.0 * c));
        img.rgb[3 * index(w, x, y) + c] = static_cast<float>(
            base + noise_amplitude * noise(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), seed * 3 + c));
      }
  return img;
}

DisplayImage random_colors(int w, int h, std::uint32_t seed) {
  DisplayImage img{w, h, std::vector<float>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (std::uint32_t c = 0; c < 3; ++c)
        img.rgb[3 * index(w, x, y) + c] = static_cast<float>(
            0.5 + 0.5 * noise(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), seed * 3 + c));
  return img;
}

// ---------------------------------------------------------------------------------------------------------

TEST(ImageMetricsToDisplay, TakesPremultipliedColourClampsAndEncodes) {
  Image linear(3, 1);
  const std::array<float, 12> values = {0.18f, 0.5f,  1.0f,
                                        1.0f,  // opaque
                                        0.5f,  0.5f,  0.125f,
                                        0.5f,  // half covered: straight (1, 1, 0.25) premultiplied
                                        2.0f,  -1.0f, std::numeric_limits<float>::quiet_NaN(),
                                        1.0f};  // out of range
  std::copy(values.begin(), values.end(), linear.rgba.begin());
  const DisplayImage d = to_display(linear);
  ASSERT_EQ(d.width, 3);
  ASSERT_EQ(d.height, 1);
  ASSERT_EQ(d.rgb.size(), 9u);
  EXPECT_FLOAT_EQ(d.rgb[0], static_cast<float>(srgb_encode(0.18)));
  EXPECT_FLOAT_EQ(d.rgb[1], static_cast<float>(srgb_encode(0.5)));
  EXPECT_EQ(d.rgb[2], 1.0f);
  EXPECT_FLOAT_EQ(d.rgb[3], static_cast<float>(srgb_encode(0.5)));  // white over black at half coverage
  EXPECT_FLOAT_EQ(d.rgb[5], static_cast<float>(srgb_encode(0.125)));
  EXPECT_EQ(d.rgb[6], 1.0f);
  EXPECT_EQ(d.rgb[7], 0.0f);
  EXPECT_EQ(d.rgb[8], 0.0f);
}

// ---------------------------------------------------------------------------------------------------------
// SSIM

constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;

double luminance_term(double a, double b) {
  return (2.0 * a * b + kC1) / (a * a + b * b + kC1);
}

TEST(ImageMetricsSsim, IdenticalImagesGiveExactlyOne) {
  const DisplayImage a = textured(37, 23, 0.2, 1);
  const SsimResult s = ssim(a, a);
  EXPECT_EQ(s.mean, 1.0);
  ASSERT_EQ(s.map.size(), 37u * 23u);
  for (const float v : s.map) ASSERT_EQ(v, 1.0f);
}

TEST(ImageMetricsSsim, ConstantImagesFollowTheLuminanceTermAtEveryPixel) {
  // Flat images have zero variance and covariance, so the contrast-structure factor is C2 / C2 = 1 and
  // only (2ab + C1) / (a^2 + b^2 + C1) is left. The window sums differ from 1 by rounding only (1e-16),
  // leaving variances of ~1e-17 against C2 = 9e-4: 1e-9 is generous for the double mean, and the float
  // map adds its own rounding of 6e-8.
  const std::array<std::array<double, 2>, 5> pairs = {{{0.2, 0.7}, {0.5, 0.51}, {0.0, 1.0}, {0.9, 0.1}, {0.0, 0.0}}};
  for (const auto& [va, vb] : pairs) {
    const DisplayImage a = constant(13, 9, static_cast<float>(va), static_cast<float>(va), static_cast<float>(va));
    const DisplayImage b = constant(13, 9, static_cast<float>(vb), static_cast<float>(vb), static_cast<float>(vb));
    // Luma of a grey: the coefficients sum to 1; the float inputs are what the module sees.
    const double la = static_cast<double>(static_cast<float>(va)), lb = static_cast<double>(static_cast<float>(vb));
    const double expected = luminance_term(la, lb);
    const SsimResult s = ssim(a, b);
    EXPECT_NEAR(s.mean, expected, 1e-9) << va << " vs " << vb;
    for (const float v : s.map) ASSERT_NEAR(v, expected, 2e-7) << va << " vs " << vb;
  }
  // A coloured pair: the luma weights are part of the definition.
  const DisplayImage a = constant(6, 6, 0.1f, 0.5f, 0.9f), b = constant(6, 6, 0.3f, 0.3f, 0.3f);
  const auto d = [](float v) { return static_cast<double>(v); };
  const double la = 0.2126 * d(0.1f) + 0.7152 * d(0.5f) + 0.0722 * d(0.9f), lb = d(0.3f);
  EXPECT_NEAR(ssim(a, b).mean, luminance_term(la, lb), 1e-9);
}

TEST(ImageMetricsSsim, TwoPixelImageMatchesAHandComputation) {
  // In a 2x1 image each pixel's clipped window holds itself (weight 1) and its neighbour (exp(-1 / (2 *
  // 1.5^2))), renormalised; the means, variances and covariance follow by hand, and with them the full
  // formula, contrast-structure term and C2 included.
  const double a0 = 0.2, a1 = 0.6, b0 = 0.3, b1 = 0.4;
  DisplayImage a = constant(2, 1, 0, 0, 0), b = constant(2, 1, 0, 0, 0);
  set_pixel(a, 0, 0, static_cast<float>(a0), static_cast<float>(a0), static_cast<float>(a0));
  set_pixel(a, 1, 0, static_cast<float>(a1), static_cast<float>(a1), static_cast<float>(a1));
  set_pixel(b, 0, 0, static_cast<float>(b0), static_cast<float>(b0), static_cast<float>(b0));
  set_pixel(b, 1, 0, static_cast<float>(b1), static_cast<float>(b1), static_cast<float>(b1));
  const auto f = [](double v) { return static_cast<double>(static_cast<float>(v)); };  // what the module reads
  const double neighbour = std::exp(-1.0 / 4.5), p = 1.0 / (1.0 + neighbour), q = neighbour / (1.0 + neighbour);
  double expected_mean = 0.0;
  for (int x = 0; x < 2; ++x) {
    const double sa = f(x == 0 ? a0 : a1), oa = f(x == 0 ? a1 : a0), sb = f(x == 0 ? b0 : b1), ob = f(x == 0 ? b1 : b0);
    const double mu_a = p * sa + q * oa, mu_b = p * sb + q * ob;
    const double var_a = p * (sa - mu_a) * (sa - mu_a) + q * (oa - mu_a) * (oa - mu_a);
    const double var_b = p * (sb - mu_b) * (sb - mu_b) + q * (ob - mu_b) * (ob - mu_b);
    const double cov = p * (sa - mu_a) * (sb - mu_b) + q * (oa - mu_a) * (ob - mu_b);
    const double expected =
        (2 * mu_a * mu_b + kC1) * (2 * cov + kC2) / ((mu_a * mu_a + mu_b * mu_b + kC1) * (var_a + var_b + kC2));
    EXPECT_NEAR(ssim(a, b).map[static_cast<std::size_t>(x)], expected, 1e-6) << "pixel " << x;
    expected_mean += expected / 2;
  }
  EXPECT_NEAR(ssim(a, b).mean, expected_mean, 1e-9);
}

TEST(ImageMetricsSsim, IsSymmetric) {
  const DisplayImage a = textured(40, 30, 0.1, 2), b = textured(40, 30, 0.1, 3);
  const SsimResult ab = ssim(a, b), ba = ssim(b, a);
  EXPECT_DOUBLE_EQ(ab.mean, ba.mean);
  EXPECT_LT(ab.mean, 0.99);  // the pair must actually differ for the symmetry to mean anything
  for (std::size_t i = 0; i < ab.map.size(); ++i) ASSERT_FLOAT_EQ(ab.map[i], ba.map[i]) << "pixel " << i;
}

TEST(ImageMetricsSsim, FallsMonotonicallyWithNoiseAmplitude) {
  // One fixed noise pattern at growing amplitude on a clean ramp (inputs stay inside [0,1], no clamping).
  const DisplayImage clean = textured(64, 48, 0.0, 0);
  double previous = 2.0;
  for (const double amplitude : {0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3}) {
    const double s = ssim(clean, textured(64, 48, amplitude, 4)).mean;
    if (amplitude == 0.0) {
      EXPECT_EQ(s, 1.0);
    }
    EXPECT_LT(s, previous) << "amplitude " << amplitude;
    previous = s;
  }
  EXPECT_LT(previous, 0.5);  // heavy noise is a large structural change
}

TEST(ImageMetricsSsim, WorksOnImagesSmallerThanTheWindow) {
  const DisplayImage one_a = constant(1, 1, 0.25f, 0.25f, 0.25f), one_b = constant(1, 1, 0.75f, 0.75f, 0.75f);
  EXPECT_EQ(ssim(one_a, one_a).mean, 1.0);
  const SsimResult one = ssim(one_a, one_b);
  ASSERT_EQ(one.map.size(), 1u);
  EXPECT_NEAR(one.mean, luminance_term(0.25, 0.75), 1e-12);  // a one-pixel window has no variance

  const DisplayImage a = textured(3, 5, 0.2, 5), b = textured(3, 5, 0.2, 6);
  const SsimResult same = ssim(a, a), diff = ssim(a, b);
  EXPECT_EQ(same.mean, 1.0);
  ASSERT_EQ(diff.map.size(), 15u);
  EXPECT_LT(diff.mean, 1.0);
  for (const float v : diff.map) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LE(v, 1.0f);
    EXPECT_GE(v, -1.0f);
  }
  EXPECT_DOUBLE_EQ(diff.mean, ssim(b, a).mean);
}

TEST(ImageMetricsSsim, OneLevelChangeIsNearlyInvisible) {
  const DisplayImage a = textured(64, 64, 0.05, 7);
  DisplayImage b = a;
  b.rgb[3 * index(64, 20, 30) + 1] += 1.0f / 255.0f;
  const SsimResult s = ssim(a, b);
  EXPECT_GT(s.mean, 0.99);
  EXPECT_LT(s.mean, 1.0);  // but seen
  const auto lowest = std::min_element(s.map.begin(), s.map.end()) - s.map.begin();
  EXPECT_EQ(lowest, static_cast<std::ptrdiff_t>(index(64, 20, 30)));
}

// ---------------------------------------------------------------------------------------------------------
// LDR-FLIP

// Written out here again, independently of the module, from the paper's formulas: sRGB primaries to XYZ
// (the exact rational matrix of IEC 61966-2-1, white = the matrix times (1,1,1)), CIELAB, the Hunt
// adjustment a, b *= 0.01 L, HyAB, and the remap with qc 0.7, pc 0.4, pt 0.95.
struct Lab {
  double l, a, b;
};

Lab hunt_lab_of_linear(double r, double g, double b) {
  const double m[3][3] = {{10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0},
                          {2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0},
                          {1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0}};
  double xyz[3], white[3];
  for (int i = 0; i < 3; ++i) {
    xyz[i] = m[i][0] * r + m[i][1] * g + m[i][2] * b;
    white[i] = m[i][0] + m[i][1] + m[i][2];
  }
  const auto f = [](double t) {
    const double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
  };
  const double fx = f(xyz[0] / white[0]), fy = f(xyz[1] / white[1]), fz = f(xyz[2] / white[2]);
  const double l = 116 * fy - 16;
  return {l, l / 100 * 500 * (fx - fy), l / 100 * 200 * (fy - fz)};
}

double hyab(const Lab& p, const Lab& q) {
  return std::abs(p.l - q.l) + std::sqrt((p.a - q.a) * (p.a - q.a) + (p.b - q.b) * (p.b - q.b));
}

double remapped_color_error(double distance) {
  const double cmax = std::pow(hyab(hunt_lab_of_linear(0, 1, 0), hunt_lab_of_linear(0, 0, 1)), 0.7);
  const double d = std::pow(distance, 0.7);
  return d < 0.4 * cmax ? d * 0.95 / (0.4 * cmax) : 0.95 + (d - 0.4 * cmax) / (0.6 * cmax) * 0.05;
}

// The whole of LDR-FLIP once more, written as directly from the paper as possible and with nothing shared
// with the module: 2D kernels instead of separable passes, the inverse matrix written out to 10 decimals,
// clamp-to-edge borders (the reference implementation's rule). Slow, so for small images only.
struct DirectFlip {
  std::vector<double> color, feature, error;
};

DirectFlip direct_flip(const DisplayImage& ref, const DisplayImage& test, double ppd) {
  const double pi = std::numbers::pi;
  const int w = ref.width, h = ref.height;
  const auto at = [&](int x, int y) { return index(w, std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1)); };
  const auto decode = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  const double m[3][3] = {{10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0},
                          {2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0},
                          {1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0}};
  const double inv[3][3] = {{3.2410032330, -1.5373989695, -0.4986158820},
                            {-0.9692242522, 1.8759299837, 0.0415542263},
                            {0.0556394199, -0.2040112061, 1.0571489772}};
  double white[3];
  for (int i = 0; i < 3; ++i) white[i] = m[i][0] + m[i][1] + m[i][2];

  // Per image: YCxCz and relative luminance of every pixel.
  struct Opponent {
    std::vector<std::array<double, 3>> ycxcz;
    std::vector<double> gray;
  };
  const auto opponent = [&](const DisplayImage& img) {
    Opponent o;
    for (std::size_t i = 0; i < img.rgb.size() / 3; ++i) {
      double lin[3], xyz[3];
      for (int c = 0; c < 3; ++c) lin[c] = decode(img.rgb[3 * i + static_cast<std::size_t>(c)]);
      for (int r = 0; r < 3; ++r) xyz[r] = (m[r][0] * lin[0] + m[r][1] * lin[1] + m[r][2] * lin[2]) / white[r];
      o.ycxcz.push_back({116 * xyz[1] - 16, 500 * (xyz[0] - xyz[1]), 200 * (xyz[1] - xyz[2])});
      o.gray.push_back(xyz[1]);
    }
    return o;
  };
  const Opponent o_ref = opponent(ref), o_test = opponent(test);

  // Spatial filters: sum over the CSF terms of a sqrt(pi / b) exp(-pi^2 d^2 / b), d in degrees, each
  // channel's 2D kernel normalised to sum 1; radius three deviations of the widest term.
  const double csf[3][2][2] = {{{1, 0.0047}, {0, 1}}, {{1, 0.0053}, {0, 1}}, {{34.1, 0.04}, {13.5, 0.025}}};
  const int r = static_cast<int>(std::ceil(3 * std::sqrt(0.04 / (2 * pi * pi)) * ppd));
  std::vector<std::array<double, 3>> spatial;
  std::array<double, 3> spatial_sum{};
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      std::array<double, 3> k{};
      const double d2 = (dx * dx + dy * dy) / (ppd * ppd);
      for (int c = 0; c < 3; ++c)
        for (int t = 0; t < 2; ++t)
          k[static_cast<std::size_t>(c)] +=
              csf[c][t][0] * std::sqrt(pi / csf[c][t][1]) * std::exp(-pi * pi * d2 / csf[c][t][1]);
      for (std::size_t c = 0; c < 3; ++c) spatial_sum[c] += k[c];
      spatial.push_back(k);
    }
  // Feature filters: derivatives of a Gaussian, sigma = 0.5 w ppd pixels, positive and negative weights
  // each normalised to magnitude 1 over the 2D kernel.
  const double sigma = 0.5 * 0.082 * ppd;
  const int fr = static_cast<int>(std::ceil(3 * sigma));
  std::vector<std::array<double, 4>> feature_k;  // edge x, edge y, point x, point y
  std::array<double, 4> positive{}, negative{};
  for (int dy = -fr; dy <= fr; ++dy)
    for (int dx = -fr; dx <= fr; ++dx) {
      const double g = std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
      const std::array<double, 4> k = {-dx * g, -dy * g, (dx * dx / (sigma * sigma) - 1) * g,
                                       (dy * dy / (sigma * sigma) - 1) * g};
      for (std::size_t j = 0; j < 4; ++j) (k[j] > 0 ? positive[j] : negative[j]) += std::abs(k[j]);
      feature_k.push_back(k);
    }
  for (auto& k : feature_k)
    for (std::size_t j = 0; j < 4; ++j) k[j] /= k[j] > 0 ? positive[j] : negative[j];

  const auto lab_at = [&](const Opponent& o, int x, int y) {
    std::array<double, 3> f{};
    std::size_t n = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx, ++n)
        for (std::size_t c = 0; c < 3; ++c) f[c] += spatial[n][c] / spatial_sum[c] * o.ycxcz[at(x + dx, y + dy)][c];
    const double yy = (f[0] + 16) / 116,
                 xyz[3] = {(yy + f[1] / 500) * white[0], yy * white[1], (yy - f[2] / 200) * white[2]};
    double lin[3];
    for (int i = 0; i < 3; ++i)
      lin[i] = std::clamp(inv[i][0] * xyz[0] + inv[i][1] * xyz[1] + inv[i][2] * xyz[2], 0.0, 1.0);
    Lab lab = hunt_lab_of_linear(lin[0], lin[1], lin[2]);
    return lab;
  };
  const auto features_at = [&](const Opponent& o, int x, int y) {
    std::array<double, 4> v{};
    std::size_t n = 0;
    for (int dy = -fr; dy <= fr; ++dy)
      for (int dx = -fr; dx <= fr; ++dx, ++n)
        for (std::size_t j = 0; j < 4; ++j) v[j] += feature_k[n][j] * o.gray[at(x + dx, y + dy)];
    return std::array<double, 2>{std::hypot(v[0], v[1]), std::hypot(v[2], v[3])};
  };

  DirectFlip out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double color = remapped_color_error(hyab(lab_at(o_ref, x, y), lab_at(o_test, x, y)));
      const auto fa = features_at(o_ref, x, y), fb = features_at(o_test, x, y);
      const double feature = std::sqrt(std::max(std::abs(fa[0] - fb[0]), std::abs(fa[1] - fb[1])) / std::sqrt(2.0));
      out.color.push_back(color);
      out.feature.push_back(feature);
      out.error.push_back(std::pow(color, 1 - feature));
    }
  return out;
}

TEST(ImageMetricsFlip, MatchesADirect2DImplementationOfThePaper) {
  // Saturated random colours (blurring them leaves the gamut, so the clamp matters), a textured image and
  // a lower ppd (a shorter kernel), all including the borders. The maps are float (rounding 6e-8 near 1);
  // the two double pipelines differ by rounding and by the 10-decimal inverse matrix, far below 1e-6.
  struct Case {
    DisplayImage a, b;
    double ppd;
  };
  DisplayImage saturated = random_colors(23, 17, 11);
  for (float& v : saturated.rgb) v = v > 0.5f ? 1.0f : 0.0f;
  const std::array<Case, 3> cases = {{{saturated, random_colors(23, 17, 12), 67.0206},
                                      {textured(23, 17, 0.2, 13), random_colors(23, 17, 14), 67.0206},
                                      {textured(19, 21, 0.3, 15), textured(19, 21, 0.1, 16), 30.0}}};
  for (const Case& c : cases) {
    const FlipResult f = ldr_flip(c.a, c.b, c.ppd);
    const DirectFlip d = direct_flip(c.a, c.b, c.ppd);
    ASSERT_EQ(f.map.size(), d.error.size());
    for (std::size_t i = 0; i < d.error.size(); ++i) {
      ASSERT_NEAR(f.color_map[i], d.color[i], 1e-6) << "pixel " << i << " ppd " << c.ppd;
      ASSERT_NEAR(f.feature_map[i], d.feature[i], 1e-6) << "pixel " << i << " ppd " << c.ppd;
      ASSERT_NEAR(f.map[i], d.error[i], 1e-6) << "pixel " << i << " ppd " << c.ppd;
    }
  }
}

TEST(ImageMetricsFlip, IdenticalImagesGiveZeroEverywhere) {
  const DisplayImage a = random_colors(31, 17, 1);
  const FlipResult f = ldr_flip(a, a);
  ASSERT_EQ(f.map.size(), 31u * 17u);
  for (const float v : f.map) ASSERT_EQ(v, 0.0f);
  EXPECT_EQ(f.mean, 0.0);
  EXPECT_EQ(f.max, 0.0);
  EXPECT_EQ(f.weighted_median, 0.0);
  EXPECT_EQ(f.weighted_p95, 0.0);
}

TEST(ImageMetricsFlip, StaysWithinTheUnitInterval) {
  const std::array<std::array<DisplayImage, 2>, 3> pairs = {{
      {random_colors(40, 30, 2), random_colors(40, 30, 3)},
      {random_colors(40, 30, 4), constant(40, 30, 0, 0, 0)},
      {constant(40, 30, 0, 1, 0), random_colors(40, 30, 5)},
  }};
  for (const auto& [a, b] : pairs) {
    const FlipResult f = ldr_flip(a, b);
    for (std::size_t i = 0; i < f.map.size(); ++i) {
      ASSERT_GE(f.map[i], 0.0f) << i;
      ASSERT_LE(f.map[i], 1.0f) << i;
      ASSERT_GE(f.feature_map[i], 0.0f) << i;
      ASSERT_LE(f.feature_map[i], 1.0f) << i;
    }
    EXPECT_GT(f.mean, 0.05);
    EXPECT_LE(f.weighted_median, f.weighted_p95);
    EXPECT_LE(f.weighted_p95, f.max);
    EXPECT_EQ(static_cast<double>(f.map[index(40, f.max_x, f.max_y)]), static_cast<double>(static_cast<float>(f.max)));
  }
}

TEST(ImageMetricsFlip, GreenAgainstBlueIsOne) {
  // Green/blue is the pair whose Hunt-adjusted HyAB distance defines cmax, which the remap sends to 1.
  // Flat images: the normalised spatial filters reproduce the colour up to the rounding of their weights
  // (~1e-15), and the feature detectors, whose weights sum to 0, leave ~1e-16 whose square root (qf) is
  // dE_f ~ 1e-8; 1^(1 - dE_f) is 1, so the double result is within ~1e-12 of 1. The map is float (rounding
  // 6e-8), so 1e-6 holds with margin while a 1% error in cmax (a shift of 8e-4) would fail.
  const FlipResult f = ldr_flip(constant(16, 12, 0, 1, 0), constant(16, 12, 0, 0, 1));
  for (std::size_t i = 0; i < f.map.size(); ++i) {
    ASSERT_NEAR(f.map[i], 1.0, 1e-6) << i;
    ASSERT_NEAR(f.color_map[i], 1.0, 1e-6) << i;
    ASSERT_LT(f.feature_map[i], 1e-6) << i;
  }
  EXPECT_NEAR(f.mean, 1.0, 1e-6);
  EXPECT_NEAR(f.weighted_median, 1.0, 1e-6);
}

TEST(ImageMetricsFlip, BlackAgainstWhiteMatchesTheHandComputedValue) {
  // White is Lab (100, 0, 0) and black (0, 0, 0), so HyAB = 100; 100^0.7 = 25.1 is above pc * cmax = 16.5,
  // in the upper segment of the remap: 0.95 + (25.12 - 16.50) / (41.26 - 16.50) * 0.05 = 0.9674. The
  // tolerance is argued as for green/blue above.
  const double expected = remapped_color_error(100.0);
  EXPECT_NEAR(expected, 0.9674, 1e-4);
  const FlipResult f = ldr_flip(constant(9, 7, 0, 0, 0), constant(9, 7, 1, 1, 1));
  for (const float v : f.map) ASSERT_NEAR(v, expected, 1e-6);
  EXPECT_NEAR(ldr_flip(constant(9, 7, 1, 1, 1), constant(9, 7, 0, 0, 0)).mean, expected, 1e-6);
}

TEST(ImageMetricsFlip, SinglePixelErrorPeaksThereAndDecaysToTheFilterSupport) {
  // At 67 ppd the widest CSF term (blue-yellow, b = 0.04) has sigma 0.045 deg = 3.0 px, so the colour
  // filter reaches ceil(3 sigma) = 10 px; the feature filters (sigma 0.5 * 0.082 deg = 2.75 px) reach 9 px.
  // A pixel farther than that (Chebyshev distance) from the change sees identical windows: exactly 0. The
  // change is grey to yellow so that the blue-yellow channel, the widest, carries it.
  constexpr int size = 41, c = 20;
  const DisplayImage a = constant(size, size, 0.5f, 0.5f, 0.5f);
  DisplayImage b = a;
  set_pixel(b, c, c, 0.8f, 0.8f, 0.2f);
  const FlipResult f = ldr_flip(a, b);
  EXPECT_EQ(f.max_x, c);
  EXPECT_EQ(f.max_y, c);
  std::array<float, size> ring_max{}, ring_feature{};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const auto d = static_cast<std::size_t>(std::max(std::abs(x - c), std::abs(y - c)));
      ring_max[d] = std::max(ring_max[d], f.map[index(size, x, y)]);
      ring_feature[d] = std::max(ring_feature[d], f.feature_map[index(size, x, y)]);
      if (d > 0) {
        ASSERT_LT(f.map[index(size, x, y)], f.map[index(size, c, c)]) << x << "," << y;
      }
    }
  for (std::size_t d = 1; d <= 10; ++d) EXPECT_LT(ring_max[d], ring_max[d - 1]) << "ring " << d;
  EXPECT_GT(ring_max[10], 0.0f);
  EXPECT_GT(ring_feature[9], 0.0f);
  EXPECT_EQ(ring_feature[10], 0.0f);
  for (std::size_t d = 11; d <= c; ++d) EXPECT_EQ(ring_max[d], 0.0f) << "ring " << d;
}

TEST(ImageMetricsFlip, ShiftedEdgeGivesFeatureErrorsAlongTheEdge) {
  // A vertical black/white edge moved one pixel right (from between columns 31 and 32 to between 32 and
  // 33): only column 32 changes colour, but the edge detector sees the whole edge move. dE_f is therefore
  // nonzero across the feature filter's reach (9 px) of that column and raises the error above the colour
  // term there (dE_c < 1 raised to 1 - dE_f < 1). At column 32 itself the two edges are equidistant, so
  // their edge and point magnitudes agree and dE_f vanishes; mirrored columns see mirrored (and inverted,
  // which the detectors cannot tell apart) edges, so dE_f is symmetric about it. Beyond the colour
  // filter's reach (10 px) the error is exactly 0.
  constexpr int w = 64, h = 24, changed = 32;
  DisplayImage a = constant(w, h, 0, 0, 0), b = constant(w, h, 0, 0, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x >= changed) set_pixel(a, x, y, 1, 1, 1);
      if (x >= changed + 1) set_pixel(b, x, y, 1, 1, 1);
    }
  const FlipResult f = ldr_flip(a, b);
  const auto at = [&](int x) { return index(w, x, h / 2); };
  EXPECT_GE(f.max_x, changed - 1);
  EXPECT_LE(f.max_x, changed + 1);
  EXPECT_LT(f.feature_map[at(changed)], 1e-6f);
  for (int k = 1; k <= 9; ++k) {
    EXPECT_GT(f.feature_map[at(changed + k)], 0.05f) << "column " << changed + k;
    EXPECT_NEAR(f.feature_map[at(changed - k)], f.feature_map[at(changed + k)], 1e-6) << "offset " << k;
  }
  EXPECT_GT(f.feature_map[at(changed + 1)], 0.3f);
  EXPECT_EQ(f.feature_map[at(changed - 10)], 0.0f);
  EXPECT_EQ(f.feature_map[at(changed + 10)], 0.0f);
  for (int k : {-3, -2, -1, 1, 2, 3})
    EXPECT_GT(f.map[at(changed + k)], f.color_map[at(changed + k)] + 0.05f) << "offset " << k;
  double near = 0.0, total = 0.0;
  for (int x = 0; x < w; ++x) {
    const double e = f.map[at(x)];
    total += e;
    if (std::abs(x - changed) <= 4) near += e;
    if (std::abs(x - changed) > 10) {
      EXPECT_EQ(e, 0.0) << "column " << x;
    }
  }
  EXPECT_GT(near, 0.95 * total);
  // The edge is vertical and borders clamp to the edge, so every row must agree.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(f.map[index(w, x, y)], f.map[index(w, x, 0)]) << x << "," << y;
}

TEST(ImageMetricsFlip, FeatureDifferenceOfAStepMatchesTheHandComputation) {
  // A vertical step from black to grey (relative luminance Y) against flat black. Beside the step the
  // edge detector's taps on the grey side are all of one sign and sum to magnitude 1 (its normalisation),
  // the Gaussian across the columns sums to 1, and the vertical derivative of constant columns is 0: the
  // reference's edge magnitude is exactly Y there, the test's 0. The point response is smaller (its taps
  // on one side mix signs), so dE_f = (Y / sqrt(2))^qf with qf = 0.5. Features are detected on luminance,
  // not on the encoded value nor on L*.
  constexpr int w = 40, h = 12, step = 20;
  constexpr float grey = 0.5f;
  DisplayImage a = constant(w, h, 0, 0, 0);
  for (int y = 0; y < h; ++y)
    for (int x = step; x < w; ++x) set_pixel(a, x, y, grey, grey, grey);
  const double luminance = std::pow((static_cast<double>(grey) + 0.055) / 1.055, 2.4);
  const double expected = std::sqrt(luminance / std::sqrt(2.0));
  const FlipResult f = ldr_flip(a, constant(w, h, 0, 0, 0));
  for (int y = 0; y < h; ++y) {
    EXPECT_NEAR(f.feature_map[index(w, step - 1, y)], expected, 1e-6) << "row " << y;
    EXPECT_NEAR(f.feature_map[index(w, step, y)], expected, 1e-6) << "row " << y;
  }
}

TEST(ImageMetricsFlip, ASmallFlawFadesWithViewingDistance) {
  // Twice the pixels per degree (the viewer twice as far) widens every filter in pixels, blurring a
  // one-pixel flaw into its surround: the peak error must fall.
  constexpr int size = 61, c = 30;
  const DisplayImage a = constant(size, size, 0.5f, 0.5f, 0.5f);
  DisplayImage b = a;
  set_pixel(b, c, c, 0.8f, 0.8f, 0.2f);
  const double near = ldr_flip(a, b, 67.0206).max, far = ldr_flip(a, b, 2 * 67.0206).max;
  EXPECT_LT(far, 0.9 * near);
  EXPECT_GT(far, 0.0);
}

TEST(ImageMetricsFlip, IsSymmetricInReferenceAndTest) {
  const DisplayImage a = random_colors(33, 21, 6), b = textured(33, 21, 0.2, 7);
  const FlipResult ab = ldr_flip(a, b), ba = ldr_flip(b, a);
  EXPECT_GT(ab.mean, 0.05);
  EXPECT_NEAR(ab.mean, ba.mean, 1e-12);
  for (std::size_t i = 0; i < ab.map.size(); ++i) ASSERT_FLOAT_EQ(ab.map[i], ba.map[i]) << "pixel " << i;
}

TEST(ImageMetricsFlip, WorksOnTinyImages) {
  const FlipResult one = ldr_flip(constant(1, 1, 0, 0, 0), constant(1, 1, 1, 1, 1));
  ASSERT_EQ(one.map.size(), 1u);
  EXPECT_NEAR(one.map[0], remapped_color_error(100.0), 1e-6);
  const FlipResult small = ldr_flip(random_colors(3, 5, 8), random_colors(3, 5, 9));
  ASSERT_EQ(small.map.size(), 15u);
  for (const float v : small.map) EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
}

TEST(ImageMetricsFlip, PixelsPerDegreeOfThePaperDefaultViewer) {
  EXPECT_NEAR(pixels_per_degree(0.7, 0.7, 3840.0), 67.0206, 1e-4);
  EXPECT_NEAR(pixels_per_degree(0.7, 0.7, 3840.0), 3840.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(pixels_per_degree(1.4, 0.7, 3840.0), 2.0 * 67.0206, 2e-4);  // twice as far, twice the pixels
}

}  // namespace
}  // namespace glint
