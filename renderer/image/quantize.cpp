// Linear float -> integer codes (with the exact transfer curve and the seeded dither) and back: the pieces every
// codec shares, so that libpng, OpenEXR and the OpenImageIO module produce the same pixels.
#include "renderer/image/quantize.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/color.h"

namespace glint::image_io_detail {
namespace {

// Clamped to [0, 1], NaN to 0: the writers have refused NaN already, this only keeps the tables in range.
float clamp_unit(float x) {
  if (!(x > 0.0f)) return 0.0f;
  return x < 1.0f ? x : 1.0f;
}

// The smallest float in [0, 1] at which the monotone `code` reaches `level`. Non-negative floats order like
// their bit patterns, so this is a bisection over at most 2^30 patterns: 30 evaluations.
template <typename Code>
float smallest_float_reaching(int level, const Code& code) {
  std::uint32_t below = 0;
  std::uint32_t reached = std::bit_cast<std::uint32_t>(1.0f);
  if (code(0.0f) >= level) return 0.0f;
  while (reached - below > 1) {
    const std::uint32_t middle = below + (reached - below) / 2;
    if (code(std::bit_cast<float>(middle)) >= level) {
      reached = middle;
    } else {
      below = middle;
    }
  }
  return std::bit_cast<float>(reached);
}

// A fixed-seed integer hash of the pixel, channel and draw: the dither is the same on every run and machine, and
// neighbouring pixels are uncorrelated (no pattern the eye picks up, unlike an ordered dither).
constexpr std::uint32_t dither_seed = 0x9e3779b9u;

float uniform_offset(int x, int y, int channel, std::uint32_t draw) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^ static_cast<std::uint32_t>(y) * 0xd8163841u ^
                    static_cast<std::uint32_t>(channel) * 0xcb1ab31fu ^ (dither_seed + draw * 0x632be5abu);
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f) - 0.5f;  // [-0.5, 0.5)
}

// Triangular (the sum of two uniform draws, in (-1, 1) of a level): the mean and the variance of its error are
// independent of the signal, so a slow ramp breaks into short runs; a single uniform draw leaves runs of ~64
// pixels on a 0.200 -> 0.210 ramp over 1024 pixels half the time (tests/stability), triangular far fewer.
float dither_offset(int x, int y, int channel) {
  return uniform_offset(x, y, channel, 0) + uniform_offset(x, y, channel, 1);
}

// Within this fraction of a level of a code a value is that code, dithered or not: a flat colour, or a file read
// back and written again, keeps its codes exactly.
constexpr float on_code = 0.01f;

constexpr std::array<char, 4> channel_names = {'R', 'G', 'B', 'A'};

constexpr int bucket_shift = 15;
constexpr std::size_t bucket_count = (std::bit_cast<std::uint32_t>(1.0f) >> bucket_shift) + 1;

std::size_t bucket_of(float v) {
  return std::bit_cast<std::uint32_t>(v) >> bucket_shift;
}

// For each bucket, how many of the ascending `thresholds` lie at or below its first float.
std::vector<std::uint8_t> bucket_starts(const float* first, const float* last) {
  std::vector<std::uint8_t> starts(bucket_count);
  for (std::size_t bucket = 0; bucket < bucket_count; ++bucket) {
    const float lowest = std::bit_cast<float>(static_cast<std::uint32_t>(bucket << bucket_shift));
    starts[bucket] = static_cast<std::uint8_t>(std::upper_bound(first, last, lowest) - first);
  }
  return starts;
}

}  // namespace

ColorQuantizer::ColorQuantizer(Transfer transfer, double gamma, bool dither)
    : transfer_(transfer), gamma_(gamma), dither_(dither) {
  const auto rounded = [this](float v) { return static_cast<int>(std::floor(encode(v) * 255.0 + 0.5)); };
  const auto floored = [this](float v) { return static_cast<int>(std::floor(encode(v) * 255.0)); };
  if (!dither_) {
    round_thresholds_.reserve(255);
    for (int code = 1; code <= 255; ++code) round_thresholds_.push_back(smallest_float_reaching(code, rounded));
    round_start_ = bucket_starts(round_thresholds_.data(), round_thresholds_.data() + round_thresholds_.size());
  } else {
    floor_levels_.reserve(256);
    for (int code = 0; code <= 255; ++code) floor_levels_.push_back(smallest_float_reaching(code, floored));
    floor_start_ = bucket_starts(floor_levels_.data() + 1, floor_levels_.data() + floor_levels_.size());
  }
}

std::shared_ptr<const ColorQuantizer> ColorQuantizer::shared(Transfer transfer, double gamma, bool dither) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const ColorQuantizer>> kept;  // the most recent last
  constexpr std::size_t kept_at_most = 4;
  const std::lock_guard lock(mutex);
  for (auto it = kept.begin(); it != kept.end(); ++it) {
    const ColorQuantizer& candidate = **it;
    if (candidate.transfer_ == transfer && candidate.gamma_ == gamma && candidate.dither_ == dither) {
      std::rotate(it, it + 1, kept.end());
      return kept.back();
    }
  }
  if (kept.size() == kept_at_most) kept.erase(kept.begin());
  kept.push_back(std::make_shared<const ColorQuantizer>(transfer, gamma, dither));
  return kept.back();
}

double ColorQuantizer::encode(double linear) const {
  return transfer_ == Transfer::srgb ? srgb_encode(linear) : gamma_encode(linear, gamma_);
}

