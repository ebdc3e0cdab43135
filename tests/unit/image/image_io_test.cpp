#include "renderer/image/image_io.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/color.h"
#include "renderer/image/png_codec.h"
#include "renderer/image/quantize.h"

namespace glint {
namespace {
namespace fs = std::filesystem;

int srgb_code(double linear, int max_code) {
  return static_cast<int>(std::floor(srgb_encode(linear) * max_code + 0.5));
}

// Linear values that exercise quantisation: every 8-bit code exactly, the values exactly between two codes and
// one float either side of them (where a table-driven quantiser could part from the formula), and noise.
Image quantisation_probe(int width, int height) {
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
Image opaque(Image image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 1.0f;
  return image;
}

// Premultiplied images (docs/dev/architecture.md, "Alpha") whose straight colour is the probe's and whose alpha sits on
// 8-bit codes 0..255 in turn.
Image premultiplied_probe(int width, int height) {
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
void expect_straight_round_trip(const Image& original, const Image& back, int max_code, const std::string& what) {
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

Image ramp(int width, int height, float alpha) {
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

std::string read_bytes(const fs::path& file) {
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
std::vector<PngChunk> png_chunks(const fs::path& file) {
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
PngFacts png_facts(const fs::path& file) {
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

// ---------------------------------------------------------------- format choice

TEST(ImageIoFormat, ChoosesByExtension) {
  EXPECT_EQ(output_format("a/b.png"), ImageFormat::png);
  EXPECT_EQ(output_format("B.PNG"), ImageFormat::png);
  EXPECT_EQ(output_format("x.exr"), ImageFormat::exr);
  EXPECT_EQ(output_format("x.tif"), ImageFormat::tiff);
  EXPECT_EQ(output_format("x.tiff"), ImageFormat::tiff);
  EXPECT_EQ(output_format("x.jpg"), ImageFormat::jpeg);
  EXPECT_EQ(output_format("x.JPEG"), ImageFormat::jpeg);
}

TEST(ImageIoFormat, UnknownExtensionIsAUsageError) {
  try {
    output_format("frame.xyz");
    FAIL() << "no error for .xyz";
  } catch (const UsageError& error) {
    EXPECT_EQ(error.code(), ExitCode::usage);
    EXPECT_EQ(error.message(), "unsupported output format '.xyz' (use .png, .exr, .tif or .jpg)");
  }
  EXPECT_THROW(output_format("frame"), UsageError);
}

// ---------------------------------------------------------------- PNG

TEST_F(ImageIoTest, Png8RoundTripIsExactToTheLevel) {
  const Image original = opaque(quantisation_probe(64, 20));
  EncodeOptions options;
  options.write_alpha = true;
  write_image(original, file("probe.png"), ImageFormat::png, options);
  const Image back = read_image(file("probe.png"));
  ASSERT_EQ(back.width, original.width);
  ASSERT_EQ(back.height, original.height);
  for (std::size_t i = 0; i < original.rgba.size(); ++i) {
    const bool alpha = i % 4 == 3;
    const int expected = alpha ? 255 : srgb_code(original.rgba[i], 255);
    const double decoded = alpha ? 1.0 : srgb_decode(expected / 255.0);
    ASSERT_FLOAT_EQ(back.rgba[i], static_cast<float>(decoded)) << "sample " << i << " value " << original.rgba[i];
  }
  // Written again, the decoded image gives the same file: codes survive the float round trip.
  write_image(back, file("again.png"), ImageFormat::png, options);
  EXPECT_EQ(read_bytes(file("again.png")), read_bytes(file("probe.png")));
}

TEST_F(ImageIoTest, PngStoresStraightColourAndReadsBackPremultiplied) {
  const Image original = premultiplied_probe(64, 20);
  EncodeOptions options;
  options.write_alpha = true;
  write_image(original, file("probe.png"), ImageFormat::png, options);
  expect_straight_round_trip(original, read_image(file("probe.png")), 255, "8-bit");
  // Premultiplied on read and divided again on write, every code survives: the same file.
  write_image(read_image(file("probe.png")), file("again.png"), ImageFormat::png, options);
  EXPECT_EQ(read_bytes(file("again.png")), read_bytes(file("probe.png")));
  options.bit_depth = 16;
  write_image(original, file("probe16.png"), ImageFormat::png, options);
  expect_straight_round_trip(original, read_image(file("probe16.png")), 65535, "16-bit");
}

TEST_F(ImageIoTest, Png16RoundTripIsExactToTheLevel) {
  const Image original = opaque(quantisation_probe(64, 20));
  EncodeOptions options;
  options.bit_depth = 16;
  options.write_alpha = true;
  write_image(original, file("probe16.png"), ImageFormat::png, options);
  EXPECT_EQ(png_facts(file("probe16.png")).format & PNG_FORMAT_FLAG_LINEAR, 0u + PNG_FORMAT_FLAG_LINEAR)
      << "a 16-bit file";
  const Image back = read_image(file("probe16.png"));
  for (std::size_t i = 0; i < original.rgba.size(); ++i) {
    const bool alpha = i % 4 == 3;
    const int expected = alpha ? 65535 : srgb_code(original.rgba[i], 65535);
    const double decoded = alpha ? 1.0 : srgb_decode(expected / 65535.0);
    ASSERT_FLOAT_EQ(back.rgba[i], static_cast<float>(decoded)) << "sample " << i;
    if (!alpha) {
      ASSERT_EQ(srgb_code(back.rgba[i], 65535), expected) << "sample " << i;
    }
  }
}

TEST_F(ImageIoTest, PngIsTaggedSrgbOrGamma) {
  const Image image = ramp(16, 16, 1.0f);
  write_image(image, file("srgb.png"), ImageFormat::png, {});
  bool has_srgb = false;
  for (const PngChunk& chunk : png_chunks(file("srgb.png"))) has_srgb |= chunk.type == "sRGB";
  EXPECT_TRUE(has_srgb);

  EncodeOptions gamma;
  gamma.transfer = Transfer::gamma;
  gamma.gamma = 2.2;
  write_image(image, file("gamma.png"), ImageFormat::png, gamma);
  bool has_gama = false;
  for (const PngChunk& chunk : png_chunks(file("gamma.png"))) {
    EXPECT_NE(chunk.type, "sRGB");
    if (chunk.type == "gAMA") {
      has_gama = true;
      ASSERT_EQ(chunk.data.size(), 4u);
      const auto byte = [&](int i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(chunk.data[i])); };
      EXPECT_EQ(byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3), 45455u);  // 1/2.2 in 1e-5 units
    }
  }
  EXPECT_TRUE(has_gama);
  // The gAMA chunk is honoured on read: the gamma-encoded codes decode back with 2.2, not with sRGB.
  const Image back = read_image(file("gamma.png"));
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    const int code = static_cast<int>(std::floor(gamma_encode(image.rgba[i], 2.2) * 255.0 + 0.5));
    ASSERT_NEAR(back.rgba[i], gamma_decode(code / 255.0, 2.2), 1e-6) << "sample " << i;
  }
}

// The codes of one 8-bit RGBA PNG's pixels as libpng's simplified API reads them, apart from glint's reader.
std::vector<unsigned char> png_rgba8_codes(const fs::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, file.c_str())) << image.message;
  image.format = PNG_FORMAT_RGBA;  // 8-bit sRGB: libpng returns the stored codes, not premultiplied
  std::vector<unsigned char> codes(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, codes.data(), 0, nullptr)) << image.message;
  return codes;
}

TEST_F(ImageIoTest, AlphaIsWrittenOnlyWhenAsked) {
  // Premultiplied (docs/dev/architecture.md, "Alpha"): the ramp's straight colour times alpha 0.25.
  Image image = ramp(8, 8, 0.25f);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i + c] *= 0.25f;
  }
  write_image(image, file("opaque.png"), ImageFormat::png, {});
  EXPECT_EQ(png_facts(file("opaque.png")).format & PNG_FORMAT_FLAG_ALPHA, 0u);
  EXPECT_EQ(read_image(file("opaque.png")).pixel(3, 3)[3], 1.0f);
  // Without alpha the colour is stored as it is: the image over black.
  EXPECT_EQ(srgb_code(read_image(file("opaque.png")).pixel(7, 0)[0], 255), srgb_code(0.25, 255));

