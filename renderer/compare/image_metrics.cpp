#include "renderer/compare/image_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <numbers>
#include <utility>

#include "renderer/base/errors.h"
#include "renderer/image/color.h"

namespace glint {
namespace {

// All arithmetic is in double: FLIP raises small differences to the powers 0.7 and 0.5 and SSIM subtracts
// squared means from means of squares, both of which magnify float rounding.
using Kernel = std::vector<double>;  // 2r + 1 taps, centre at index r

std::size_t area(int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}
std::size_t uz(int i) {
  return static_cast<std::size_t>(i);
}

// The header promises [0,1] inputs; a NaN or an overshoot from some producer must not poison a whole map.
double unit(float v) {
  if (!(v > 0.0f)) return 0.0;
  return v < 1.0f ? static_cast<double>(v) : 1.0;
}

// Display images often hold 8-bit codes exactly (anything that came from an 8-bit file), so a table of the
// exact curve at those 256 floats saves a pow() per channel with bit-identical results; any other value
// takes the curve itself.
double decode(float v) {
  static const auto table = [] {
    std::array<std::pair<float, double>, 256> t{};
    for (int k = 0; k < 256; ++k) {
      const float code = static_cast<float>(k / 255.0);
      t[uz(k)] = {code, srgb_decode(static_cast<double>(code))};
    }
    return t;
  }();
  const double u = unit(v);
  const auto& entry = table[uz(static_cast<int>(std::lround(u * 255.0)))];
  return entry.first == v ? entry.second : srgb_decode(u);
}

void check_same_size(const DisplayImage& a, const DisplayImage& b) {
  GLINT_CHECK(a.width >= 0 && a.height >= 0);
  GLINT_CHECK(a.width == b.width && a.height == b.height);
  GLINT_CHECK(a.rgb.size() == area(a.width, a.height) * 3 && b.rgb.size() == a.rgb.size());
}

int radius_of(const Kernel& k) {
  return static_cast<int>(k.size() / 2);
}

void scale_to_unit_sum(Kernel& k) {
  double sum = 0.0;
  for (const double v : k) sum += v;
  for (double& v : k) v /= sum;
}

// Separable filtering without full-size intermediates: each channel's horizontally filtered source rows go
// into a ring that holds the last 2R + 1 of them (all of them if the image is shorter), and the vertical
// pass makes one output row at a time from it. Full-size double planes would take some 60 MB for an
// 800x600 FLIP, and on the 2-core development machine their page faults alone cost more than the
// arithmetic.
class RowRing {
 public:
  RowRing(int channels, int width, int height, int radius)
      : width_(uz(width)), slots_(std::min(2 * radius + 1, height)), data_(uz(channels) * uz(slots_) * uz(width)) {}
  double* row(int channel, int source_row) {
    return data_.data() + (uz(channel) * uz(slots_) + uz(source_row % slots_)) * width_;
  }
  const double* row(int channel, int source_row) const {
    return data_.data() + (uz(channel) * uz(slots_) + uz(source_row % slots_)) * width_;
  }

