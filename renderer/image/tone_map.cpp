#include "renderer/image/tone_map.h"

#include <algorithm>
#include <cstddef>

#include "renderer/image/image.h"

namespace glint {
namespace {

double reinhard(double c) {
  return c / (1.0 + c);
}

double aces_fit(double x) {
  constexpr double a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14;
  return std::clamp(x * (a * x + b) / (x * (c * x + d) + e), 0.0, 1.0);
}

// The specification's form (KhronosGroup/ToneMapping, PBR_Neutral/README.md): F90 the Fresnel reflectance at normal
// incidence of IoR 1.5, Ks where the highlight compression starts, Kd how fast it desaturates.
glm::dvec3 khronos_neutral(glm::dvec3 colour) {
  constexpr double f90 = 0.04, ks = 0.8 - f90, kd = 0.15;
  const double x = std::min({colour.x, colour.y, colour.z});
  const double offset = x <= 2.0 * f90 ? x - x * x / (4.0 * f90) : f90;
  colour -= offset;
  const double peak = std::max({colour.x, colour.y, colour.z});
  if (peak <= ks) return colour;
  const double new_peak = 1.0 - (1.0 - ks) * (1.0 - ks) / (peak + 1.0 - 2.0 * ks);
  const double g = 1.0 / (kd * (peak - new_peak) + 1.0);
  return colour * (new_peak / peak * g) + glm::dvec3(new_peak * (1.0 - g));
}

}  // namespace

glm::dvec3 tone_mapped(ToneMap tone_map, const glm::dvec3& linear) {
  const glm::dvec3 c = glm::max(linear, glm::dvec3(0.0));
  switch (tone_map) {
    case ToneMap::none:
      return linear;
    case ToneMap::reinhard:
      return {reinhard(c.x), reinhard(c.y), reinhard(c.z)};
    case ToneMap::aces:
      return {aces_fit(c.x), aces_fit(c.y), aces_fit(c.z)};
    case ToneMap::khronos_neutral:
      return khronos_neutral(c);
  }
  return linear;
}

void apply_tone_map(Image& image, ToneMap tone_map) {
  if (tone_map == ToneMap::none) return;
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    float* pixel = image.rgba.data() + i;
    const glm::dvec3 mapped = tone_mapped(tone_map, glm::dvec3(pixel[0], pixel[1], pixel[2]));
    for (int c = 0; c < 3; ++c) pixel[c] = static_cast<float>(mapped[c]);
  }
}

}  // namespace glint