  EncodeOptions with_alpha;
  with_alpha.write_alpha = true;
  write_image(image, file("alpha.png"), ImageFormat::png, with_alpha);
  EXPECT_NE(png_facts(file("alpha.png")).format & PNG_FORMAT_FLAG_ALPHA, 0u);
  // PNG alpha is straight: pixel (7, 0) is straight red 1 at alpha 0.25 * 255 = 63.75, rounded to 64.
  const std::vector<unsigned char> codes = png_rgba8_codes(file("alpha.png"));
  EXPECT_EQ(codes[7 * 4 + 0], 255);
  EXPECT_EQ(codes[7 * 4 + 2], srgb_code(0.25, 255));  // the ramp's straight blue
  EXPECT_EQ(codes[7 * 4 + 3], 64);
  const Image back = read_image(file("alpha.png"));
  EXPECT_NEAR(back.pixel(3, 3)[3], 64.0 / 255.0, 1e-7);
  EXPECT_NEAR(back.pixel(7, 0)[0], 64.0 / 255.0, 1e-7) << "read back premultiplied";

  write_image(image, file("opaque.exr"), ImageFormat::exr, {});
  EXPECT_EQ(read_image(file("opaque.exr")).pixel(3, 3)[3], 1.0f);
  write_image(image, file("alpha.exr"), ImageFormat::exr, with_alpha);
  // OpenEXR's alpha is associated: the premultiplied values are stored as they are.
  EXPECT_EQ(read_image(file("alpha.exr")).pixel(3, 3)[3], 0.25f);
  EXPECT_EQ(read_image(file("alpha.exr")).pixel(7, 0)[0], 0.25f);
}

// --png-level trades size for time only: every level decodes to the same pixels; 0 stores (the largest file)
// and 9 is no larger than 1. (zlib is not monotonic level by level on small data: 6 can beat 9 by a few bytes.)
TEST_F(ImageIoTest, PngLevelChangesTheSizeNotThePixels) {
  const Image image = ramp(256, 128, 1.0f);
  std::map<int, std::uintmax_t> sizes;
  std::vector<float> pixels;
  for (const int level : {0, 1, 6, 9}) {
    EncodeOptions options;
    options.png_level = level;
    const fs::path target = file("level" + std::to_string(level) + ".png");
    write_image(image, target, ImageFormat::png, options);
    const Image back = read_image(target);
    if (pixels.empty()) pixels = back.rgba;
    EXPECT_EQ(back.rgba, pixels) << "level " << level;
    sizes[level] = fs::file_size(target);
  }
  EXPECT_GT(sizes[0], sizes[1]);
  EXPECT_GT(sizes[0], 256u * 128u * 3u) << "level 0 stores the rows uncompressed";
  EXPECT_LE(sizes[9], sizes[1]);
}

// The IDAT chunks of a PNG file joined: the image's zlib stream.
std::string idat_stream(const std::string& png) {
  std::string stream;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const auto byte = [&png](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[i])); };
    const std::uint32_t length = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    if (png.compare(at + 4, 4, "IDAT") == 0) stream += png.substr(at + 8, length);
    at += 12 + length;
  }
  return stream;
}

// The stream inflated by zlib itself, which checks the Adler-32 at its end: empty if the stream is not valid.
std::string inflated(const std::string& stream, std::size_t expected_size) {
  std::string out(expected_size + 1, '\0');
  uLongf size = out.size();
  if (uncompress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(stream.data()),
                 stream.size()) != Z_OK)
    return {};
  out.resize(size);
  return out;
}

