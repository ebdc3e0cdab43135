#pragma once
// What the image I/O tests share (image_io_test.cpp, image_io_exr_test.cpp): quantisation probes, a PNG read by hand
// and by libpng's simplified API, and a fixture with a folder of its own.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "renderer/image/color.h"
#include "renderer/image/image_io.h"

namespace glint::image_io_test {
namespace fs = std::filesystem;

inline int srgb_code(double linear, int max_code) {
  return static_cast<int>(std::floor(srgb_encode(linear) * max_code + 0.5));
}

// Linear values that exercise quantisation: every 8-bit code exactly, the values exactly between two codes and
// one float either side of them (where a table-driven quantiser could part from the formula), and noise.
inline Image quantisation_probe(int width, int height) {
  Image image(width, height);
  std::vector<float> values;
  for (int code = 0; code <= 255; ++code) {
    values.push_back(static_cast<float>(srgb_decode(code / 255.0)));
    if (code < 255) {
      const auto middle = static_cast<float>(srgb_decode((code + 0.5) / 255.0));
      values.push_back(middle);
      values.push_back(std::nextafter(middle, 0.0f));
      values.push_back(std::nextafter(middle, 1.0f));
    }
  }
  std::mt19937 random(1234);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::size_t next = 0;
  for (float& v : image.rgba) v = next < values.size() ? values[next++] : unit(random);
  return image;
}

// The probe with every alpha 1: its colour is then the same premultiplied and straight, so the codes written are
// those of the probe's values themselves.
inline Image opaque(Image image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 1.0f;
  return image;
}

// Premultiplied images (docs/dev/architecture.md, "Alpha") whose straight colour is the probe's and whose alpha sits on
// 8-bit codes 0..255 in turn.
inline Image premultiplied_probe(int width, int height) {
  Image image = quantisation_probe(width, height);
  for (std::size_t i = 0, pixel = 0; i < image.rgba.size(); i += 4, ++pixel) {
    const float alpha = static_cast<float>(static_cast<double>(pixel % 256) / 255.0);
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i + c] *= alpha;
    image.rgba[i + 3] = alpha;
  }
  return image;
}

// What a straight-alpha integer file holds for one premultiplied pixel, and what reading it returns: the colour
// divided by alpha (in double, rounded to float; 0 where alpha is 0) encoded to its code, decoded and multiplied by
// alpha again.
inline void expect_straight_round_trip(const Image& original, const Image& back, int max_code,
                                       const std::string& what) {
  ASSERT_EQ(back.rgba.size(), original.rgba.size()) << what;
  for (std::size_t i = 0; i < original.rgba.size(); i += 4) {
    const double alpha = original.rgba[i + 3];
    const int alpha_code = static_cast<int>(std::floor(alpha * max_code + 0.5));
    const auto read_alpha = static_cast<float>(static_cast<double>(alpha_code) / max_code);
    ASSERT_FLOAT_EQ(back.rgba[i + 3], read_alpha) << what << " pixel " << i / 4;
    for (std::size_t c = 0; c < 3; ++c) {
      // The quotient is a float again before it is quantised, as every Image value is.
      const double straight = alpha > 0.0 ? static_cast<float>(original.rgba[i + c] / alpha) : 0.0;
      const int code = srgb_code(straight, max_code);
      const float expected = static_cast<float>(srgb_decode(static_cast<double>(code) / max_code)) * read_alpha;
      ASSERT_FLOAT_EQ(back.rgba[i + c], expected) << what << " sample " << i + c << " straight " << straight;
    }
  }
}
inline Image ramp(int width, int height, float alpha) {
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float* p = image.pixel(x, y);
      p[0] = static_cast<float>(x) / static_cast<float>(width - 1);
      p[1] = static_cast<float>(y) / static_cast<float>(height - 1);
      p[2] = 0.25f;
      p[3] = alpha;
    }
  }
  return image;
}
inline std::string read_bytes(const fs::path& file) {
  std::ifstream stream(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << stream.rdbuf();
  return bytes.str();
}

struct PngChunk {
  std::string type;
  std::string data;
};

// Walks the chunks of a PNG by hand, independent of libpng, to see what was really written.
inline std::vector<PngChunk> png_chunks(const fs::path& file) {
  const std::string bytes = read_bytes(file);
  std::vector<PngChunk> chunks;
  std::size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])); };
    const std::uint32_t length = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    chunks.push_back({bytes.substr(at + 4, 4), bytes.substr(at + 8, length)});
    at += 12 + length;
  }
  return chunks;
}

// PNG header fields through libpng's simplified API (no setjmp needed).
struct PngFacts {
  png_uint_32 width = 0, height = 0, format = 0;
};
inline PngFacts png_facts(const fs::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, file.c_str())) << image.message;
  PngFacts facts{image.width, image.height, image.format};
  png_image_free(&image);
  return facts;
}

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device entropy;
    folder_ = fs::temp_directory_path() / ("glint-image-" + std::string(info->name()) + "-" +
                                           std::to_string(::getpid()) + "-" + std::to_string(entropy()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }
  fs::path file(const std::string& name) const { return folder_ / name; }
  fs::path folder_;
};

}  // namespace glint::image_io_test
