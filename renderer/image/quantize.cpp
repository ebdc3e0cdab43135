// Linear float -> integer codes (with the exact transfer curve and the seeded dither) and back: the pieces every
// codec shares, so that libpng, OpenEXR and the OpenImageIO module produce the same pixels.
#include "renderer/image/quantize.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/color.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace glint::image_io_detail {
namespace {

// Clamped to [0, 1], NaN to 0: the writers have refused NaN already, this only keeps the tables in range.
float clamp_unit(float x) {
  if (!(x > 0.0f)) return 0.0f;
  return x < 1.0f ? x : 1.0f;
}

// Finite, without a branch: NaN fails the comparison, infinities exceed it.
bool is_finite(float x) {
  return std::abs(x) <= std::numeric_limits<float>::max();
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

#if defined(__x86_64__)
// uniform_offset for eight lanes: column_term holds x * A per lane (wrapping as to8's uint32 products do), the
// lanes' channels are 0, 1, 2, 3, 0, 1, 2, 3.
__attribute__((target("avx2"))) inline __m256 uniform_offsets_avx2(__m256i column_term, int y, std::uint32_t draw) {
  const __m256i row_term = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(y) * 0xd8163841u));
  const auto channel = [](std::uint32_t c) { return static_cast<int>(c * 0xcb1ab31fu); };
  const __m256i channel_term =
      _mm256_setr_epi32(channel(0), channel(1), channel(2), channel(3), channel(0), channel(1), channel(2), channel(3));
  const __m256i draw_term = _mm256_set1_epi32(static_cast<int>(dither_seed + draw * 0x632be5abu));
  __m256i h = _mm256_xor_si256(_mm256_xor_si256(column_term, row_term), _mm256_xor_si256(channel_term, draw_term));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x7feb352d));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 15));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(static_cast<int>(0x846ca68bu)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
  return _mm256_sub_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(h, 8)), _mm256_set1_ps(1.0f / 16777216.0f)),
                       _mm256_set1_ps(0.5f));
}
#endif

}  // namespace