TEST_F(ImageIoTest, PngSegmentsDeflatedApartMakeOneValidStream) {
  // Tall enough for every count below to split it; rows of noise, so that the segments' streams differ.
  const Image image = premultiplied_probe(37, 7 * 70);
  for (const int bits : {8, 16}) {
    for (const bool alpha : {false, true}) {
      EncodeOptions options;
      options.bit_depth = bits;
      options.write_alpha = alpha;
      const std::size_t row_bytes = std::size_t{37} * (alpha ? 4u : 3u) * static_cast<std::size_t>(bits / 8);
      const std::size_t filtered_size = (row_bytes + 1) * 7 * 70;
      std::string one_piece;
      std::vector<float> pixels;
      for (const int segments : {1, 2, 3, 7}) {
        const std::string what = fmt::format("{}-bit, alpha {}, {} segments", bits, alpha, segments);
        const fs::path target = file(fmt::format("segments{}.png", segments));
        image_io_detail::write_png(image, target, options, segments);
        const std::string data = inflated(idat_stream(read_bytes(target)), filtered_size);
        ASSERT_EQ(data.size(), filtered_size) << what << ": zlib refuses the joined stream or its checksum";
        // The same filtered rows whatever the split, so the same pixels.
        if (one_piece.empty()) one_piece = data;
        EXPECT_TRUE(data == one_piece) << what;
        const Image back = read_image(target);
        if (pixels.empty()) pixels = back.rgba;
        EXPECT_EQ(back.rgba, pixels) << what;
      }
    }
  }
}

// Encoding while drawing (docs/dev/architecture.md): the image data made as the rows become final is the data
// write_image makes from the finished frame, byte for byte, for 8 and 16 bits, dithered or not. Rows that are not
// final yet hold NaN, so any read of them too early would change the file (or be refused).
TEST_F(ImageIoTest, PngDataMadeWhileDrawingIsTheSameFile) {
  const Image finished = quantisation_probe(53, 9 * 64 + 11);  // 9 segments, the last longer
  for (const int bits : {8, 16}) {
    for (const bool dither : {true, false}) {
      EncodeOptions options;
      options.bit_depth = bits;
      options.dither = dither;
      options.metadata = {{"Software", "glint test"}};
      const std::string what = fmt::format("{}-bit, dither {}", bits, dither);
      Image frame(finished.width, finished.height);
      std::fill(frame.rgba.begin(), frame.rgba.end(), std::numeric_limits<float>::quiet_NaN());
      StreamedPngData made(frame, options);
      // Bands of 25 rows from the top, each told final once it is written, while the encoder's threads wait; the
      // pause gives them the time to read what they should not.
      const std::size_t row_floats = std::size_t{53} * 4;
      for (int first = 0; first < frame.height; first += 25) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        const int last = std::min(frame.height, first + 25);
        std::copy(finished.rgba.begin() + static_cast<std::ptrdiff_t>(row_floats * first),
                  finished.rgba.begin() + static_cast<std::ptrdiff_t>(row_floats * last),
                  frame.rgba.begin() + static_cast<std::ptrdiff_t>(row_floats * first));
        made.rows_final(last);
      }
      ASSERT_TRUE(made.serves(frame, options)) << what;
      write_image(frame, file("streamed.png"), ImageFormat::png, options, &made);
      write_image(finished, file("after.png"), ImageFormat::png, options);
      EXPECT_EQ(read_bytes(file("streamed.png")), read_bytes(file("after.png"))) << what;
    }
  }
}

// It serves only the buffer and the options it was made for, and nothing once abandoned: write_image then makes
// the data itself, and the file is still right.
TEST_F(ImageIoTest, PngDataMadeWhileDrawingServesOnlyItsFrameAndOptions) {
  const Image frame = quantisation_probe(40, 130);
  EncodeOptions options;
  write_image(frame, file("plain.png"), ImageFormat::png, options);
  {
    StreamedPngData made(frame, options);
    made.rows_final(frame.height);
    EncodeOptions other = options;
    other.png_level = 6;
    EXPECT_FALSE(made.serves(frame, other));
    other = options;
    other.dither = !options.dither;
    EXPECT_FALSE(made.serves(frame, other));
    const Image copy = frame;
    EXPECT_FALSE(made.serves(copy, options)) << "another buffer with the same pixels";
    EXPECT_TRUE(made.serves(frame, options));
    write_image(frame, file("served.png"), ImageFormat::png, options, &made);
    EXPECT_EQ(read_bytes(file("served.png")), read_bytes(file("plain.png")));
  }
  {
    StreamedPngData abandoned(frame, options);
    abandoned.rows_final(64);
    abandoned.abandon();  // returns: its threads do not wait for rows that will never come
    EXPECT_FALSE(abandoned.serves(frame, options));
    write_image(frame, file("after-abandon.png"), ImageFormat::png, options, &abandoned);
    EXPECT_EQ(read_bytes(file("after-abandon.png")), read_bytes(file("plain.png")));
  }
  { StreamedPngData never_finished(frame, options); }  // the destructor abandons it: no hang
  EncodeOptions exposed = options;
  exposed.exposure = 1.0;
  EXPECT_FALSE(StreamedPngData::can_serve(exposed));
  EncodeOptions with_alpha = options;
  with_alpha.write_alpha = true;
  EXPECT_FALSE(StreamedPngData::can_serve(with_alpha));
}

