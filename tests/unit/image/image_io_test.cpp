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
#include "tests/unit/image/image_io_test_support.h"

namespace glint {
namespace {
namespace fs = std::filesystem;
using namespace image_io_test;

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

}  // namespace
}  // namespace glint