std::uint8_t ColorQuantizer::to8(float linear, int x, int y, int channel) const {
  const float v = clamp_unit(linear);
  if (!dither_) {
    std::size_t code = round_start_[bucket_of(v)];
    while (code < 255 && v >= round_thresholds_[code]) ++code;
    return static_cast<std::uint8_t>(code);
  }
  std::size_t index = floor_start_[bucket_of(v)];
  while (index < 255 && v >= floor_levels_[index + 1]) ++index;
  if (index >= 255) return 255;
  const auto level = static_cast<int>(index);
  const float fraction = (v - floor_levels_[index]) / (floor_levels_[index + 1] - floor_levels_[index]);
  if (fraction < on_code) return static_cast<std::uint8_t>(level);
  if (fraction > 1.0f - on_code) return static_cast<std::uint8_t>(level + 1);
  // Rounding the value plus a triangular offset: one code down, none, or one up. All three outcomes are needed for
  // the mean to stay the value (a choice between the two nearest codes only would bias it by up to 0.08 level).
  const int step = static_cast<int>(std::floor(fraction + 0.5f + dither_offset(x, y, channel)));
  return static_cast<std::uint8_t>(std::clamp(level + step, 0, 255));
}

std::uint16_t ColorQuantizer::to16(float linear) const {
  // A pow per value: 16-bit output is the accuracy path, and a 65536-entry threshold table would cost more to
  // build than it saves on one image.
  return static_cast<std::uint16_t>(std::floor(encode(clamp_unit(linear)) * 65535.0 + 0.5));
}

std::uint8_t ColorQuantizer::alpha_to8(float alpha) {
  return static_cast<std::uint8_t>(std::floor(static_cast<double>(clamp_unit(alpha)) * 255.0 + 0.5));
}

std::uint16_t ColorQuantizer::alpha_to16(float alpha) {
  return static_cast<std::uint16_t>(std::floor(static_cast<double>(clamp_unit(alpha)) * 65535.0 + 0.5));
}

void quantize8_rows(const ColorQuantizer& quantizer, ImageView image, int channels, int first_row, int last_row,
                    std::uint8_t* out) {
  for (int y = first_row; y < last_row; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) *out++ = quantizer.to8(p[c], x, y, c);
      if (channels == 4) *out++ = ColorQuantizer::alpha_to8(p[3]);
    }
  }
}

void quantize16_rows(const ColorQuantizer& quantizer, ImageView image, int channels, int first_row, int last_row,
                     std::uint16_t* out) {
  for (int y = first_row; y < last_row; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) *out++ = quantizer.to16(p[c]);
      if (channels == 4) *out++ = ColorQuantizer::alpha_to16(p[3]);
    }
  }
}

std::vector<std::uint8_t> quantize8(const Image& image, const EncodeOptions& options, int channels) {
  const auto quantizer = ColorQuantizer::shared(options.transfer, options.gamma, options.dither);
  std::vector<std::uint8_t> codes(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                  static_cast<std::size_t>(channels));
  quantize8_rows(*quantizer, image, channels, 0, image.height, codes.data());
  return codes;
}

std::vector<std::uint16_t> quantize16(const Image& image, const EncodeOptions& options, int channels) {
  const auto quantizer = ColorQuantizer::shared(options.transfer, options.gamma, false);
  std::vector<std::uint16_t> codes(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                   static_cast<std::size_t>(channels));
  quantize16_rows(*quantizer, image, channels, 0, image.height, codes.data());
  return codes;
}

std::vector<float> decode_table(int bits, Transfer transfer, double gamma) {
  GLINT_CHECK(bits == 8 || bits == 16);
  const int max_code = (1 << bits) - 1;
  std::vector<float> table(static_cast<std::size_t>(max_code) + 1);
  for (int code = 0; code <= max_code; ++code) {
    const double encoded = static_cast<double>(code) / max_code;
    const double linear = transfer == Transfer::srgb ? srgb_decode(encoded) : gamma_decode(encoded, gamma);
    table[static_cast<std::size_t>(code)] = static_cast<float>(linear);
  }
  return table;
}

void check_finite(const Image& image, int channels, const std::filesystem::path& file) {
  // First one branch-free pass over every value, which the compiler vectorises; only an image that holds a
  // non-finite value somewhere (perhaps in an alpha channel that is not written) is searched for the first.
  bool all_finite = true;
  for (const float value : image.rgba) all_finite &= std::abs(value) <= std::numeric_limits<float>::max();
  if (all_finite) return;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      for (int c = 0; c < channels; ++c) {
        if (std::isfinite(p[c])) continue;
        const char* what = std::isnan(p[c]) ? "NaN" : (p[c] > 0 ? "+Inf" : "-Inf");
        throw OutputError(output_display_name(file),
                          fmt::format("pixel (x {}, y {}) channel {} is {}; nothing was written (a NaN or Inf "
                                      "in the render is a bug, not a colour)",
                                      x, y, channel_names[static_cast<std::size_t>(c)], what));
      }
    }
  }
}

double exponent_from_file_gamma(double file_gamma) {
  const double exponent = 1.0 / file_gamma;
  const double snapped = std::round(exponent * 1000.0) / 1000.0;
  // gAMA holds 1/gamma in units of 1e-5, so the exponent it gives is off by up to exponent^2 * 5e-6.
  return std::abs(exponent - snapped) <= exponent * exponent * 1e-5 ? snapped : exponent;
}

}  // namespace glint::image_io_detail
