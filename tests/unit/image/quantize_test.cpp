#include "renderer/image/quantize.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "renderer/image/color.h"

namespace glint {
namespace {

using image_io_detail::ColorQuantizer;

// Linear values where a vector quantiser could part from to8: every code's level and rounding point and the
// floats either side of them, the dither's on-code margins, the ends and beyond them, NaN and infinities, tiny
// values and denormals, then noise uniform in value and uniform in bit pattern (which reaches every bucket).
std::vector<float> probe_values(Transfer transfer, double gamma) {
  const auto decode = [&](double encoded) {
    return transfer == Transfer::srgb ? srgb_decode(encoded) : gamma_decode(encoded, gamma);
  };
  std::vector<float> values = {0.0f,
                               -0.0f,
                               1.0f,
                               std::nextafter(1.0f, 0.0f),
                               std::nextafter(1.0f, 2.0f),
                               2.0f,
                               1e30f,
                               -1.0f,
                               -1e-30f,
                               std::numeric_limits<float>::denorm_min(),
                               std::numeric_limits<float>::min(),
                               std::numeric_limits<float>::quiet_NaN(),
                               -std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity()};
  for (int code = 0; code <= 255; ++code) {
    for (const double offset : {0.0, 0.005, 0.0099, 0.0101, 0.25, 0.4999, 0.5, 0.5001, 0.75, 0.9899, 0.9901, 0.995}) {
      float value = static_cast<float>(decode((code + offset) / 255.0));
      for (int i = 0; i < 3; ++i) value = std::nextafter(value, 0.0f);
      for (int i = 0; i < 7; ++i, value = std::nextafter(value, 2.0f)) values.push_back(value);
    }
  }
  std::mt19937 random(20261218);
  std::uniform_real_distribution<float> uniform(-0.05f, 1.05f);
  std::uniform_int_distribution<std::uint32_t> pattern(0, std::bit_cast<std::uint32_t>(1.0f));
  for (int i = 0; i < 100000; ++i) values.push_back(uniform(random));
  for (int i = 0; i < 100000; ++i) values.push_back(std::bit_cast<float>(pattern(random)));
  return values;
}

// The values as rows of RGBA pixels, `width` a row, every value once as each of R, G, B and A somewhere.
std::vector<float> as_pixels(const std::vector<float>& values, int width, int& height) {
  const std::size_t per_row = static_cast<std::size_t>(width) * 4;
  height = static_cast<int>((values.size() * 4 + per_row - 1) / per_row);
  std::vector<float> pixels(per_row * static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    // Value i / 4 shifted by i % 4 places, so that each value lands in all four channels.
    pixels[i] = values[(i / 4 + (i % 4) * 977) % values.size()];
  }
  return pixels;
}

// The same values in runs of equal pixels, 1 to 11 long, as flat colours and backgrounds are: the vector path
// reuses the levels of a pair of pixels equal to the pair before.
std::vector<float> as_runs(const std::vector<float>& values, int width, int& height) {
  std::vector<float> pixels;
  for (std::size_t i = 0; i + 3 < values.size() && pixels.size() < 4000000; i += 4) {
    const int run = 1 + static_cast<int>(i / 4 % 11);
    for (int k = 0; k < run; ++k)
      pixels.insert(pixels.end(), values.begin() + static_cast<std::ptrdiff_t>(i),
                    values.begin() + static_cast<std::ptrdiff_t>(i + 4));
  }
  const std::size_t per_row = static_cast<std::size_t>(width) * 4;
  height = static_cast<int>(pixels.size() / per_row);
  pixels.resize(per_row * static_cast<std::size_t>(height));
  return pixels;
}

// docs/dev/architecture.md, "Quantising eight values at a time": the AVX2 path must give to8's codes bit for bit, for
// every curve, with and without dither, 3 and 4 channels, odd widths (the last pixel done alone), rows far down
// and columns far right (the dither hash's products wrap).
TEST(ColorQuantizer, VectorRowsGiveExactlyTheCodesOfOneValueAtATime) {
  if (!ColorQuantizer::vector_path_available()) GTEST_SKIP() << "this CPU has no AVX2: to8_row is to8_row_portable";
  struct Curve {
    Transfer transfer;
    double gamma;
  };
  for (const Curve curve : {Curve{Transfer::srgb, 2.2}, Curve{Transfer::gamma, 2.2}, Curve{Transfer::gamma, 1.0},
                            Curve{Transfer::gamma, 1.8}, Curve{Transfer::gamma, 2.6}}) {
    const std::vector<float> values = probe_values(curve.transfer, curve.gamma);
    for (const bool dither : {true, false}) {
      const ColorQuantizer quantizer(curve.transfer, curve.gamma, dither);
      for (const int width : {1, 2, 7, 800, 70001}) {
        for (const bool runs : {false, true}) {
          int height = 0;
          const std::vector<float> pixels = runs ? as_runs(values, width, height) : as_pixels(values, width, height);
          for (const int channels : {3, 4}) {
            const std::size_t row_codes = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
            std::vector<std::uint8_t> vector_codes(row_codes), portable_codes(row_codes);
            const int rows = width < 7 ? std::min(height, 4000) : height;
            for (int row = 0; row < rows; ++row) {
              // Rows numbered far apart too, as a tall frame's are.
              const int y = row * 7919 + (row % 2) * 1000003;
              const float* rgba = pixels.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width) * 4;
              quantizer.to8_row(rgba, width, y, channels, vector_codes.data());
              quantizer.to8_row_portable(rgba, width, y, channels, portable_codes.data());
              if (vector_codes != portable_codes) {
                std::size_t at = 0;
                while (vector_codes[at] == portable_codes[at]) ++at;
                const std::size_t pixel = at / static_cast<std::size_t>(channels);
                FAIL() << fmt::format(
                    "gamma {} ({}), dither {}, width {}, {} channels, {}, row {}: code {} of the row is {}, to8 gives "
                    "{} for {:a}",
                    curve.gamma, curve.transfer == Transfer::srgb ? "sRGB" : "power", dither, width, channels,
                    runs ? "in runs" : "one by one", y, at, vector_codes[at], portable_codes[at],
                    rgba[pixel * 4 + at % static_cast<std::size_t>(channels)]);
              }
            }
          }
        }
      }
    }
  }
}

// to8_row tells whether every value it quantised was finite, so that the PNG writer can skip check_finite's pass:
// a NaN or an infinity in any colour lane (in the eight-lane body or the last odd pixel) makes it false, in the
// alpha lane only when alpha is written.
TEST(ColorQuantizer, RowsTellWhetherEveryValueWasFinite) {
  const ColorQuantizer quantizer(Transfer::srgb, 2.2, true);
  const int width = 37;  // 32 in groups of eight, then a pair and an odd pixel
  std::vector<std::uint8_t> codes(static_cast<std::size_t>(width) * 4);
  for (const bool portable : {false, true}) {
    const auto row_is_finite = [&](const std::vector<float>& rgba, int channels) {
      return portable ? quantizer.to8_row_portable(rgba.data(), width, 3, channels, codes.data())
                      : quantizer.to8_row(rgba.data(), width, 3, channels, codes.data());
    };
    const std::vector<float> fine(static_cast<std::size_t>(width) * 4, 0.5f);
    EXPECT_TRUE(row_is_finite(fine, 3));
    EXPECT_TRUE(row_is_finite(fine, 4));
    for (const int pixel : {0, 13, 31, 34, 36}) {
      for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()}) {
        for (int channel = 0; channel < 4; ++channel) {
          std::vector<float> rgba = fine;
          rgba[static_cast<std::size_t>(pixel) * 4 + static_cast<std::size_t>(channel)] = bad;
          const std::string what =
              fmt::format("{} at pixel {} channel {}{}", bad, pixel, channel, portable ? ", portable" : "");
          EXPECT_FALSE(row_is_finite(rgba, 4)) << what;
          EXPECT_EQ(row_is_finite(rgba, 3), channel == 3) << what;
        }
      }
    }
    std::vector<float> largest = fine;
    largest[5] = std::numeric_limits<float>::max();
    largest[6] = -std::numeric_limits<float>::max();
    EXPECT_TRUE(row_is_finite(largest, 3)) << "the largest floats are finite";
  }
}

