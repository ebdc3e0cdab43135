#include "renderer/reference/texture_sampler.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "renderer/image/color.h"

namespace glint::reference {
namespace {

const std::array<double, 256>& exact_srgb_decode() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> made{};
    for (std::size_t code = 0; code < made.size(); ++code) made[code] = srgb_decode(static_cast<double>(code) / 255.0);
    return made;
  }();
  return table;
}

// floor() of a coordinate as an int, saturated: a texture coordinate of 1e30 must not overflow.
int floor_to_int(double x) {
  constexpr double limit = 1 << 30;
  return static_cast<int>(std::floor(std::clamp(x, -limit, limit)));
}

}  // namespace

int wrap_texel(int i, int size, Wrap wrap) {
  switch (wrap) {
    case Wrap::repeat: {
      const int wrapped = i % size;
      return wrapped < 0 ? wrapped + size : wrapped;
    }
    case Wrap::clamp_to_edge:
      return std::clamp(i, 0, size - 1);
    case Wrap::mirrored_repeat: {
      // (size - 1) - mirror((i mod 2 size) - size), mirror(a) = a >= 0 ? a : -(1 + a).
      int period = i % (2 * size);
      if (period < 0) period += 2 * size;
      const int a = period - size;
      return (size - 1) - (a >= 0 ? a : -(1 + a));
    }
  }
  return 0;
}

TextureSampler::TextureSampler(std::vector<Rgba8Image> levels, const Sampler& sampler, double lod_bias, bool srgb)
    : levels_(std::move(levels)), sampler_(sampler), lod_bias_(lod_bias), srgb_(srgb) {}

glm::dvec4 TextureSampler::texel(const Rgba8Image& level, int i, int j) const {
  const std::size_t x = static_cast<std::size_t>(wrap_texel(i, level.width, sampler_.wrap_s));
  const std::size_t y = static_cast<std::size_t>(wrap_texel(j, level.height, sampler_.wrap_t));
  const unsigned char* rgba = level.rgba.data() + (y * static_cast<std::size_t>(level.width) + x) * 4;
  if (!srgb_) return glm::dvec4(rgba[0], rgba[1], rgba[2], rgba[3]) / 255.0;
  const std::array<double, 256>& decode = exact_srgb_decode();
  return {decode[rgba[0]], decode[rgba[1]], decode[rgba[2]], rgba[3] / 255.0};
}

// §8.14.2: nearest takes the texel holding the point; linear weighs the four whose centres surround it.
glm::dvec4 TextureSampler::filtered(std::size_t level, Filter filter, const glm::dvec2& uv) const {
  const Rgba8Image& image = levels_[level];
  const double u = uv.x * image.width;
  const double v = uv.y * image.height;
  if (filter == Filter::nearest) return texel(image, floor_to_int(u), floor_to_int(v));
  const double s = u - 0.5, t = v - 0.5;
  const int i0 = floor_to_int(s), j0 = floor_to_int(t);
  const double alpha = s - std::floor(s), beta = t - std::floor(t);
  return (1 - alpha) * (1 - beta) * texel(image, i0, j0) + alpha * (1 - beta) * texel(image, i0 + 1, j0) +
         (1 - alpha) * beta * texel(image, i0, j0 + 1) + alpha * beta * texel(image, i0 + 1, j0 + 1);
}

// lambda = log2(rho) + bias with rho the larger of the two footprint axes' lengths in level-0 texels (§8.14.1,
// equation 8.7, the exact form rather than the approximations it allows).
double TextureSampler::level_of_detail(const glm::dvec2& duv_dx, const glm::dvec2& duv_dy) const {
  const glm::dvec2 size(levels_.front().width, levels_.front().height);
  const double rho = std::max(glm::length(duv_dx * size), glm::length(duv_dy * size));
  if (!(rho > 0.0)) return -1000.0;  // GL's default minimum level of detail
  return std::clamp(std::log2(rho) + lod_bias_, -1000.0, 1000.0);
}

glm::dvec4 TextureSampler::sample(const glm::dvec2& uv, const glm::dvec2& duv_dx, const glm::dvec2& duv_dy) const {
  const double lambda = level_of_detail(duv_dx, duv_dy);
  // c = 0 for every filter pair glint sets (§8.15): lambda > 0 minifies, the rest magnifies.
  if (!(lambda > 0.0) || !sampler_.mipmaps) return filtered(0, lambda > 0.0 ? sampler_.min : sampler_.mag, uv);
  const auto last = static_cast<double>(levels_.size() - 1);
  if (sampler_.mip_filter == Filter::nearest) {
    // d = ceil(lambda + 1/2) - 1 above one half, else level 0; at most the last level.
    const double nearest = lambda <= 0.5 ? 0.0 : std::ceil(lambda + 0.5) - 1.0;
    return filtered(static_cast<std::size_t>(std::min(nearest, last)), sampler_.min, uv);
  }
  if (lambda >= last) return filtered(static_cast<std::size_t>(last), sampler_.min, uv);
  const double lower = std::floor(lambda);
  const double fraction = lambda - lower;
  const auto d1 = static_cast<std::size_t>(lower);
  return (1.0 - fraction) * filtered(d1, sampler_.min, uv) + fraction * filtered(d1 + 1, sampler_.min, uv);
}

}  // namespace glint::reference