 private:
  std::size_t width_;
  int slots_;
  std::vector<double> data_;
};

// dst[x] = (or +=) the sum over taps t of k[t] * rows[t][x]. Both passes of a separable filter reduce to
// this: horizontally rows[t] is the padded source row shifted by t, vertically it is the t-th source row,
// which is where the border rule goes. Four pixels at a time keep four independent sums in registers, so
// the inner loop only loads; a taps-outer loop would store every partial sum.
void weighted_sum(const std::vector<const double*>& rows, const Kernel& k, int w, double* dst, bool accumulate) {
  const std::size_t n = uz(w), taps = k.size();
  std::size_t x = 0;
  for (; x + 4 <= n; x += 4) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (std::size_t t = 0; t < taps; ++t) {
      const double weight = k[t];
      const double* src = rows[t] + x;
      s0 += weight * src[0];
      s1 += weight * src[1];
      s2 += weight * src[2];
      s3 += weight * src[3];
    }
    if (accumulate) {
      dst[x] += s0, dst[x + 1] += s1, dst[x + 2] += s2, dst[x + 3] += s3;
    } else {
      dst[x] = s0, dst[x + 1] = s1, dst[x + 2] = s2, dst[x + 3] = s3;
    }
  }
  for (; x < n; ++x) {
    double sum = 0.0;
    for (std::size_t t = 0; t < taps; ++t) sum += k[t] * rows[t][x];
    dst[x] = accumulate ? dst[x] + sum : sum;
  }
}

// Clamp-to-edge borders (FLIP's rule, as in its reference implementation) in both passes.
void filter_row_clamped(const double* padded, int pad, int w, const Kernel& k, std::vector<const double*>& rows,
                        double* dst) {
  rows.resize(k.size());
  for (std::size_t t = 0; t < k.size(); ++t) rows[t] = padded + uz(pad - radius_of(k)) + t;
  weighted_sum(rows, k, w, dst, false);
}

void filter_column_clamped(const RowRing& ring, int channel, int y, int h, const Kernel& k, int w,
                           std::vector<const double*>& rows, double* dst, bool accumulate) {
  const int r = radius_of(k);
  rows.resize(k.size());
  for (int t = 0; t <= 2 * r; ++t) rows[uz(t)] = ring.row(channel, std::clamp(y + t - r, 0, h - 1));
  weighted_sum(rows, k, w, dst, accumulate);
}

// ---------------------------------------------------------------------------------------------------------
// SSIM

// SSIM's window restricted to the image: a 2D Gaussian restricted to a rectangle is the product of the two
// restricted 1D Gaussians, so renormalising each 1D pass renormalises the 2D window. Each pass is a
// zero-padded convolution times, per position, 1 / (the sum of the weights that fall inside the image).
std::vector<double> clipped_norm(const Kernel& k, int n) {
  const int r = radius_of(k);
  std::vector<double> norm(uz(n));
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int t = std::max(0, r - i); t <= std::min(2 * r, n - 1 - i + r); ++t) sum += k[uz(t)];
    norm[uz(i)] = 1.0 / sum;
  }
  return norm;
}

// ---------------------------------------------------------------------------------------------------------
// LDR-FLIP, after the HPG 2020 paper; constants and the order of operations checked against NVlabs/flip.

constexpr double kQc = 0.7;   // exponent on the HyAB colour distance
constexpr double kPc = 0.4;   // share of cmax mapped to ...
constexpr double kPt = 0.95;  // ... this share of the [0,1] output range
constexpr double kW = 0.082;  // feature detector width in degrees of visual angle
constexpr double kQf = 0.5;   // exponent on the feature difference

// Contrast sensitivity functions as sums of Gaussians a * exp(-b * f^2) in frequency, per opponent channel
// (achromatic, red-green, blue-yellow); only blue-yellow has a second term.
struct CsfTerm {
  double a, b;
};
constexpr CsfTerm kCsfY = {1.0, 0.0047};
constexpr CsfTerm kCsfCx = {1.0, 0.0053};
constexpr std::array<CsfTerm, 2> kCsfCz = {{{34.1, 0.04}, {13.5, 0.025}}};

// Linear sRGB to CIE XYZ (D65), the exact rational form of IEC 61966-2-1's matrix that FLIP's reference
// uses. The inverse is computed rather than written as rounded constants, and the white point is the
// matrix applied to (1,1,1), so that sRGB white lands exactly on Lab (100, 0, 0).
struct Mat3 {
  std::array<double, 9> m;
  std::array<double, 3> operator()(double x, double y, double z) const {
    return {m[0] * x + m[1] * y + m[2] * z, m[3] * x + m[4] * y + m[5] * z, m[6] * x + m[7] * y + m[8] * z};
  }
};

constexpr Mat3 kRgbToXyz = {{10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0,
                             2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0,
                             1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0}};

