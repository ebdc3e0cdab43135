// PNG, JPEG and WebP textures are decoded by libpng, libjpeg and libwebp directly (renderer/image/png_codec.cpp,
// jpeg_codec.cpp, webp_codec.cpp) instead of through OpenImageIO; both paths must give the same pixels: for every
// texture of the shared sample models, and for layouts made here that the models lack (16-bit, gray, palette with
// tRNS, gray and colour JPEG, lossy and lossless WebP with and without alpha).
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <webp/encode.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"
#include "renderer/image/jpeg_codec.h"
#include "renderer/image/oiio_codec.h"
#include "renderer/image/png_codec.h"
#include "renderer/image/webp_codec.h"

namespace glint {
namespace {
namespace fs = std::filesystem;

std::vector<unsigned char> file_bytes(const fs::path& file) {
  std::ifstream stream(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

// Both decoders on one file: the same size and every sample equal.
void expect_same_pixels(const fs::path& file) {
  SCOPED_TRACE(file.string());
  const std::vector<unsigned char> bytes = file_bytes(file);
  const std::string extension = file.extension().string();
  const bool jpeg = extension == ".jpg" || extension == ".jpeg";
  const Rgba8Image direct = jpeg                   ? image_io_detail::read_jpeg_texture(bytes, file.string())
                            : extension == ".webp" ? image_io_detail::read_webp_texture(bytes, file.string())
                                                   : image_io_detail::read_png_texture(bytes, file.string());
  const Rgba8Image through_openimageio = image_io_detail::read_texture_oiio(file);
  ASSERT_EQ(direct.width, through_openimageio.width);
  ASSERT_EQ(direct.height, through_openimageio.height);
  ASSERT_EQ(direct.rgba.size(), through_openimageio.rgba.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < direct.rgba.size(); ++i) differing += direct.rgba[i] != through_openimageio.rgba[i];
  EXPECT_EQ(differing, 0u) << "of " << direct.rgba.size() << " samples";
  // The front door takes the direct path and gives the same.
  EXPECT_EQ(read_texture_rgba8(file).rgba, direct.rgba);
}

fs::path assets_dir() {
  return fs::path(GLINT_SOURCE_DIR) / ".." / "shared" / "assets";
}

std::vector<fs::path> images_under(const fs::path& folder) {
  std::vector<fs::path> images;
  if (!fs::is_directory(folder)) return images;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && (extension == ".png" || extension == ".jpg" || extension == ".jpeg"))
      images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end());
  return images;
}

std::vector<unsigned char> base64_decode(std::string_view text) {
  std::vector<unsigned char> out;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(alphabet, c);
    if (c == '=' || c == '\0' || at == nullptr) continue;
    buffer = (buffer << 6) | static_cast<unsigned>(at - alphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xff));
    }
  }
  return out;
}

struct EmbeddedImage {
  std::string name;
  std::vector<unsigned char> bytes;
};

// The images a .glb holds in bufferViews of its BIN chunk, or a .gltf in data: URIs, read apart from glint's loader.
std::vector<EmbeddedImage> embedded_images(const fs::path& model) {
  const std::vector<unsigned char> file = file_bytes(model);
  nlohmann::json doc;
  std::vector<unsigned char> bin;
  if (model.extension() == ".glb") {
    const auto u32 = [&](std::size_t at) {
      std::uint32_t v = 0;
      std::memcpy(&v, file.data() + at, 4);
      return static_cast<std::size_t>(v);
    };
    const std::size_t json_length = u32(12);
    doc = nlohmann::json::parse(file.begin() + 20, file.begin() + 20 + static_cast<std::ptrdiff_t>(json_length));
    const std::size_t bin_at = 20 + json_length;
    if (bin_at + 8 <= file.size()) bin.assign(file.begin() + static_cast<std::ptrdiff_t>(bin_at + 8), file.end());
  } else {
    doc = nlohmann::json::parse(file.begin(), file.end());
  }
  std::vector<EmbeddedImage> images;
  const nlohmann::json empty = nlohmann::json::array();
  const nlohmann::json& list = doc.contains("images") ? doc["images"] : empty;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& image = list[i];
    EmbeddedImage found{model.filename().string() + " /images/" + std::to_string(i), {}};
    if (image.contains("bufferView")) {
      const nlohmann::json& view = doc["bufferViews"][image["bufferView"].get<std::size_t>()];
      const std::size_t offset = view.value("byteOffset", std::size_t{0});
      const std::size_t length = view["byteLength"].get<std::size_t>();
      found.bytes.assign(bin.begin() + static_cast<std::ptrdiff_t>(offset),
                         bin.begin() + static_cast<std::ptrdiff_t>(offset + length));
    } else if (image.contains("uri") && image["uri"].get<std::string>().rfind("data:", 0) == 0) {
      const std::string uri = image["uri"].get<std::string>();
      found.bytes = base64_decode(std::string_view(uri).substr(uri.find(',') + 1));
    } else {
      continue;  // an external file: images_under finds it
    }
    images.push_back(std::move(found));
  }
  return images;
}