// The tables are built once per curve and shared (a batch pays for them once): the same curve gives the same
// object, another curve another, and the shared one quantises exactly as one built afresh.
TEST_F(ImageIoTest, QuantizerTablesAreSharedPerCurve) {
  const auto srgb = image_io_detail::ColorQuantizer::shared(Transfer::srgb, 2.2, true);
  EXPECT_EQ(srgb.get(), image_io_detail::ColorQuantizer::shared(Transfer::srgb, 2.2, true).get());
  EXPECT_NE(srgb.get(), image_io_detail::ColorQuantizer::shared(Transfer::srgb, 2.2, false).get());
  const auto gamma = image_io_detail::ColorQuantizer::shared(Transfer::gamma, 1.8, true);
  EXPECT_NE(gamma.get(), srgb.get());
  for (const double g : {1.0, 1.5, 2.0, 2.4, 2.6}) image_io_detail::ColorQuantizer::shared(Transfer::gamma, g, true);
  // Five other curves since: the first has gone, and still quantises as before where it is held.
  EXPECT_NE(image_io_detail::ColorQuantizer::shared(Transfer::srgb, 2.2, true).get(), srgb.get());
  const image_io_detail::ColorQuantizer fresh_gamma(Transfer::gamma, 1.8, true);
  const image_io_detail::ColorQuantizer fresh_srgb(Transfer::srgb, 2.2, true);
  for (int i = 0; i <= 4096; ++i) {
    const float value = static_cast<float>(i) / 4096.0f;
    ASSERT_EQ(gamma->to8(value, i % 61, i / 61, i % 3), fresh_gamma.to8(value, i % 61, i / 61, i % 3)) << value;
    ASSERT_EQ(srgb->to8(value, i, 7, 1), fresh_srgb.to8(value, i, 7, 1)) << value;
  }
}

TEST_F(ImageIoTest, MetadataIsStoredAsPngText) {
  EncodeOptions options;
  options.metadata = {{"Software", "glint 0.1.0"},
                      {"Scene", "scenes/crates.json"},
                      {"GL renderer", "llvmpipe (LLVM 15.0.6, 256 bits)"},
                      {"Comment", "caf\xc3\xa9 au lait"}};  // not ASCII: goes to iTXt
  write_image(ramp(4, 4, 1.0f), file("meta.png"), ImageFormat::png, options);

  std::map<std::string, std::string> text;
  std::map<std::string, std::string> chunk_of;
  for (const PngChunk& chunk : png_chunks(file("meta.png"))) {
    if (chunk.type != "tEXt" && chunk.type != "iTXt") continue;
    const std::size_t end_of_key = chunk.data.find('\0');
    ASSERT_NE(end_of_key, std::string::npos);
    const std::string key = chunk.data.substr(0, end_of_key);
    chunk_of[key] = chunk.type;
    if (chunk.type == "tEXt") text[key] = chunk.data.substr(end_of_key + 1);
  }
  EXPECT_EQ(text["Software"], "glint 0.1.0");
  EXPECT_EQ(text["Scene"], "scenes/crates.json");
  EXPECT_EQ(text["GL renderer"], "llvmpipe (LLVM 15.0.6, 256 bits)");
  EXPECT_EQ(chunk_of["Comment"], "iTXt");

  const auto read_back = read_image_metadata(file("meta.png"));
  EXPECT_EQ(read_back, options.metadata);
}

// A PNG made of chunks, each with its CRC: the signature, then type and data per chunk.
std::string png_of_chunks(const std::vector<PngChunk>& chunks) {
  std::string bytes = "\x89PNG\r\n\x1a\n";
  for (const PngChunk& chunk : chunks) {
    const auto length = static_cast<std::uint32_t>(chunk.data.size());
    for (int shift = 24; shift >= 0; shift -= 8) bytes += static_cast<char>(length >> shift & 0xff);
    const std::string typed = chunk.type + chunk.data;
    bytes += typed;
    const auto crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(typed.data()), static_cast<uInt>(typed.size())));
    for (int shift = 24; shift >= 0; shift -= 8) bytes += static_cast<char>(crc >> shift & 0xff);
  }
  return bytes;
}

// Issue 29: reading a PNG's metadata reads its text chunks, never its pixels: a file whose image data is broken
// still gives its text, a zTXt chunk after the image data is inflated, and a text chunk with a bad CRC is an error.
TEST_F(ImageIoTest, PngMetadataIsReadWithoutDecodingThePixels) {
  EncodeOptions options;
  options.metadata = {{"Software", "glint 0.1.0"}, {"Comment", "caf\xc3\xa9"}};
  write_image(ramp(4, 4, 1.0f), file("meta.png"), ImageFormat::png, options);
  std::vector<PngChunk> chunks = png_chunks(file("meta.png"));
  const std::string note = "a note after the image data";
  std::string compressed(compressBound(note.size()), '\0');
  uLongf compressed_size = compressed.size();
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
                     reinterpret_cast<const Bytef*>(note.data()), note.size()),
            Z_OK);
  compressed.resize(compressed_size);
  for (PngChunk& chunk : chunks) {
    if (chunk.type == "IDAT") chunk.data.assign(chunk.data.size(), '\x55');  // no longer a zlib stream
  }
  chunks.insert(chunks.end() - 1, PngChunk{"zTXt", std::string("Note") + '\0' + '\0' + compressed});
  {
    std::ofstream out(file("broken.png"), std::ios::binary);
    out << png_of_chunks(chunks);
  }
  EXPECT_THROW(read_image(file("broken.png")), InputError);
  std::map<std::string, std::string> expected = options.metadata;
  expected["Note"] = note;
  EXPECT_EQ(read_image_metadata(file("broken.png")), expected);

  std::string bad_crc = read_bytes(file("meta.png"));
  const std::size_t text_at = bad_crc.find("tEXtSoftware");
  ASSERT_NE(text_at, std::string::npos);
  bad_crc[text_at + 13] ^= 1;  // a byte of the value: the chunk's CRC no longer matches
  {
    std::ofstream out(file("bad_crc.png"), std::ios::binary);
    out << bad_crc;
  }
  EXPECT_THROW(read_image_metadata(file("bad_crc.png")), InputError);
  // A file cut inside its last chunk's CRC is an error, never a read past its end (ASan sees that one).
  std::string cut = png_of_chunks({PngChunk{"tEXt", std::string("a") + '\0' + "bc"}});
  cut.resize(cut.size() - 4);
  {
    std::ofstream out(file("cut.png"), std::ios::binary);
    out << cut;
  }
  EXPECT_THROW(read_image_metadata(file("cut.png")), InputError);
}

TEST_F(ImageIoTest, InvalidMetadataKeyIsRefused) {
  EncodeOptions options;
  options.metadata = {{" leading space", "x"}};
  EXPECT_THROW(write_image(ramp(4, 4, 1.0f), file("bad.png"), ImageFormat::png, options), OutputError);
}

