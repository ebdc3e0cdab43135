#pragma once
// Linear float -> integer codes and back, shared by every codec (quantize.cpp), so that all paths produce the
// same pixels.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"

namespace glint::image_io_detail {

// Linear float -> integer code for the colour channels of 8- and 16-bit files, with the exact transfer
// curve. Alpha is straight and linear, so it is only scaled and rounded.
class ColorQuantizer {
 public:
  ColorQuantizer(Transfer transfer, double gamma, bool dither);
  // The same tables, built once per process for each of the last few curves asked for: building them takes ~0.5 ms
  // (thousands of pow calls), which a batch would pay for every image.
  static std::shared_ptr<const ColorQuantizer> shared(Transfer transfer, double gamma, bool dither);

  // Round to nearest of the exact curve (or, with dither, the seeded dither of docs/dev/numerics.md, "Dither") at
  // pixel (x, y).
  std::uint8_t to8(float linear, int x, int y, int channel) const;
  // One row's codes: `width` RGBA pixels of row `y` into `channels` (3 or 4) codes a pixel, exactly what to8 and
  // alpha_to8 give value by value. Eight values at a time where the CPU has AVX2 (docs/dev/architecture.md,
  // "Quantising eight values at a time"), else to8_row_portable. Returns whether every value it quantised (the
  // first `channels` of each pixel) was finite, so that an encoder need not make a pass of its own for check_finite.
  bool to8_row(const float* rgba, int width, int y, int channels, std::uint8_t* out) const;
  // The same, one value at a time through to8: the reference the vector path is tested against.
  bool to8_row_portable(const float* rgba, int width, int y, int channels, std::uint8_t* out) const;
  // Whether to8_row takes the AVX2 path on this CPU.
  static bool vector_path_available();
  std::uint16_t to16(float linear) const;
  static std::uint8_t alpha_to8(float alpha);
  static std::uint16_t alpha_to16(float alpha);

 private:
  double encode(double linear) const;
  bool to8_row_avx2(const float* rgba, int width, int y, int channels, std::uint8_t* out) const;

  Transfer transfer_;
  double gamma_;
  bool dither_;
  // round_thresholds_[k]: the smallest float whose rounded 8-bit code is k + 1. Counting the thresholds at or
  // below a value gives exactly the code floor(encode(v) * 255 + 0.5) without a pow per value, which is
  // most of the time of an 8-bit write otherwise.
  std::vector<float> round_thresholds_;
  // floor_levels_[k]: the smallest float whose code before rounding is at least k (k = 0..255); dither
  // interpolates linearly between neighbouring levels, which is far finer than the dither itself.
  std::vector<float> floor_levels_;
  // The code (or level) at the start of each run of 2^15 consecutive float bit patterns: a value then needs
  // one or two comparisons with the thresholds instead of a binary search (3x faster on a frame).
  // The threshold tables end in +infinity (past code 255), so that the vector path's branch-free step stops there
  // with no bounds test.
  std::vector<std::uint8_t> round_start_, floor_start_;
  // The most thresholds strictly inside one bucket: how many steps past its start a value can need.
  int most_steps_ = 0;
};

// Interleaved codes, top row first, `channels` (3 or 4) per pixel.
std::vector<std::uint8_t> quantize8(const Image& image, const EncodeOptions& options, int channels);
std::vector<std::uint16_t> quantize16(const Image& image, const EncodeOptions& options, int channels);

// The same for rows [first_row, last_row) only, into `out`, which holds those rows' codes: for an encoder that
// compresses the first rows while later ones are quantised (png_codec.cpp). The codes are those quantize8/16 give.
// Both return whether every value quantised was finite (check_finite would pass those rows).
bool quantize8_rows(const ColorQuantizer& quantizer, ImageView image, int channels, int first_row, int last_row,
                    std::uint8_t* out);
bool quantize16_rows(const ColorQuantizer& quantizer, ImageView image, int channels, int first_row, int last_row,
                     std::uint16_t* out);

// Code -> linear float for every code of a `bits`-bit channel (8 or 16) under the given curve.
std::vector<float> decode_table(int bits, Transfer transfer, double gamma);

// Throws OutputError naming the first NaN or infinite value among the first `channels` channels.
void check_finite(const Image& image, int channels, const std::filesystem::path& file);

// Gamma stored in a file (PNG gAMA, 1e-5 units) -> the decoding exponent, snapped to three decimals when it is
// that close, so that a file written with gamma 2.2 reads back with exactly 2.2.
double exponent_from_file_gamma(double file_gamma);

}  // namespace glint::image_io_detail