Mat3 inverse(const Mat3& a) {
  const auto& m = a.m;
  const double c0 = m[4] * m[8] - m[5] * m[7], c1 = m[5] * m[6] - m[3] * m[8], c2 = m[3] * m[7] - m[4] * m[6];
  const double inv_det = 1.0 / (m[0] * c0 + m[1] * c1 + m[2] * c2);
  return {{c0 * inv_det, (m[2] * m[7] - m[1] * m[8]) * inv_det, (m[1] * m[5] - m[2] * m[4]) * inv_det, c1 * inv_det,
           (m[0] * m[8] - m[2] * m[6]) * inv_det, (m[2] * m[3] - m[0] * m[5]) * inv_det, c2 * inv_det,
           (m[1] * m[6] - m[0] * m[7]) * inv_det, (m[0] * m[4] - m[1] * m[3]) * inv_det}};
}

struct ColorSpace {
  Mat3 to_xyz = kRgbToXyz;
  Mat3 to_rgb = inverse(kRgbToXyz);
  std::array<double, 3> white = kRgbToXyz(1.0, 1.0, 1.0);
};

const ColorSpace& color_space() {
  static const ColorSpace space;
  return space;
}

double lab_f(double t) {
  constexpr double delta = 6.0 / 29.0;
  return t > delta * delta * delta ? std::cbrt(t) : t / (3.0 * delta * delta) + 4.0 / 29.0;
}

// CIELAB with the Hunt adjustment (a and b scaled by 0.01 L: colourfulness drops with lightness) from
// linear sRGB.
std::array<double, 3> hunt_lab(double r, double g, double b) {
  const ColorSpace& cs = color_space();
  const auto xyz = cs.to_xyz(r, g, b);
  const double fx = lab_f(xyz[0] / cs.white[0]), fy = lab_f(xyz[1] / cs.white[1]), fz = lab_f(xyz[2] / cs.white[2]);
  const double l = 116.0 * fy - 16.0;
  return {l, 0.01 * l * 500.0 * (fx - fy), 0.01 * l * 200.0 * (fy - fz)};
}

// HyAB: city-block distance in L, Euclidean in (a, b).
double hyab(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  const double da = p[1] - q[1], db = p[2] - q[2];
  return std::abs(p[0] - q[0]) + std::sqrt(da * da + db * db);
}

// The largest Hunt-adjusted HyAB distance in the sRGB gamut, between pure green and pure blue, raised to qc.
double cmax() {
  static const double value = std::pow(hyab(hunt_lab(0.0, 1.0, 0.0), hunt_lab(0.0, 0.0, 1.0)), kQc);
  return value;
}

// Filters, all separable. The spatial filter for a CSF term a * exp(-b f^2) is its Fourier transform
// a * sqrt(pi / b) * exp(-pi^2 x^2 / b), x in degrees; the filter radius covers three standard deviations of
// the widest term. Y and Cx are single Gaussians, normalised to unit sum. Cz is a sum of two 2D Gaussians,
// so it is filtered as two separable passes that are added; each 1D factor carries the square root of its
// amplitude, and one common scale makes the 2D sum of both terms 1 (as the 2D kernel is normalised).
struct FlipFilters {
  Kernel y, cx, cz1, cz2;
  Kernel gauss, d1, d2;  // feature detection: Gaussian, its first and second derivative
};