TEST(TextureDecode, EverySampleModelTextureDecodesAsOpenImageIODoesIt) {
  if (!fs::is_directory(assets_dir())) GTEST_SKIP() << "shared assets not found at " << assets_dir();
  std::size_t files = 0, embedded = 0;
  for (const char* models : {"glb", "gltf"}) {
    for (const fs::path& image : images_under(assets_dir() / models)) {
      expect_same_pixels(image);
      ++files;
    }
    for (const auto& entry : fs::recursive_directory_iterator(assets_dir() / models)) {
      const std::string extension = entry.path().extension().string();
      if (extension != ".glb" && extension != ".gltf") continue;
      for (const EmbeddedImage& image : embedded_images(entry.path())) {
        SCOPED_TRACE(image.name);
        const bool png = image.bytes.size() > 4 && image.bytes[1] == 'P' && image.bytes[2] == 'N';
        const Rgba8Image direct = png ? image_io_detail::read_png_texture(image.bytes, image.name)
                                      : image_io_detail::read_jpeg_texture(image.bytes, image.name);
        const Rgba8Image through_openimageio =
            image_io_detail::read_texture_oiio_memory(image.bytes, png ? "png" : "jpg");
        EXPECT_EQ(direct.width, through_openimageio.width);
        EXPECT_EQ(direct.height, through_openimageio.height);
        EXPECT_TRUE(direct.rgba == through_openimageio.rgba) << "pixels differ";
        ++embedded;
      }
    }
  }
  EXPECT_GE(files, 9u) << "the sample models' texture files (assets/README.md)";
  EXPECT_GE(embedded, 4u) << "the sample models' embedded textures";
  std::printf("compared %zu texture files and %zu embedded textures\n", files, embedded);
}

// glTF-Validator's broken images: what OpenImageIO refuses, the direct decoders refuse too (InputError), and what
// it decodes they decode alike.
TEST(TextureDecode, BrokenSampleImagesAreRefusedByBothPaths) {
  if (!fs::is_directory(assets_dir())) GTEST_SKIP() << "shared assets not found at " << assets_dir();
  for (const fs::path& image : images_under(assets_dir() / "invalid")) {
    SCOPED_TRACE(image.string());
    bool openimageio_reads = true;
    try {
      image_io_detail::read_texture_oiio(image);
    } catch (const InputError&) {
      openimageio_reads = false;
    }
    if (openimageio_reads) {
      expect_same_pixels(image);
    } else {
      EXPECT_THROW(read_texture_rgba8(image), InputError);
    }
  }
}

class MadeHere : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("glint-texture-decode-" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path write_png(const std::string& name, png_uint_32 format, int width, int height,
                     const std::vector<unsigned char>& pixels, const std::vector<unsigned char>& colormap = {}) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = format;
    image.colormap_entries = static_cast<png_uint_32>(colormap.size() / 4);
    fs::path file = folder_ / name;
    EXPECT_TRUE(png_image_write_to_file(&image, file.c_str(), 0, pixels.data(), 0,
                                        colormap.empty() ? nullptr : colormap.data()))
        << image.message;
    return file;
  }
  fs::path folder_;
};

std::vector<unsigned char> ramp_bytes(std::size_t count, unsigned step) {
  std::vector<unsigned char> bytes(count);
  for (std::size_t i = 0; i < count; ++i) bytes[i] = static_cast<unsigned char>((i * step) & 0xff);
  return bytes;
}

TEST_F(MadeHere, PngLayoutsTheSampleModelsLack) {
  expect_same_pixels(write_png("rgba8.png", PNG_FORMAT_RGBA, 17, 5, ramp_bytes(std::size_t{17} * 5 * 4, 7)));
  expect_same_pixels(write_png("rgb8.png", PNG_FORMAT_RGB, 9, 4, ramp_bytes(std::size_t{9} * 4 * 3, 13)));
  expect_same_pixels(write_png("gray.png", PNG_FORMAT_GRAY, 16, 16, ramp_bytes(256, 1)));
  expect_same_pixels(write_png("gray_alpha.png", PNG_FORMAT_GA, 8, 8, ramp_bytes(128, 3)));
  expect_same_pixels(write_png("palette.png", PNG_FORMAT_RGBA_COLORMAP, 4, 2, {0, 1, 2, 3, 3, 2, 1, 0},
                               {255, 0, 0, 255, 10, 20, 30, 128, 0, 200, 0, 0, 90, 90, 90, 255}));
  // 16-bit (libpng's linear formats): codes rounded to 8 bits alike by both.
  std::vector<unsigned char> wide(std::size_t{6} * 3 * 4 * 2);
  for (std::size_t i = 0; i < wide.size() / 2; ++i) {
    const auto code = static_cast<std::uint16_t>(i * 2749u);
    std::memcpy(wide.data() + i * 2, &code, 2);
  }
  expect_same_pixels(write_png("rgba16.png", PNG_FORMAT_LINEAR_RGB_ALPHA, 6, 3, wide));
}

