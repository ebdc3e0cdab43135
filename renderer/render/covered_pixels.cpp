#include "renderer/render/covered_pixels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint {

PixelRect pixels_reached(const glm::dvec3& low, const glm::dvec3& high, const glm::dmat4& clip_from_model, int width,
                         int height) {
  const PixelRect whole{0, 0, width, height};
  glm::dvec4 corners[8];
  // Outside one clip plane with every corner (behind the eye, or beyond a side of the frustum): nothing is seen.
  bool behind = true, left_of = true, right_of = true, below = true, above = true;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec4 model((corner & 1) ? high.x : low.x, (corner & 2) ? high.y : low.y, (corner & 4) ? high.z : low.z,
                           1.0);
    const glm::dvec4 clip = clip_from_model * model;
    corners[corner] = clip;
    behind = behind && clip.w <= 0.0;
    left_of = left_of && clip.x < -clip.w;
    right_of = right_of && clip.x > clip.w;
    below = below && clip.y < -clip.w;
    above = above && clip.y > clip.w;
  }
  if (behind || left_of || right_of || below || above) return PixelRect{};
  double left = std::numeric_limits<double>::infinity(), bottom = left;
  double right = -left, top = -left;
  for (const glm::dvec4& clip : corners) {
    if (!(clip.w > 0.0) || !std::isfinite(clip.x) || !std::isfinite(clip.y) || !std::isfinite(clip.w)) return whole;
    // Window coordinates: NDC [-1, 1] onto [0, width] x [0, height].
    const double x = (clip.x / clip.w + 1.0) * 0.5 * width;
    const double y = (clip.y / clip.w + 1.0) * 0.5 * height;
    left = std::min(left, x);
    right = std::max(right, x);
    bottom = std::min(bottom, y);
    top = std::max(top, y);
  }
  // Clamped in double first: a corner near the eye plane projects far beyond any int.
  const auto to_pixel = [](double value, int limit) {
    return static_cast<int>(std::clamp(value, 0.0, static_cast<double>(limit)));
  };
  PixelRect reached;
  reached.x0 = to_pixel(std::floor(left) - covered_pixels_margin, width);
  reached.x1 = to_pixel(std::ceil(right) + covered_pixels_margin, width);
  reached.y0 = to_pixel(std::floor(bottom) - covered_pixels_margin, height);
  reached.y1 = to_pixel(std::ceil(top) + covered_pixels_margin, height);
  return reached.empty() ? PixelRect{} : reached;
}

PixelRect united(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

}  // namespace glint