TEST_F(ImageIoTest, DitherIsUnbiased) {
  // A flat colour a tenth of a level above code 100: rounding gives 100 everywhere; the dither must give
  // 100.1 on average (a choice between the two nearest codes alone would give ~100.18). 3 x 256 x 256 samples of
  // a triangular dither: the standard error of the mean is ~0.001 level.
  EncodeOptions dithered;
  dithered.dither = true;
  Image flat(256, 256);
  for (float& v : flat.rgba) v = static_cast<float>(srgb_decode(100.1 / 255.0));
  write_image(flat, file("flat.png"), ImageFormat::png, dithered);
  const Image back = read_image(file("flat.png"));
  double sum = 0.0;
  int lowest = 255, highest = 0;
  for (std::size_t i = 0; i < back.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const int code = srgb_code(back.rgba[i], 255);
    sum += code;
    lowest = std::min(lowest, code);
    highest = std::max(highest, code);
  }
  EXPECT_NEAR(sum / (3.0 * 256 * 256), 100.1, 0.01);
  EXPECT_EQ(lowest, 99) << "a triangular dither reaches one code below";
  EXPECT_EQ(highest, 101);
}

TEST_F(ImageIoTest, DitherKeepsExactCodesAndBreaksUpBands) {
  EncodeOptions dithered;
  dithered.dither = true;

  // A flat colour exactly on a code stays that code everywhere.
  Image flat(32, 32);
  for (float& value : flat.rgba) value = static_cast<float>(srgb_decode(100 / 255.0));
  write_image(flat, file("flat.png"), ImageFormat::png, dithered);
  const Image flat_back = read_image(file("flat.png"));
  for (std::size_t i = 0; i < flat_back.rgba.size(); ++i) {
    if (i % 4 == 3) continue;  // alpha was not written: it reads as 1
    ASSERT_EQ(srgb_code(flat_back.rgba[i], 255), 100) << "sample " << i;
  }

  // docs/dev/numerics.md, "Dither": a slow 0.200 -> 0.210 ramp bands into long flat runs without dither.
  Image slow(1000, 4);
  for (int y = 0; y < slow.height; ++y)
    for (int x = 0; x < slow.width; ++x)
      for (int c = 0; c < 3; ++c) slow.pixel(x, y)[c] = 0.2f + 0.01f * static_cast<float>(x) / 999.0f;
  const auto longest_run = [](const Image& image) {
    int longest = 0;
    int run = 0;
    int previous = -1;
    for (int x = 0; x < image.width; ++x) {
      const int code = srgb_code(image.pixel(x, 1)[0], 255);
      run = code == previous ? run + 1 : 1;
      previous = code;
      longest = std::max(longest, run);
    }
    return longest;
  };
  write_image(slow, file("banded.png"), ImageFormat::png, {});
  write_image(slow, file("dithered.png"), ImageFormat::png, dithered);
  const Image banded = read_image(file("banded.png"));
  const Image smooth = read_image(file("dithered.png"));
  EXPECT_GT(longest_run(banded), 300);
  EXPECT_LT(longest_run(smooth), 80);

  // Dither keeps the mean: averaged over the ramp, the encoded codes track the exact encoded values.
  double exact = 0.0;
  double mean = 0.0;
  for (int x = 0; x < slow.width; ++x) {
    exact += srgb_encode(slow.pixel(x, 1)[0]) * 255.0;
    mean += srgb_code(smooth.pixel(x, 1)[0], 255);
  }
  EXPECT_NEAR(mean / slow.width, exact / slow.width, 0.05);

  // The seed is fixed: the same image gives the same bytes.
  write_image(slow, file("dithered-again.png"), ImageFormat::png, dithered);
  EXPECT_EQ(read_bytes(file("dithered-again.png")), read_bytes(file("dithered.png")));
}

TEST_F(ImageIoTest, UnsupportedBitDepthIsAUsageError) {
  EncodeOptions options;
  options.bit_depth = 12;
  EXPECT_THROW(write_image(ramp(4, 4, 1.0f), file("x.png"), ImageFormat::png, options), UsageError);
}

// ---------------------------------------------------------------- EXR

TEST_F(ImageIoTest, ExrFloatRoundTripIsExact) {
  Image image = quantisation_probe(32, 8);
  image.pixel(0, 0)[0] = 1e6f;
  image.pixel(1, 0)[1] = -3.5f;
  image.pixel(2, 0)[2] = 1e-30f;
  image.pixel(3, 0)[0] = 70000.0f;
  EncodeOptions options;
  options.exr_type = ExrType::float32;
  options.write_alpha = true;
  write_image(image, file("float.exr"), ImageFormat::exr, options);
  const Image back = read_image(file("float.exr"));
  ASSERT_EQ(back.width, image.width);
  ASSERT_EQ(back.height, image.height);
  EXPECT_EQ(back.rgba, image.rgba);
}

TEST_F(ImageIoTest, ExrHalfRoundTripIsWithinHalfPrecision) {
  const Image image = quantisation_probe(32, 8);
  EncodeOptions options;
  options.write_alpha = true;
  write_image(image, file("half.exr"), ImageFormat::exr, options);
  const Image back = read_image(file("half.exr"));
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    // Half has an 11-bit significand: relative error <= 2^-11; below 2^-14 it is absolute (subnormals).
    const double tolerance = std::max(std::abs(image.rgba[i]) * std::ldexp(1.0, -11), std::ldexp(1.0, -25));
    ASSERT_NEAR(back.rgba[i], image.rgba[i], tolerance) << "sample " << i;
  }
  // Values a half holds exactly come back exactly.
  Image exact(2, 1);
  exact.rgba = {0.5f, 0.25f, 1024.0f, 1.0f, -2.0f, 0.0f, 65504.0f, 0.125f};
  write_image(exact, file("exact.exr"), ImageFormat::exr, options);
  EXPECT_EQ(read_image(file("exact.exr")).rgba, exact.rgba);
}

