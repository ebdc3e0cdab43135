#include "renderer/image/mipmap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "renderer/image/color.h"

namespace glint {
namespace {

unsigned char encode_exactly(double linear) {
  return static_cast<unsigned char>(std::lround(std::clamp(srgb_encode(linear), 0.0, 1.0) * 255.0));
}

// encode_exactly without a pow per channel (docs/dev/architecture.md, "Textures decoded ahead"). first_linear[c - 1]
// is the least double that encodes to c or more: found from the curve's inverse and corrected ulp by ulp against
// encode_exactly itself, so the two agree wherever encode_exactly is monotonic (tested over a dense sweep and
// every threshold's neighbourhood). The thresholds are at least 3e-4 apart (the linear segment's code width), so a
// bucket of 1/4096 holds at most one: a bucket's count of thresholds below it and one comparison give the code.
struct EncodeTable {
  static constexpr int buckets = 4096;
  std::array<double, 255> first_linear{};
  std::array<unsigned char, buckets> codes_below{};
  EncodeTable() {
    for (int code = 1; code <= 255; ++code) {
      double x = srgb_decode((code - 0.5) / 255.0);
      while (encode_exactly(x) >= code) x = std::nextafter(x, -1.0);
      while (encode_exactly(x) < code) x = std::nextafter(x, 2.0);
      first_linear[static_cast<std::size_t>(code - 1)] = x;
    }
    for (int bucket = 0; bucket < buckets; ++bucket) {
      const double start = static_cast<double>(bucket) / buckets;
      codes_below[static_cast<std::size_t>(bucket)] = static_cast<unsigned char>(
          std::upper_bound(first_linear.begin(), first_linear.end(), start) - first_linear.begin());
    }
  }
  unsigned char encode(double linear) const {
    if (!(linear > 0.0)) return 0;
    if (linear >= 1.0) return 255;
    const unsigned char below = codes_below[static_cast<std::size_t>(linear * buckets)];
    return static_cast<unsigned char>(below + (below < 255 && linear >= first_linear[below]));
  }
};

// Immutable after construction, and built on first use from whichever thread decodes a texture first.
const EncodeTable& encode_table() {
  static const EncodeTable table;
  return table;
}

// Codes as values, for data textures: code / 255 and back with the nearest code.
const std::array<float, 256>& identity_decode_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> made{};
    for (std::size_t code = 0; code < made.size(); ++code) made[code] = static_cast<float>(code) / 255.0f;
    return made;
  }();
  return table;
}

Rgba8Image half_size(const Rgba8Image& source, const std::array<float, 256>& decode, const EncodeTable* encoding) {
  Rgba8Image result;
  result.width = std::max(1, source.width / 2);
  result.height = std::max(1, source.height / 2);
  result.rgba.resize(static_cast<std::size_t>(result.width) * static_cast<std::size_t>(result.height) * 4);
  // Each destination texel covers the source texels [x0, x1) x [y0, y1): 2x2, or 3 wide/high at the last
  // column/row of an odd size, so no source texel is ignored.
  for (int y = 0; y < result.height; ++y) {
    const int y0 = std::min(2 * y, source.height - 1);
    const int y1 = (y == result.height - 1) ? source.height : std::min(2 * y + 2, source.height);
    for (int x = 0; x < result.width; ++x) {
      const int x0 = std::min(2 * x, source.width - 1);
      const int x1 = (x == result.width - 1) ? source.width : std::min(2 * x + 2, source.width);
      double sum[4] = {0, 0, 0, 0};
      for (int sy = y0; sy < y1; ++sy) {
        for (int sx = x0; sx < x1; ++sx) {
          const unsigned char* texel =
              &source.rgba[(static_cast<std::size_t>(sy) * static_cast<std::size_t>(source.width) +
                            static_cast<std::size_t>(sx)) *
                           4];
          for (int c = 0; c < 3; ++c) sum[c] += decode[texel[c]];
          sum[3] += texel[3] / 255.0;
        }
      }
      const double count = static_cast<double>((y1 - y0) * (x1 - x0));
      unsigned char* out = &result.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(result.width) +
                                         static_cast<std::size_t>(x)) *
                                        4];
      for (int c = 0; c < 3; ++c) {
        out[c] = encoding ? encoding->encode(sum[c] / count)
                          : static_cast<unsigned char>(std::lround(std::clamp(sum[c] / count, 0.0, 1.0) * 255.0));
      }
      out[3] = static_cast<unsigned char>(std::lround(std::clamp(sum[3] / count, 0.0, 1.0) * 255.0));
    }
  }
  return result;
}

}  // namespace

std::vector<Rgba8Image> build_mip_chain(Rgba8Image base, bool srgb) {
  std::vector<Rgba8Image> chain;
  chain.push_back(std::move(base));
  while (chain.back().width > 1 || chain.back().height > 1) {
    chain.push_back(srgb ? half_size(chain.back(), srgb_decode_table8(), &encode_table())
                         : half_size(chain.back(), identity_decode_table(), nullptr));
  }
  return chain;
}

unsigned char mip_encode(double linear) {
  return encode_table().encode(linear);
}

}  // namespace glint