ColorQuantizer::ColorQuantizer(Transfer transfer, double gamma, bool dither)
    : transfer_(transfer), gamma_(gamma), dither_(dither) {
  const auto rounded = [this](float v) { return static_cast<int>(std::floor(encode(v) * 255.0 + 0.5)); };
  const auto floored = [this](float v) { return static_cast<int>(std::floor(encode(v) * 255.0)); };
  std::vector<std::uint8_t>* starts = nullptr;
  if (!dither_) {
    round_thresholds_.reserve(256);
    for (int code = 1; code <= 255; ++code) round_thresholds_.push_back(smallest_float_reaching(code, rounded));
    round_start_ = bucket_starts(round_thresholds_.data(), round_thresholds_.data() + round_thresholds_.size());
    round_thresholds_.push_back(std::numeric_limits<float>::infinity());
    starts = &round_start_;
  } else {
    floor_levels_.reserve(257);
    for (int code = 0; code <= 255; ++code) floor_levels_.push_back(smallest_float_reaching(code, floored));
    floor_start_ = bucket_starts(floor_levels_.data() + 1, floor_levels_.data() + floor_levels_.size());
    floor_levels_.push_back(std::numeric_limits<float>::infinity());
    starts = &floor_start_;
  }
  for (std::size_t bucket = 0; bucket + 1 < bucket_count; ++bucket)
    most_steps_ = std::max(most_steps_, (*starts)[bucket + 1] - (*starts)[bucket]);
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

bool ColorQuantizer::to8_row_portable(const float* rgba, int width, int y, int channels, std::uint8_t* out) const {
  bool all_finite = true;
  for (int x = 0; x < width; ++x, rgba += 4) {
    for (int c = 0; c < channels; ++c) all_finite &= is_finite(rgba[c]);
    for (int c = 0; c < 3; ++c) *out++ = to8(rgba[c], x, y, c);
    if (channels == 4) *out++ = alpha_to8(rgba[3]);
  }
  return all_finite;
}

#if defined(__x86_64__)
bool ColorQuantizer::vector_path_available() {
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
}

// For each colour value of `pixels` clamped RGBA pixels, its level (the code, without dither) and, with dither,
// the level's bounds: to8's lookup, one value at a time (AVX2's gathers are slower here than scalar loads) and
// without a branch. `thresholds` ends in +infinity past code 255, so a step stops there as to8's `index < 255` does.
template <bool dither, bool one_step>
void look_up_levels(const float* values, int pixels, const std::uint8_t* starts, const float* thresholds,
                    int most_steps, std::int32_t* indices, float* lows, float* highs) {
  constexpr int pair_lanes = 8;
  constexpr std::size_t pair_bytes = pair_lanes * sizeof(float);
  for (int pair = 0; pair < pixels * 4; pair += pair_lanes) {
    // Two pixels the same as the two before (the background, a flat colour): the same levels. The dither, which
    // differs pixel by pixel, comes after. The bits are compared, on purpose: the values are clamped (no NaN, no
    // -0), and equal bits give equal levels.
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
    if (pair > 0 && std::memcmp(values + pair, values + pair - pair_lanes, pair_bytes) == 0) {
      std::memcpy(indices + pair, indices + pair - pair_lanes, pair_bytes);
      if constexpr (dither) {
        std::memcpy(lows + pair, lows + pair - pair_lanes, pair_bytes);
        std::memcpy(highs + pair, highs + pair - pair_lanes, pair_bytes);
      }
      continue;
    }
    for (int i = pair; i < pair + pair_lanes; ++i) {
      if (i % 4 == 3) {
        // The alpha lane: any level will do, it is dropped.
        indices[i] = 0;
        lows[i] = 0.0f;
        highs[i] = 1.0f;
        continue;
      }
      const float v = values[i];
      const int start = starts[bucket_of(v)];
      if constexpr (one_step) {
        // The usual case: at most one threshold inside a bucket, so one comparison. In the dither's table the
        // threshold past level k is level k + 1, so the level's bounds are its neighbours.
        const int index = start + (v >= thresholds[start] ? 1 : 0);
        indices[i] = index;
        if constexpr (dither) {
          // Indexed, not chosen: a choice compiles to a branch, which the texture's values mispredict.
          lows[i] = thresholds[index - 1];
          highs[i] = thresholds[index];
        }
      } else {
        int index = start;
        for (int step = 0; step < most_steps; ++step) index += v >= thresholds[index] ? 1 : 0;
        indices[i] = index;
        if constexpr (dither) {
          lows[i] = thresholds[index - 1];
          highs[i] = thresholds[index];
        }
      }
    }
  }
}

// In chunks of pixels, three passes (docs/dev/architecture.md, "Quantising eight values at a time"): the values
// clamped, eight lanes at a time; each colour value's level looked up (look_up_levels); then the fraction, the dither
// hash and the choice of code eight lanes (two RGBA pixels) at a time again, the alpha lanes worked as colour and
// dropped, eight pixels packed to bytes together. Every step is to8's, in the same float operations and order, so
// the codes are the same bit for bit. Not `fma`: a fused multiply-add would round differently from to8.
__attribute__((target("avx2"))) bool ColorQuantizer::to8_row_avx2(const float* rgba, int width, int y, int channels,
                                                                  std::uint8_t* out) const {
  constexpr int group_pixels = 8;  // packed to bytes together
  constexpr int chunk_pixels = 64;
  alignas(32) float values[chunk_pixels * 4];
  alignas(32) std::int32_t indices[chunk_pixels * 4];
  alignas(32) float lows[chunk_pixels * 4];
  alignas(32) float highs[chunk_pixels * 4];
  alignas(32) std::uint8_t packed[32];
  const __m256 zero = _mm256_setzero_ps();
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256i code_255 = _mm256_set1_epi32(255);
  const std::uint8_t* starts = dither_ ? floor_start_.data() : round_start_.data();
  const float* thresholds = dither_ ? floor_levels_.data() + 1 : round_thresholds_.data();
  const std::uint32_t column_step = 0x8da6b343u;
  const std::size_t pixel_bytes = static_cast<std::size_t>(channels);
  // packus leaves the pixels of a group in the order 0 2 4 6 | 1 3 5 7, four bytes each.
  const __m256i in_order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  const __m256i drop_alpha = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6,
                                              8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  // Lanes that are not finite, among those written: |v| above the largest float, or unordered (NaN).
  const __m256 largest = _mm256_set1_ps(std::numeric_limits<float>::max());
  const __m256 magnitude_bits = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 written_lanes =
      _mm256_castsi256_ps(channels == 4 ? _mm256_set1_epi32(-1) : _mm256_setr_epi32(-1, -1, -1, 0, -1, -1, -1, 0));
  __m256 not_finite = _mm256_setzero_ps();
  bool tail_finite = true;
  const auto look_up = dither_ ? (most_steps_ == 1 ? look_up_levels<true, true> : look_up_levels<true, false>)
                               : (most_steps_ == 1 ? look_up_levels<false, true> : look_up_levels<false, false>);

  for (int x0 = 0; x0 < width; x0 += chunk_pixels) {
    const int pixels = std::min(chunk_pixels, width - x0);
    const int worked = (pixels + group_pixels - 1) / group_pixels * group_pixels;
    // Clamped as clamp_unit does: max_ps gives its second operand for NaN and for -0, so both become +0 as there.
    std::ptrdiff_t pixel = 0;
    for (; pixel + 2 <= pixels; pixel += 2) {
      const __m256 raw = _mm256_loadu_ps(rgba + pixel * 4);
      not_finite = _mm256_or_ps(not_finite, _mm256_cmp_ps(_mm256_and_ps(raw, magnitude_bits), largest, _CMP_NLE_UQ));
      _mm256_store_ps(values + pixel * 4, _mm256_min_ps(_mm256_max_ps(raw, zero), one));
    }
    for (auto i = pixel * 4; i < std::ptrdiff_t{pixels} * 4; ++i) {
      if (i % 4 < channels) tail_finite &= is_finite(rgba[i]);
      values[i] = clamp_unit(rgba[i]);
    }
    // Pixels past the row's end, up to the group's: worked, never written out.
    for (int i = pixels * 4; i < worked * 4; ++i) values[i] = 0.0f;
    look_up(values, worked, starts, thresholds, most_steps_, indices, lows, highs);

    for (int group = 0; group < worked; group += group_pixels) {
      __m256i codes[4];
      for (int pair = 0; pair < 4; ++pair) {
        const int lane = (group + pair * 2) * 4;
        const __m256i index = _mm256_load_si256(reinterpret_cast<const __m256i*>(indices + lane));
        codes[pair] = index;
        if (!dither_) continue;
        const __m256 v = _mm256_load_ps(values + lane);
        const __m256 low = _mm256_load_ps(lows + lane);
        const __m256 high = _mm256_load_ps(highs + lane);
        const __m256 fraction = _mm256_div_ps(_mm256_sub_ps(v, low), _mm256_sub_ps(high, low));
        const std::uint32_t left = static_cast<std::uint32_t>(x0 + group + pair * 2) * column_step;
        const auto right = left + column_step;
        const __m256i column_term = _mm256_setr_epi32(
            static_cast<int>(left), static_cast<int>(left), static_cast<int>(left), static_cast<int>(left),
            static_cast<int>(right), static_cast<int>(right), static_cast<int>(right), static_cast<int>(right));
        const __m256 offset =
            _mm256_add_ps(uniform_offsets_avx2(column_term, y, 0), uniform_offsets_avx2(column_term, y, 1));
        const __m256 stepped = _mm256_floor_ps(_mm256_add_ps(_mm256_add_ps(fraction, _mm256_set1_ps(0.5f)), offset));
        __m256i dithered = _mm256_add_epi32(index, _mm256_cvttps_epi32(stepped));
        dithered = _mm256_min_epi32(_mm256_max_epi32(dithered, _mm256_setzero_si256()), code_255);
        const __m256 below = _mm256_cmp_ps(fraction, _mm256_set1_ps(on_code), _CMP_LT_OQ);
        const __m256 above = _mm256_cmp_ps(fraction, _mm256_set1_ps(1.0f - on_code), _CMP_GT_OQ);
        __m256i chosen =
            _mm256_blendv_epi8(dithered, _mm256_add_epi32(index, _mm256_set1_epi32(1)), _mm256_castps_si256(above));
        chosen = _mm256_blendv_epi8(chosen, index, _mm256_castps_si256(below));
        codes[pair] = _mm256_blendv_epi8(chosen, code_255, _mm256_cmpgt_epi32(index, _mm256_set1_epi32(254)));
      }
      const __m256i bytes = _mm256_permutevar8x32_epi32(
          _mm256_packus_epi16(_mm256_packus_epi32(codes[0], codes[1]), _mm256_packus_epi32(codes[2], codes[3])),
          in_order);
      const int group_size = std::min(group_pixels, pixels - group);
      if (channels == 4) {
        _mm256_store_si256(reinterpret_cast<__m256i*>(packed), bytes);
        for (int p = 0; p < group_size; ++p) packed[p * 4 + 3] = alpha_to8(rgba[(group + p) * 4 + 3]);
        std::memcpy(out, packed, static_cast<std::size_t>(group_size) * 4);
      } else {
        // Twelve bytes of R, G, B from each half.
        _mm256_store_si256(reinterpret_cast<__m256i*>(packed), _mm256_shuffle_epi8(bytes, drop_alpha));
        if (group_size == group_pixels) {
          std::memcpy(out, packed, 12);
          std::memcpy(out + 12, packed + 16, 12);
        } else {
          for (std::ptrdiff_t p = 0; p < group_size; ++p) std::memcpy(out + p * 3, packed + p / 4 * 16 + p % 4 * 3, 3);
        }
      }
      out += static_cast<std::size_t>(group_size) * pixel_bytes;
    }
    rgba += static_cast<std::size_t>(pixels) * 4;
  }
  return tail_finite && _mm256_movemask_ps(_mm256_and_ps(not_finite, written_lanes)) == 0;
}

bool ColorQuantizer::to8_row(const float* rgba, int width, int y, int channels, std::uint8_t* out) const {
  return vector_path_available() ? to8_row_avx2(rgba, width, y, channels, out)
                                 : to8_row_portable(rgba, width, y, channels, out);
}
#else
bool ColorQuantizer::vector_path_available() {
  return false;
}

bool ColorQuantizer::to8_row_avx2(const float* rgba, int width, int y, int channels, std::uint8_t* out) const {
  return to8_row_portable(rgba, width, y, channels, out);
}

bool ColorQuantizer::to8_row(const float* rgba, int width, int y, int channels, std::uint8_t* out) const {
  return to8_row_portable(rgba, width, y, channels, out);
}
#endif

bool quantize8_rows(const ColorQuantizer& quantizer, ImageView image, int channels, int first_row, int last_row,
                    std::uint8_t* out) {
  const std::size_t row_codes = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(channels);
  bool all_finite = true;
  for (int y = first_row; y < last_row; ++y, out += row_codes)
    all_finite &= quantizer.to8_row(image.pixel(0, y), image.width, y, channels, out);
  return all_finite;
}

bool quantize16_rows(const ColorQuantizer& quantizer, ImageView image, int channels, int first_row, int last_row,
                     std::uint16_t* out) {
  bool all_finite = true;
  for (int y = first_row; y < last_row; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      for (int c = 0; c < channels; ++c) all_finite &= is_finite(p[c]);
      for (int c = 0; c < 3; ++c) *out++ = quantizer.to16(p[c]);
      if (channels == 4) *out++ = ColorQuantizer::alpha_to16(p[3]);
    }
  }
  return all_finite;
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
  for (const float value : image.rgba) all_finite &= is_finite(value);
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