TEST_F(ImageIoTest, ExrHalfClampsBeyondItsRangeInsteadOfInf) {
  Image image(4, 1);
  image.rgba = {1e6f, -1e6f, 65519.0f, 1.0f, 70000.0f, 65520.0f, 3.0e38f, 1.0f,
                0.5f, 0.5f,  0.5f,     1.0f, 0.5f,     0.5f,     0.5f,    1.0f};
  write_image(image, file("hdr.exr"), ImageFormat::exr, {});
  const Image back = read_image(file("hdr.exr"));
  for (const float v : back.rgba) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(back.pixel(0, 0)[0], 65504.0f);
  EXPECT_EQ(back.pixel(0, 0)[1], -65504.0f);
  EXPECT_EQ(back.pixel(0, 0)[2], 65504.0f);
  EXPECT_EQ(back.pixel(1, 0)[0], 65504.0f);
  EXPECT_EQ(back.pixel(1, 0)[1], 65504.0f);
  EXPECT_EQ(back.pixel(1, 0)[2], 65504.0f);
  EXPECT_EQ(back.pixel(2, 0)[0], 0.5f);
}

TEST_F(ImageIoTest, MetadataIsStoredAsExrAttributes) {
  EncodeOptions options;
  options.metadata = {{"Software", "glint 0.1.0"}, {"glint:scene", "crates.json"}};
  write_image(ramp(4, 4, 1.0f), file("meta.exr"), ImageFormat::exr, options);
  const auto metadata = read_image_metadata(file("meta.exr"));
  EXPECT_EQ(metadata.at("Software"), "glint 0.1.0");
  EXPECT_EQ(metadata.at("glint:scene"), "crates.json");
}

// ---------------------------------------------------------------- NaN / Inf

TEST_F(ImageIoTest, NanIsRefusedWithThePixelAndNoFileIsWritten) {
  for (const std::string name : {"nan.png", "nan.exr", "nan.tif"}) {
    Image image = ramp(8, 6, 1.0f);
    image.pixel(5, 3)[1] = std::numeric_limits<float>::quiet_NaN();
    const fs::path target = file(name);
    try {
      write_image(image, target, output_format(target), {});
      FAIL() << "NaN written to " << name;
    } catch (const OutputError& error) {
      EXPECT_EQ(error.code(), ExitCode::output_failed);
      EXPECT_EQ(error.file(), target.string());
      EXPECT_NE(error.message().find("(x 5, y 3) channel G is NaN"), std::string::npos) << error.what();
    }
    EXPECT_FALSE(fs::exists(target)) << name;
  }
}

// PNG data made while drawing has seen every value as it was quantised, and write_image skips its own pass when
// they were all finite (docs/dev/architecture.md, "Encoding"): a NaN or an Inf anywhere in the colour, in any
// segment, must still be refused with the same message, for 8 and 16 bits; a NaN in the alpha that is not
// written is still no error.
TEST_F(ImageIoTest, NanIsRefusedThroughPngDataMadeWhileDrawing) {
  struct Bad {
    int x, y, channel;
    float value;
    const char* words;
  };
  for (const int bits : {8, 16}) {
    for (const Bad bad :
         {Bad{5, 3, 1, std::numeric_limits<float>::quiet_NaN(), "(x 5, y 3) channel G is NaN"},
          Bad{52, 600, 0, std::numeric_limits<float>::infinity(), "(x 52, y 600) channel R is +Inf"},
          Bad{51, 599, 2, -std::numeric_limits<float>::infinity(), "(x 51, y 599) channel B is -Inf"}}) {
      Image frame = quantisation_probe(53, 601);
      frame.pixel(bad.x, bad.y)[bad.channel] = bad.value;
      EncodeOptions options;
      options.bit_depth = bits;
      StreamedPngData made(frame, options);
      made.rows_final(frame.height);
      ASSERT_TRUE(made.serves(frame, options));
      EXPECT_FALSE(made.all_finite()) << bad.words;
      const fs::path target = file("streamed-bad.png");
      try {
        write_image(frame, target, ImageFormat::png, options, &made);
        FAIL() << bad.words << " written at " << bits << " bits";
      } catch (const OutputError& error) {
        EXPECT_NE(error.message().find(bad.words), std::string::npos) << error.what();
      }
      EXPECT_FALSE(fs::exists(target));
    }
    Image frame = quantisation_probe(53, 601);
    frame.pixel(7, 300)[3] = std::numeric_limits<float>::quiet_NaN();
    EncodeOptions options;
    options.bit_depth = bits;
    StreamedPngData made(frame, options);
    made.rows_final(frame.height);
    EXPECT_TRUE(made.all_finite()) << "the alpha is not written";
    EXPECT_NO_THROW(write_image(frame, file("streamed-alpha-nan.png"), ImageFormat::png, options, &made));
  }
}

