#include "renderer/image/color.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/image/image.h"

namespace glint {
namespace {
// Written as !(x > 0) rather than x < 0 so that NaN also maps to 0: a transfer function has no sensible
// NaN output, and image writers refuse NaN before they get here (docs/dev/numerics.md, "NaN and Inf").
double clamp_unit(double x) {
  if (!(x > 0.0)) return 0.0;
  return x < 1.0 ? x : 1.0;
}
}  // namespace

// IEC 61966-2-1: a linear toe below 0.0031308 (0.04045 encoded) and an offset power curve above it.
double srgb_encode(double linear) {
  const double x = clamp_unit(linear);
  if (x <= 0.0031308) return 12.92 * x;
  if (x == 1.0) return 1.0;  // 1.055 - 0.055 is one ulp short of 1 in double; white must stay white
  return 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) {
  const double x = clamp_unit(encoded);
  if (x <= 0.04045) return x / 12.92;
  if (x == 1.0) return 1.0;
  return std::pow((x + 0.055) / 1.055, 2.4);
}

const std::array<float, 256>& srgb_decode_table8() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> made{};
    for (std::size_t code = 0; code < made.size(); ++code)
      made[code] = static_cast<float>(srgb_decode(static_cast<double>(code) / 255.0));
    return made;
  }();
  return table;
}

double gamma_encode(double linear, double gamma) {
  GLINT_CHECK(gamma > 0.0);
  return std::pow(clamp_unit(linear), 1.0 / gamma);
}

double gamma_decode(double encoded, double gamma) {
  GLINT_CHECK(gamma > 0.0);
  return std::pow(clamp_unit(encoded), gamma);
}

void premultiply_alpha(Image& image) {
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    const float alpha = image.rgba[i + 3];
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i + c] *= alpha;
  }
}

void unpremultiply_alpha(Image& image) {
  constexpr double largest = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    const double alpha = image.rgba[i + 3];
    for (std::size_t c = 0; c < 3; ++c) {
      float& value = image.rgba[i + c];
      if (!(alpha > 0.0)) {
        value = 0.0f;
        continue;
      }
      const double quotient = static_cast<double>(value) / alpha;
      value = static_cast<float>(std::isfinite(quotient) ? std::clamp(quotient, -largest, largest) : quotient);
    }
  }
}

}  // namespace glint
