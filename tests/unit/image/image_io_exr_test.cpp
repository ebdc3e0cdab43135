// Image I/O beyond PNG: EXR round trips and attributes, non-finite values refused, errors that name the right file,
// textures, TIFF and JPEG, and the inputs the image fuzzers kept (docs/dev/architecture.md, "image").
#include <Imath/half.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/color.h"
#include "renderer/image/exr_codec.h"
#include "renderer/image/image_io.h"
#include "renderer/image/png_codec.h"
#include "renderer/image/quantize.h"
#include "tests/unit/image/image_io_test_support.h"

namespace glint {
namespace {
namespace fs = std::filesystem;
using namespace image_io_test;

// The EXR writer's half conversion, eight at a time with F16C where the CPU has it, gives the bits Imath's own
// conversion gives (built here for the baseline x86-64, its branchy software path) for every finite float it was
// handed: a stride through the bit patterns from 0 past the half range, both signs, the denormal halves' ties and
// the clamp at 65504, in lengths that are not multiples of eight.
TEST(ExrHalves, TheWritersConversionRoundsAsImathDoes) {
  std::vector<float> values{0.0f,       -0.0f,           65504.0f,
                            -65504.0f,  65519.0f,        65520.0f,
                            1e30f,      -1e30f,          std::numeric_limits<float>::max(),
                            0x1p-25f,   0x1.000002p-25f, 0x1p-24f,
                            0x1.8p-24f, 0x1.4p-23f,      0x1.8p-14f,
                            1.0f / 3.0f};
  for (std::uint32_t bits = 0; bits < 0x7f800000u; bits += 4099u) {
    const float value = std::bit_cast<float>(bits);
    values.push_back(value);
    values.push_back(-value);
  }
  values.push_back(0.5f);  // an odd count: the last values go the scalar way
  std::vector<std::uint16_t> halves(values.size());
  image_io_detail::to_halves(values, halves);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const Imath::half expected(std::clamp(values[i], -65504.0f, 65504.0f));
    ASSERT_EQ(halves[i], expected.bits()) << values[i] << " (" << std::bit_cast<std::uint32_t>(values[i]) << ")";
  }
}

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