FlipFilters make_filters(double ppd) {
  FlipFilters f;
  constexpr double pi = std::numbers::pi;
  const double widest_b = std::max({kCsfY.b, kCsfCx.b, kCsfCz[0].b, kCsfCz[1].b});
  const int r = static_cast<int>(std::ceil(3.0 * std::sqrt(widest_b / (2.0 * pi * pi)) * ppd));
  const auto term = [&](const CsfTerm& c, double amplitude_power) {
    Kernel k(2 * static_cast<std::size_t>(r) + 1);
    for (std::size_t t = 0; t < k.size(); ++t) {
      const int i = static_cast<int>(t) - r;
      const double x = i / ppd;
      k[t] = std::pow(c.a * std::sqrt(pi / c.b), amplitude_power) * std::exp(-pi * pi * x * x / c.b);
    }
    return k;
  };
  f.y = term(kCsfY, 1.0);
  f.cx = term(kCsfCx, 1.0);
  scale_to_unit_sum(f.y);
  scale_to_unit_sum(f.cx);
  f.cz1 = term(kCsfCz[0], 0.5);
  f.cz2 = term(kCsfCz[1], 0.5);
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < f.cz1.size(); ++i) s1 += f.cz1[i], s2 += f.cz2[i];
  const double scale = 1.0 / std::sqrt(s1 * s1 + s2 * s2);
  for (std::size_t i = 0; i < f.cz1.size(); ++i) f.cz1[i] *= scale, f.cz2[i] *= scale;

  // Edge and point detectors: first and second derivatives of a Gaussian with standard deviation half the
  // feature width, in pixels, radius three deviations; the positive and the negative weights each sum to
  // magnitude 1 (so a flat region gives 0 and a full-contrast feature at most 1 per axis).
  const double sigma = 0.5 * kW * ppd;
  const int fr = static_cast<int>(std::ceil(3.0 * sigma));
  const std::size_t n = 2 * static_cast<std::size_t>(fr) + 1;
  f.gauss.resize(n);
  f.d1.resize(n);
  f.d2.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    const double x = static_cast<int>(t) - fr;
    const double g = std::exp(-x * x / (2.0 * sigma * sigma));
    f.gauss[t] = g;
    f.d1[t] = -x * g;
    f.d2[t] = (x * x / (sigma * sigma) - 1.0) * g;
  }
  scale_to_unit_sum(f.gauss);
  for (Kernel* k : {&f.d1, &f.d2}) {
    double positive = 0.0, negative = 0.0;
    for (const double v : *k) (v > 0.0 ? positive : negative) += std::abs(v);
    for (double& v : *k) {
      const double sum = v > 0.0 ? positive : negative;
      if (sum > 0.0) v /= sum;
    }
  }
  return f;
}

// One image's FLIP pipeline, run a row at a time: the source rows are converted and filtered horizontally
// into a ring as the output rows need them.
class FlipRows {
 public:
  // What FLIP keeps of one output row: the filtered, gamut-clamped, Hunt-adjusted Lab colour and the
  // magnitudes of the edge and point responses of the achromatic channel.
  struct Row {
    std::vector<double> l, a, b, edge, point;
  };

  FlipRows(const DisplayImage& img, const FlipFilters& f)
      : img_(img),
        f_(f),
        w_(img.width),
        h_(img.height),
        radius_(std::max(radius_of(f.y), radius_of(f.gauss))),
        ring_(kChannels, img.width, img.height, radius_),
        padded_(uz(img.width + 2 * radius_)) {
    for (auto& v : converted_) v.resize(uz(w_));
    for (auto& v : vertical_) v.resize(uz(w_));
    for (auto* v : {&row_.l, &row_.a, &row_.b, &row_.edge, &row_.point}) v->resize(uz(w_));
  }