TEST_F(ImageIoTest, InfinityIsRefusedEvenInAnExr) {
  Image image = ramp(8, 6, 1.0f);
  image.pixel(0, 5)[2] = -std::numeric_limits<float>::infinity();
  try {
    write_image(image, file("inf.exr"), ImageFormat::exr, {});
    FAIL() << "-Inf written";
  } catch (const OutputError& error) {
    EXPECT_NE(error.message().find("(x 0, y 5) channel B is -Inf"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(file("inf.exr")));
}

TEST_F(ImageIoTest, AlphaIsOnlyScannedWhenWritten) {
  Image image = ramp(4, 4, 1.0f);
  image.pixel(1, 1)[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NO_THROW(write_image(image, file("rgb.png"), ImageFormat::png, {}));
  EncodeOptions with_alpha;
  with_alpha.write_alpha = true;
  EXPECT_THROW(write_image(image, file("rgba.png"), ImageFormat::png, with_alpha), OutputError);
}

TEST_F(ImageIoTest, ErrorsNameTheFinalPathNotTheTemporary) {
  Image image = ramp(4, 4, 1.0f);
  image.pixel(0, 0)[0] = std::numeric_limits<float>::quiet_NaN();
  AtomicOutputs outputs;
  const fs::path temporary = outputs.reserve(file("final.png"));
  try {
    write_image(image, temporary, ImageFormat::png, {});
    FAIL() << "NaN written";
  } catch (const OutputError& error) {
    EXPECT_EQ(error.file(), file("final.png").string());
  }
}

TEST_F(ImageIoTest, AnUnwritablePathIsAnOutputError) {
  for (const std::string name : {"missing/x.png", "missing/x.exr", "missing/x.tif"}) {
    const fs::path target = file(name);
    EXPECT_THROW(write_image(ramp(4, 4, 1.0f), target, output_format(target), {}), OutputError) << name;
  }
}

// ---------------------------------------------------------------- reading errors

TEST_F(ImageIoTest, MissingAndUnreadableFilesAreInputErrors) {
  try {
    read_image(file("missing.png"));
    FAIL() << "read a missing file";
  } catch (const InputError& error) {
    EXPECT_EQ(error.code(), ExitCode::invalid_input);
    EXPECT_EQ(error.file(), file("missing.png").string());
    EXPECT_NE(error.message().find("No such file or directory"), std::string::npos) << error.what();
  }
  EXPECT_THROW(read_texture_rgba8(file("missing.png")), InputError);
  EXPECT_THROW(read_image_metadata(file("missing.exr")), InputError);
  EXPECT_THROW(read_image(folder_), InputError);

  std::ofstream(file("garbage.png")) << "this is not an image";
  EXPECT_THROW(read_image(file("garbage.png")), InputError);
  EXPECT_THROW(read_texture_rgba8(file("garbage.png")), InputError);

  // Truncated files: the header survives, the pixels do not.
  write_image(ramp(64, 64, 1.0f), file("whole.png"), ImageFormat::png, {});
  write_image(ramp(64, 64, 1.0f), file("whole.exr"), ImageFormat::exr, {});
  for (const std::string name : {"whole.png", "whole.exr"}) {
    const std::string bytes = read_bytes(file(name));
    const fs::path cut = file("cut-" + name);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    EXPECT_THROW(read_image(cut), InputError) << name;
  }
}

// ---------------------------------------------------------------- PNG layouts written by others

TEST_F(ImageIoTest, GrayAndPalettePngsAreExpandedToRgba) {
  png_image gray{};
  gray.version = PNG_IMAGE_VERSION;
  gray.width = 2;
  gray.height = 1;
  gray.format = PNG_FORMAT_GRAY;
  const unsigned char gray_pixels[] = {0, 200};
  ASSERT_TRUE(png_image_write_to_file(&gray, file("gray.png").c_str(), 0, gray_pixels, 0, nullptr)) << gray.message;
  const Image gray_back = read_image(file("gray.png"));
  ASSERT_EQ(gray_back.width, 2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(gray_back.pixel(1, 0)[c], srgb_decode(200 / 255.0), 1e-7);
  EXPECT_EQ(gray_back.pixel(1, 0)[3], 1.0f);

  png_image palette{};
  palette.version = PNG_IMAGE_VERSION;
  palette.width = 2;
  palette.height = 1;
  palette.format = PNG_FORMAT_RGBA_COLORMAP;
  palette.colormap_entries = 2;
  const unsigned char indices[] = {0, 1};
  const unsigned char colormap[] = {255, 0, 0, 255, 10, 20, 30, 128};
  ASSERT_TRUE(png_image_write_to_file(&palette, file("palette.png").c_str(), 0, indices, 0, colormap))
      << palette.message;
  const Image palette_back = read_image(file("palette.png"));
  EXPECT_EQ(srgb_code(palette_back.pixel(0, 0)[0], 255), 255);
  EXPECT_EQ(palette_back.pixel(0, 0)[3], 1.0f);
  EXPECT_NEAR(palette_back.pixel(1, 0)[3], 128 / 255.0, 1e-7) << "tRNS became alpha";
  EXPECT_EQ(srgb_code(palette_back.pixel(1, 0)[1] / palette_back.pixel(1, 0)[3], 255), 20) << "premultiplied";

  const Rgba8Image texture = read_texture_rgba8(file("gray.png"));
  ASSERT_EQ(texture.rgba.size(), 8u);
  EXPECT_EQ(texture.rgba[4], 200);
  EXPECT_EQ(texture.rgba[5], 200);
  EXPECT_EQ(texture.rgba[6], 200);
  EXPECT_EQ(texture.rgba[7], 255);
}

// ---------------------------------------------------------------- textures and OpenImageIO formats

TEST_F(ImageIoTest, TextureAlphaIsNotPremultiplied) {
  Image image(2, 2);  // premultiplied: straight (0.5, 0.2, 1) at alpha 0.5
  for (std::size_t i = 0; i < 4; ++i) {
    float* p = image.rgba.data() + i * 4;
    p[0] = 0.25f;
    p[1] = 0.1f;
    p[2] = 0.5f;
    p[3] = 0.5f;
  }
  EncodeOptions options;
  options.write_alpha = true;
  write_image(image, file("texture.png"), ImageFormat::png, options);
  const Rgba8Image texture = read_texture_rgba8(file("texture.png"));
  ASSERT_EQ(texture.width, 2);
  ASSERT_EQ(texture.height, 2);
  EXPECT_EQ(texture.rgba[0], srgb_code(0.5, 255));  // 188; premultiplied it would be 94
  EXPECT_EQ(texture.rgba[1], srgb_code(0.2, 255));
  EXPECT_EQ(texture.rgba[2], 255);
  EXPECT_EQ(texture.rgba[3], 128);

  options.bit_depth = 16;
  write_image(image, file("texture16.png"), ImageFormat::png, options);
  const Rgba8Image texture16 = read_texture_rgba8(file("texture16.png"));
  EXPECT_NEAR(texture16.rgba[0], srgb_code(0.5, 255), 1);
  EXPECT_EQ(texture16.rgba[3], 128);
}

TEST_F(ImageIoTest, FloatTexturesAreEncodedToSrgb) {
  Image image(1, 1);
  image.rgba = {0.5f, 4.0f, 0.0f, 1.0f};
  EncodeOptions options;
  options.exr_type = ExrType::float32;
  write_image(image, file("texture.exr"), ImageFormat::exr, options);
  const Rgba8Image texture = read_texture_rgba8(file("texture.exr"));
  ASSERT_EQ(texture.rgba.size(), 4u);
  EXPECT_EQ(texture.rgba[0], srgb_code(0.5, 255));
  EXPECT_EQ(texture.rgba[1], 255);
  EXPECT_EQ(texture.rgba[2], 0);
  EXPECT_EQ(texture.rgba[3], 255);
}

TEST_F(ImageIoTest, TiffRoundTripsLikePng) {
  const Image original = opaque(quantisation_probe(40, 10));
  for (const int bits : {8, 16}) {
    EncodeOptions options;
    options.bit_depth = bits;
    options.write_alpha = true;
    options.metadata = {{"Software", "glint 0.1.0"}, {"scene", "crates.json"}};
    const fs::path target = file("probe" + std::to_string(bits) + ".tif");
    write_image(original, target, ImageFormat::tiff, options);
    const Image back = read_image(target);
    ASSERT_EQ(back.width, original.width);
    const int max_code = (1 << bits) - 1;
    for (std::size_t i = 0; i < original.rgba.size(); ++i) {
      const bool alpha = i % 4 == 3;
      const int expected = alpha ? static_cast<int>(std::floor(static_cast<double>(original.rgba[i]) * max_code + 0.5))
                                 : srgb_code(original.rgba[i], max_code);
      const double decoded =
          alpha ? static_cast<double>(expected) / max_code : srgb_decode(static_cast<double>(expected) / max_code);
      ASSERT_FLOAT_EQ(back.rgba[i], static_cast<float>(decoded)) << bits << "-bit sample " << i;
    }
    const auto metadata = read_image_metadata(target);
    EXPECT_EQ(metadata.at("Software"), "glint 0.1.0");
    EXPECT_EQ(metadata.at("scene"), "crates.json");
    // Alpha is stored straight (marked unassociated) and read back premultiplied, like PNG's.
    const Image translucent = premultiplied_probe(40, 10);
    write_image(translucent, target, ImageFormat::tiff, options);
    ImageFileInfo info;
    expect_straight_round_trip(translucent, read_image(target, &info), max_code, std::to_string(bits) + "-bit TIFF");
    EXPECT_FALSE(info.associated_alpha);
  }
}

TEST_F(ImageIoTest, JpegIsWrittenAndReadBackApproximately) {
  const Image image = ramp(64, 64, 1.0f);
  write_image(image, file("ramp.jpg"), ImageFormat::jpeg, {});
  const Image back = read_image(file("ramp.jpg"));
  ASSERT_EQ(back.width, 64);
  double worst = 0.0;
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    worst = std::max(worst, std::abs(srgb_encode(back.rgba[i]) - srgb_encode(image.rgba[i])) * 255.0);
  }
  EXPECT_LT(worst, 8.0) << "JPEG at quality 95 on a smooth ramp";

  EncodeOptions with_alpha;
  with_alpha.write_alpha = true;
  EXPECT_THROW(write_image(image, file("alpha.jpg"), ImageFormat::jpeg, with_alpha), UsageError);
}

// Every input the image fuzzers ever failed on (tests/fuzz/regressions/), replayed through the same entry point in the
// ordinary test build too: each is refused with glint's own error (exit 3), none is read.
TEST(ImageFuzzRegressions, EveryKeptInputIsRefusedAsInvalidInput) {
  const fs::path kept = fs::path(GLINT_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  int replayed = 0;
  for (const char* target : {"image_file_fuzzer", "texture_fuzzer"}) {
    for (const auto& entry : fs::directory_iterator(kept / target)) {
      if (entry.path().filename() == "README") continue;
      ++replayed;
      try {
        if (std::string(target) == "image_file_fuzzer") {
          // As a texture too: OpenImageIO reads EXR textures, after the same header check.
          if (entry.path().extension() == ".exr") {
            EXPECT_THROW((void)read_texture_rgba8(entry.path()), InputError) << entry.path();
          }
          (void)read_image(entry.path());
        } else {
          std::ifstream in(entry.path(), std::ios::binary);
          const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                                 std::istreambuf_iterator<char>());
          (void)read_texture_rgba8_from_memory(bytes, "");
        }
        ADD_FAILURE() << entry.path() << ": read, though it is no image";
      } catch (const InputError& error) {
        EXPECT_EQ(error.code(), ExitCode::invalid_input) << entry.path();
      }
    }
  }
  EXPECT_GE(replayed, 5);
}

TEST_F(ImageIoTest, AnExrWhoseHeaderLiesAboutAnAttributeIsRefusedBeforeOpenExrReadsIt) {
  const Image image = ramp(8, 4, 1.0f);
  write_image(image, file("good.exr"), ImageFormat::exr, {});
  std::ifstream in(file("good.exr"), std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The first attribute's size (after the 8-byte magic and version, its name and its type) set to 1.5 GB.
  std::size_t at = 8;
  for (int strings = 0; strings < 2; ++at) {
    if (bytes.at(at) == '\0') ++strings;
  }
  const std::uint32_t huge = 1500u << 20;
  for (int i = 0; i < 4; ++i) bytes.at(at + static_cast<std::size_t>(i)) = static_cast<char>((huge >> (8 * i)) & 0xFF);
  std::ofstream(file("lying.exr"), std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  try {
    (void)read_image(file("lying.exr"));
    ADD_FAILURE() << "read an EXR whose attribute claims 1.5 GB";
  } catch (const InputError& error) {
    // OpenEXRCore's words: the strict header check refused it, before the C++ parser allocated the 1.5 GB.
    EXPECT_NE(error.message().find("cannot read EXR: Attribute '"), std::string::npos) << error.what();
    EXPECT_NE(error.message().find("Invalid size 1572864000"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace glint