TEST_F(MadeHere, JpegsWrittenByOpenImageIO) {
  Image image(21, 13);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      float* p = image.pixel(x, y);
      p[0] = static_cast<float>(x) / 20.0f;
      p[1] = static_cast<float>(y) / 12.0f;
      p[2] = static_cast<float>((x * y) % 7) / 6.0f;
      p[3] = 1.0f;
    }
  }
  write_image(image, folder_ / "colour.jpg", ImageFormat::jpeg, {});
  expect_same_pixels(folder_ / "colour.jpg");
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) image.rgba[i + 1] = image.rgba[i + 2] = image.rgba[i];
  write_image(image, folder_ / "gray.jpg", ImageFormat::jpeg, {});
  expect_same_pixels(folder_ / "gray.jpg");
}

// A 37 x 23 RGBA picture with smooth and sharp detail and varying alpha.
Rgba8Image webp_source_picture() {
  Rgba8Image picture;
  picture.width = 37;
  picture.height = 23;
  for (int y = 0; y < picture.height; ++y) {
    for (int x = 0; x < picture.width; ++x) {
      picture.rgba.insert(picture.rgba.end(),
                          {static_cast<unsigned char>(x * 7), static_cast<unsigned char>(y * 11),
                           static_cast<unsigned char>((x * y) % 2 ? 250 : 10), static_cast<unsigned char>(40 + x * 5)});
    }
  }
  return picture;
}

TEST_F(MadeHere, WebpDecodesAsOpenImageIoDoesAndLosslessIsExact) {
  const Rgba8Image source = webp_source_picture();
  const int stride = source.width * 4;
  struct Variant {
    const char* name;
    bool lossless, alpha;
  };
  for (const Variant variant : {Variant{"lossless_alpha", true, true}, Variant{"lossless_opaque", true, false},
                                Variant{"lossy_alpha", false, true}, Variant{"lossy_opaque", false, false}}) {
    SCOPED_TRACE(variant.name);
    std::uint8_t* encoded = nullptr;
    std::size_t size = 0;
    if (variant.alpha) {
      size = variant.lossless
                 ? WebPEncodeLosslessRGBA(source.rgba.data(), source.width, source.height, stride, &encoded)
                 : WebPEncodeRGBA(source.rgba.data(), source.width, source.height, stride, 80, &encoded);
    } else {
      std::vector<unsigned char> rgb;
      for (std::size_t i = 0; i < source.rgba.size(); i += 4)
        rgb.insert(rgb.end(), {source.rgba[i], source.rgba[i + 1], source.rgba[i + 2]});
      size = variant.lossless
                 ? WebPEncodeLosslessRGB(rgb.data(), source.width, source.height, source.width * 3, &encoded)
                 : WebPEncodeRGB(rgb.data(), source.width, source.height, source.width * 3, 80, &encoded);
    }
    ASSERT_GT(size, 0u);
    const std::vector<unsigned char> bytes(encoded, encoded + size);
    WebPFree(encoded);
    const fs::path file = folder_ / (std::string(variant.name) + ".webp");
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
    const Rgba8Image decoded = read_texture_rgba8_from_memory(bytes, "image/webp");
    if (variant.alpha) {
      // OpenImageIO's WebP reader premultiplies alpha, and glint's OpenImageIO path divides it out again: the colour
      // of translucent pixels comes back changed (by 8 levels at alpha 40 here). WebP stores straight alpha, which
      // libwebp returns as it is (exactly the source, for lossless, below), so only alpha is compared here.
      const Rgba8Image through_openimageio = image_io_detail::read_texture_oiio(file);
      ASSERT_EQ(through_openimageio.rgba.size(), decoded.rgba.size());
      for (std::size_t i = 3; i < decoded.rgba.size(); i += 4) {
        ASSERT_EQ(through_openimageio.rgba[i], decoded.rgba[i]) << "pixel " << i / 4;
      }
    } else {
      expect_same_pixels(file);
    }
    EXPECT_EQ(decoded.rgba, read_texture_rgba8_from_memory(bytes, "").rgba) << "told by its signature";
    if (variant.lossless) {
      std::vector<unsigned char> expected = source.rgba;
      if (!variant.alpha) {
        for (std::size_t i = 3; i < expected.size(); i += 4) expected[i] = 255;
      }
      EXPECT_EQ(decoded.rgba, expected);
    }
  }
}

