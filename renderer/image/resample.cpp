#include "renderer/image/resample.h"

#include <vector>

#include "renderer/base/errors.h"

namespace glint {

Image box_filter_down(const Image& image, int factor) {
  GLINT_CHECK(factor >= 1 && image.width % factor == 0 && image.height % factor == 0);
  if (factor == 1) return image;
  Image result(image.width / factor, image.height / factor);
  const double weight = 1.0 / (static_cast<double>(factor) * static_cast<double>(factor));
  std::vector<double> sums(static_cast<std::size_t>(result.width) * 4);
  for (int y = 0; y < result.height; ++y) {
    std::fill(sums.begin(), sums.end(), 0.0);
    for (int row = y * factor; row < (y + 1) * factor; ++row) {
      const float* source = image.pixel(0, row);
      for (int x = 0; x < image.width; ++x) {
        double* sum = &sums[static_cast<std::size_t>(x / factor) * 4];
        for (int c = 0; c < 4; ++c) sum[c] += source[static_cast<std::size_t>(x) * 4 + static_cast<std::size_t>(c)];
      }
    }
    float* out = result.pixel(0, y);
    for (std::size_t i = 0; i < sums.size(); ++i) out[i] = static_cast<float>(sums[i] * weight);
  }
  return result;
}

}  // namespace glint