// The portable row is to8 value by value, alpha through alpha_to8: the reference itself is what the codecs use.
TEST(ColorQuantizer, PortableRowsAreToEightValueByValue) {
  const ColorQuantizer quantizer(Transfer::srgb, 2.2, true);
  const std::vector<float> rgba = {0.2f, 0.5f, 0.8f, 0.25f, 1.0f, 0.0f, 0.0031f, 1.0f, 0.7f, 0.7f, 0.7f, 0.0f};
  std::vector<std::uint8_t> codes(12);
  quantizer.to8_row_portable(rgba.data(), 3, 41, 4, codes.data());
  for (int x = 0; x < 3; ++x) {
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(codes[static_cast<std::size_t>(x * 4 + c)],
                quantizer.to8(rgba[static_cast<std::size_t>(x * 4 + c)], x, 41, c));
    EXPECT_EQ(codes[static_cast<std::size_t>(x * 4 + 3)],
              ColorQuantizer::alpha_to8(rgba[static_cast<std::size_t>(x * 4 + 3)]));
  }
  std::vector<std::uint8_t> rgb(9);
  quantizer.to8_row_portable(rgba.data(), 3, 41, 3, rgb.data());
  for (int x = 0; x < 3; ++x)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(rgb[static_cast<std::size_t>(x * 3 + c)], codes[static_cast<std::size_t>(x * 4 + c)]);
}

}  // namespace
}  // namespace glint