// A PNG whose header declares more pixels than glint decodes (image.h, max_texture_pixels) is refused before any pixel
// memory is allocated: its IHDR alone, a few bytes, would otherwise cost 9000 x 9000 x 4 bytes.
TEST(TextureDecode, ImagesBeyondThePixelBudgetAreRefusedFromTheirHeader) {
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  const auto chunk = [&](const char* type, std::vector<unsigned char> data) {
    const auto put32 = [&](std::uint32_t v) {
      for (int shift = 24; shift >= 0; shift -= 8) png.push_back(static_cast<unsigned char>(v >> shift));
    };
    put32(static_cast<std::uint32_t>(data.size()));
    std::vector<unsigned char> typed(type, type + 4);
    typed.insert(typed.end(), data.begin(), data.end());
    png.insert(png.end(), typed.begin(), typed.end());
    put32(static_cast<std::uint32_t>(crc32(0, typed.data(), static_cast<unsigned>(typed.size()))));
  };
  // 9000 x 9000, 8-bit RGBA; one byte of (broken) image data.
  chunk("IHDR", {0, 0, 0x23, 0x28, 0, 0, 0x23, 0x28, 8, 6, 0, 0, 0});
  chunk("IDAT", {0x78});
  chunk("IEND", {});
  try {
    read_texture_rgba8_from_memory(png, "image/png");
    FAIL() << "decoded";
  } catch (const InputError& error) {
    EXPECT_NE(error.message().find("9000 x 9000 is more than the 67108864 pixels glint decodes"), std::string::npos)
        << error.message();
  }
}

// --max-texture-pixels: the budget is the caller's, the same for every decoder, and N pixels pass where N - 1 do not.
TEST(TextureDecode, ThePixelBudgetIsTheCallersForEveryFormat) {
  std::vector<unsigned char> rgba(std::size_t{16} * 16 * 4, 200);
  std::uint8_t* encoded = nullptr;
  const std::size_t size = WebPEncodeLosslessRGBA(rgba.data(), 16, 16, 16 * 4, &encoded);
  ASSERT_GT(size, 0u);
  const std::vector<unsigned char> webp(encoded, encoded + size);
  WebPFree(encoded);
  const auto refused = [](const std::function<void()>& decode) {
    try {
      decode();
    } catch (const InputError& error) {
      return error.message().find("16 x 16 is more than the 255 pixels glint decodes") != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused([&] { (void)read_texture_rgba8_from_memory(webp, "image/webp", 255); }));
  EXPECT_EQ(read_texture_rgba8_from_memory(webp, "image/webp", 256).width, 16);
  const fs::path folder = fs::temp_directory_path() / ("glint-budget-" + std::to_string(::getpid()));
  fs::create_directories(folder);
  for (const char* name : {"t.png", "t.jpg", "t.tif"}) {
    Image image(16, 16);
    write_image(image, folder / name, output_format(folder / name), {});
    EXPECT_TRUE(refused([&] { (void)read_texture_rgba8(folder / name, 255); })) << name;
    EXPECT_EQ(read_texture_rgba8(folder / name, 256).width, 16) << name;
  }
  fs::remove_all(folder);
}

TEST(TextureDecode, BrokenDataIsAnInputErrorSayingWhy) {
  const std::vector<unsigned char> cut = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0};
  EXPECT_THROW(image_io_detail::read_png_texture(cut, "cut.png"), InputError);
  const std::vector<unsigned char> not_webp = {'R', 'I', 'F', 'F', 4, 0, 0, 0, 'W', 'E', 'B', 'P', 'V', 'P', '8'};
  try {
    image_io_detail::read_webp_texture(not_webp, "bad.webp");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.message().rfind("cannot decode image: cannot read WebP: ", 0), 0u) << error.message();
  }
  const std::vector<unsigned char> not_jpeg = {0xff, 0xd8, 0xff, 0x00, 0x01};
  try {
    image_io_detail::read_jpeg_texture(not_jpeg, "bad.jpg");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "bad.jpg");
    EXPECT_EQ(error.message().rfind("cannot decode image: cannot read JPEG: ", 0), 0u) << error.message();
  }
}

}  // namespace
}  // namespace glint