  // Rows must be asked for in increasing order.
  const Row& row(int y) {
    for (; produced_ <= std::min(h_ - 1, y + radius_); ++produced_) produce(produced_);
    const ColorSpace& cs = color_space();
    std::vector<double>&l = vertical_[0], &a = vertical_[1], &b = vertical_[2];
    filter_column_clamped(ring_, kY, y, h_, f_.y, w_, rows_, l.data(), false);
    filter_column_clamped(ring_, kCx, y, h_, f_.cx, w_, rows_, a.data(), false);
    filter_column_clamped(ring_, kCz1, y, h_, f_.cz1, w_, rows_, b.data(), false);
    filter_column_clamped(ring_, kCz2, y, h_, f_.cz2, w_, rows_, b.data(), true);
    // Back to linear RGB, clamped to the gamut (filtering can leave it), then Hunt-adjusted CIELAB.
    for (std::size_t x = 0; x < uz(w_); ++x) {
      const double yr = (l[x] + 16.0) / 116.0;
      const auto rgb =
          cs.to_rgb((yr + a[x] / 500.0) * cs.white[0], yr * cs.white[1], (yr - b[x] / 200.0) * cs.white[2]);
      const auto lab =
          hunt_lab(std::clamp(rgb[0], 0.0, 1.0), std::clamp(rgb[1], 0.0, 1.0), std::clamp(rgb[2], 0.0, 1.0));
      row_.l[x] = lab[0];
      row_.a[x] = lab[1];
      row_.b[x] = lab[2];
    }
    // Edges: the gradient of the smoothed luminance, (d1 x g, g x d1); points: (d2 x g, g x d2).
    std::vector<double>&dx = vertical_[0], &dy = vertical_[1], &ddx = vertical_[2], &ddy = vertical_[3];
    filter_column_clamped(ring_, kD1, y, h_, f_.gauss, w_, rows_, dx.data(), false);
    filter_column_clamped(ring_, kGauss, y, h_, f_.d1, w_, rows_, dy.data(), false);
    filter_column_clamped(ring_, kD2, y, h_, f_.gauss, w_, rows_, ddx.data(), false);
    filter_column_clamped(ring_, kGauss, y, h_, f_.d2, w_, rows_, ddy.data(), false);
    for (std::size_t x = 0; x < uz(w_); ++x) {
      row_.edge[x] = std::sqrt(dx[x] * dx[x] + dy[x] * dy[x]);
      row_.point[x] = std::sqrt(ddx[x] * ddx[x] + ddy[x] * ddy[x]);
    }
    return row_;
  }

 private:
  // Horizontally filtered channels: Y, Cx and the two Cz terms for colour, and luminance smoothed, first-
  // and second-differentiated for features.
  enum Channel { kY, kCx, kCz1, kCz2, kGauss, kD1, kD2, kChannels };

  void produce(int sy) {
    // sRGB -> linear -> XYZ -> YCxCz, the linear opponent space (a CIELAB without the cube root) in which
    // the CSFs apply. The achromatic channel for features is relative luminance, (Y + 16) / 116.
    const ColorSpace& cs = color_space();
    for (int x = 0; x < w_; ++x) {
      const float* p = img_.rgb.data() + 3 * (area(w_, sy) + uz(x));
      const auto xyz = cs.to_xyz(decode(p[0]), decode(p[1]), decode(p[2]));
      const double xr = xyz[0] / cs.white[0], yr = xyz[1] / cs.white[1], zr = xyz[2] / cs.white[2];
      converted_[0][uz(x)] = 116.0 * yr - 16.0;
      converted_[1][uz(x)] = 500.0 * (xr - yr);
      converted_[2][uz(x)] = 200.0 * (yr - zr);
      converted_[3][uz(x)] = yr;
    }
    const auto pass = [&](const std::vector<double>& src, const Kernel& k, Channel c) {
      for (int i = 0; i < w_ + 2 * radius_; ++i) padded_[uz(i)] = src[uz(std::clamp(i - radius_, 0, w_ - 1))];
      filter_row_clamped(padded_.data(), radius_, w_, k, rows_, ring_.row(c, sy));
    };
    pass(converted_[0], f_.y, kY);
    pass(converted_[1], f_.cx, kCx);
    pass(converted_[2], f_.cz1, kCz1);
    pass(converted_[2], f_.cz2, kCz2);
    pass(converted_[3], f_.gauss, kGauss);
    pass(converted_[3], f_.d1, kD1);
    pass(converted_[3], f_.d2, kD2);
  }

  const DisplayImage& img_;
  const FlipFilters& f_;
  int w_, h_, radius_;
  int produced_ = 0;
  RowRing ring_;
  std::vector<double> padded_;
  std::vector<const double*> rows_;
  std::array<std::vector<double>, 4> converted_, vertical_;
  Row row_;
};

// The weighted percentile of the FLIP tool: the smallest error e such that the errors up to e hold more
// than `share` of the total error.
double weighted_percentile(const std::vector<float>& sorted, double total, double share) {
  if (!(total > 0.0)) return 0.0;
  double running = 0.0;
  for (const float v : sorted) {
    running += static_cast<double>(v);
    if (running > share * total) return static_cast<double>(v);
  }
  return sorted.empty() ? 0.0 : static_cast<double>(sorted.back());
}

}  // namespace

