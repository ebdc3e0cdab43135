#include "renderer/compare/quality_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/compare/image_metrics.h"
#include "renderer/image/color.h"

namespace glint {
namespace {

// The 8-bit code a viewer sees: the exact sRGB curve, rounded to nearest (no dither, so that equal values give
// equal codes whatever their neighbours).
double srgb_code(float linear) {
  return std::round(srgb_encode(static_cast<double>(linear)) * 255.0);
}

}  // namespace

double psnr_from_mse(double mean_squared_error) {
  if (!(mean_squared_error > 0.0)) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mean_squared_error);
}

QualityMetrics measure_quality(const Image& test, const Image& reference, const std::vector<bool>& edges) {
  GLINT_CHECK(test.width == reference.width && test.height == reference.height);
  const std::size_t pixels = static_cast<std::size_t>(test.width) * static_cast<std::size_t>(test.height);
  GLINT_CHECK(edges.empty() || edges.size() == pixels);
  QualityMetrics metrics;
  double linear_sum = 0.0, code_sum = 0.0;
  double class_sum[2] = {0.0, 0.0};  // interior, edge
  std::size_t class_count[2] = {0, 0};
  std::size_t over = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    double pixel_code_sum = 0.0, pixel_max = 0.0;
    for (std::size_t c = 0; c < 3; ++c) {
      const float a = test.rgba[4 * i + c], b = reference.rgba[4 * i + c];
      const double linear = static_cast<double>(a) - static_cast<double>(b);
      linear_sum += linear * linear;
      const double code = srgb_code(a) - srgb_code(b);
      pixel_code_sum += code * code;
      pixel_max = std::max(pixel_max, std::abs(code));
    }
    code_sum += pixel_code_sum;
    metrics.max_levels = std::max(metrics.max_levels, pixel_max);
    if (pixel_max > 1.0) ++over;
    const int kind = !edges.empty() && edges[i] ? 1 : 0;
    class_sum[kind] += pixel_code_sum;
    class_count[kind] += 3;
  }
  const auto samples = static_cast<double>(3 * pixels);
  metrics.rmse = pixels > 0 ? std::sqrt(linear_sum / samples) : 0.0;
  metrics.psnr = psnr_from_mse(pixels > 0 ? code_sum / samples : 0.0);
  metrics.over_one_level = pixels > 0 ? static_cast<double>(over) / static_cast<double>(pixels) : 0.0;
  for (int kind = 0; kind < 2; ++kind) {
    const double psnr =
        psnr_from_mse(class_count[kind] > 0 ? class_sum[kind] / static_cast<double>(class_count[kind]) : 0.0);
    (kind == 0 ? metrics.psnr_interior : metrics.psnr_edge) = psnr;
  }
  const DisplayImage shown_test = to_display(test), shown_reference = to_display(reference);
  metrics.ssim = ssim(shown_test, shown_reference).mean;
  metrics.flip = ldr_flip(shown_reference, shown_test).mean;
  return metrics;
}

}  // namespace glint