DisplayImage to_display(const Image& linear) {
  GLINT_CHECK(linear.width >= 0 && linear.height >= 0);
  DisplayImage out;
  out.width = linear.width;
  out.height = linear.height;
  const std::size_t n = area(linear.width, linear.height);
  GLINT_CHECK(linear.rgba.size() == n * 4);
  out.rgb.resize(n * 3);
  // The colour is premultiplied (docs/dev/architecture.md, "Alpha"): as it is, it is the image over black.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < 3; ++c)
      out.rgb[3 * i + c] = static_cast<float>(srgb_encode(static_cast<double>(linear.rgba[4 * i + c])));
  }
  return out;
}

SsimResult ssim(const DisplayImage& a, const DisplayImage& b) {
  check_same_size(a, b);
  SsimResult result;
  const int w = a.width, h = a.height;
  if (area(w, h) == 0) return result;

  constexpr int r = 5;
  Kernel window(2 * r + 1);
  for (int i = -r; i <= r; ++i) window[uz(i + r)] = std::exp(-(i * i) / (2.0 * 1.5 * 1.5));
  scale_to_unit_sum(window);
  const std::vector<double> norm_x = clipped_norm(window, w), norm_y = clipped_norm(window, h);

  // Window means of Y'a, Y'b, Y'a^2, Y'b^2 and Y'a Y'b, one output row at a time; outside the image the
  // rows read zeros and the norms undo the missing weight.
  enum Channel { kA, kB, kAA, kBB, kAB, kChannels };
  RowRing ring(kChannels, w, h, r);
  std::array<std::vector<double>, kChannels> padded, mean;
  for (auto& v : padded) v.assign(uz(w + 2 * r), 0.0);
  for (auto& v : mean) v.resize(uz(w));
  const std::vector<double> zeros(uz(w), 0.0);
  std::vector<const double*> rows;
  const auto luma = [](const float* p) { return 0.2126 * unit(p[0]) + 0.7152 * unit(p[1]) + 0.0722 * unit(p[2]); };
  const auto produce = [&](int sy) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = area(w, sy) + uz(x), at = uz(x + r);
      const double ya = luma(a.rgb.data() + 3 * i), yb = luma(b.rgb.data() + 3 * i);
      padded[kA][at] = ya;
      padded[kB][at] = yb;
      padded[kAA][at] = ya * ya;
      padded[kBB][at] = yb * yb;
      padded[kAB][at] = ya * yb;
    }
    for (int c = 0; c < kChannels; ++c) {
      rows.resize(window.size());
      for (std::size_t t = 0; t < window.size(); ++t) rows[t] = padded[uz(c)].data() + t;
      double* dst = ring.row(c, sy);
      weighted_sum(rows, window, w, dst, false);
      for (std::size_t x = 0; x < uz(w); ++x) dst[x] *= norm_x[x];
    }
  };

  constexpr double c1 = (0.01 * 1.0) * (0.01 * 1.0), c2 = (0.03 * 1.0) * (0.03 * 1.0);
  result.map.resize(area(w, h));
  double sum = 0.0;
  int produced = 0;
  for (int y = 0; y < h; ++y) {
    for (; produced <= std::min(h - 1, y + r); ++produced) produce(produced);
    for (int c = 0; c < kChannels; ++c) {
      rows.resize(window.size());
      for (int t = 0; t <= 2 * r; ++t) {
        const int sy = y + t - r;
        rows[uz(t)] = sy >= 0 && sy < h ? ring.row(c, sy) : zeros.data();
      }
      double* dst = mean[uz(c)].data();
      weighted_sum(rows, window, w, dst, false);
      for (std::size_t x = 0; x < uz(w); ++x) dst[x] *= norm_y[uz(y)];
    }
    for (std::size_t x = 0; x < uz(w); ++x) {
      // For identical inputs each factor below meets a bit-identical twin, so the quotient is exactly 1.
      const double mu_a = mean[kA][x], mu_b = mean[kB][x];
      const double var_a = mean[kAA][x] - mu_a * mu_a, var_b = mean[kBB][x] - mu_b * mu_b;
      const double cov = mean[kAB][x] - mu_a * mu_b;
      const double s =
          ((2.0 * mu_a * mu_b + c1) * (2.0 * cov + c2)) / ((mu_a * mu_a + mu_b * mu_b + c1) * (var_a + var_b + c2));
      result.map[area(w, y) + x] = static_cast<float>(s);
      sum += s;
    }
  }
  result.mean = sum / static_cast<double>(area(w, h));
  return result;
}

FlipResult ldr_flip(const DisplayImage& reference, const DisplayImage& test, double ppd) {
  check_same_size(reference, test);
  GLINT_CHECK(ppd > 0.0 && std::isfinite(ppd));
  FlipResult result;
  const int w = reference.width, h = reference.height;
  const std::size_t n = area(w, h);
  if (n == 0) return result;

  const FlipFilters filters = make_filters(ppd);
  FlipRows ref_rows(reference, filters), test_rows(test, filters);
  const double c_max = cmax();
  const double knee = kPc * c_max;
  result.map.resize(n);
  result.color_map.resize(n);
  result.feature_map.resize(n);
  double sum = 0.0;
  for (int y = 0; y < h; ++y) {
    const FlipRows::Row& r = ref_rows.row(y);
    const FlipRows::Row& t = test_rows.row(y);
    for (std::size_t x = 0; x < uz(w); ++x) {
      // Colour: HyAB ^ qc, remapped piecewise-linearly so that [0, pc cmax] fills [0, pt] and [pc cmax, cmax]
      // the rest. Both colours are clamped to the gamut, and a search of a 25^3 grid of the sRGB cube finds
      // no pair farther apart than green and blue, so the minimum only absorbs rounding.
      const double d = std::pow(hyab({r.l[x], r.a[x], r.b[x]}, {t.l[x], t.a[x], t.b[x]}), kQc);
      const double color = std::min(1.0, d < knee ? d * (kPt / knee) : kPt + (d - knee) / (c_max - knee) * (1.0 - kPt));
      // Features: the larger of the edge and point differences, scaled by 1/sqrt(2) into [0,1], ^ qf.
      const double difference = std::max(std::abs(r.edge[x] - t.edge[x]), std::abs(r.point[x] - t.point[x]));
      const double feature = std::pow(std::min(1.0, difference / std::numbers::sqrt2), kQf);
      const double e = std::pow(color, 1.0 - feature);
      const std::size_t i = area(w, y) + x;
      result.color_map[i] = static_cast<float>(color);
      result.feature_map[i] = static_cast<float>(feature);
      result.map[i] = static_cast<float>(e);
      sum += e;
      if (e > result.max) {
        result.max = e;
        result.max_x = static_cast<int>(x);
        result.max_y = y;
      }
    }
  }
  result.mean = sum / static_cast<double>(n);

  // Zero errors weigh nothing in a weighted percentile, and most of a near-golden image is zero.
  std::vector<float> sorted;
  std::copy_if(result.map.begin(), result.map.end(), std::back_inserter(sorted), [](float v) { return v > 0.0f; });
  std::sort(sorted.begin(), sorted.end());
  double sorted_sum = 0.0;
  for (const float v : sorted) sorted_sum += static_cast<double>(v);
  result.weighted_median = weighted_percentile(sorted, sorted_sum, 0.5);
  result.weighted_p95 = weighted_percentile(sorted, sorted_sum, 0.95);
  return result;
}

double pixels_per_degree(double distance_m, double monitor_width_m, double monitor_width_px) {
  GLINT_CHECK(distance_m > 0.0 && monitor_width_m > 0.0 && monitor_width_px > 0.0);
  return distance_m * (monitor_width_px / monitor_width_m) * (std::numbers::pi / 180.0);
}

}  // namespace glint
