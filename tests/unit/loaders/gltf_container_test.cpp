// The outside of a glTF file: GLB splitting, data: URIs, the URI policy and image identification.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <random>

#include "renderer/base/errors.h"
#include "renderer/base/file_confinement.h"
#include "renderer/loaders/gltf/container.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

// A GLB with the given JSON text and optional BIN payload, each chunk padded to four bytes.
std::vector<unsigned char> make_glb(std::string json, std::optional<std::vector<unsigned char>> bin) {
  while (json.size() % 4) json += ' ';
  std::vector<unsigned char> out;
  put_u32(out, 0x46546C67);
  put_u32(out, 2);
  put_u32(out, 0);  // patched below
  put_u32(out, static_cast<std::uint32_t>(json.size()));
  put_u32(out, 0x4E4F534A);
  out.insert(out.end(), json.begin(), json.end());
  if (bin) {
    while (bin->size() % 4) bin->push_back(0);
    put_u32(out, static_cast<std::uint32_t>(bin->size()));
    put_u32(out, 0x004E4942);
    out.insert(out.end(), bin->begin(), bin->end());
  }
  const auto total = static_cast<std::uint32_t>(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  return out;
}

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(GltfContainerTest, SplitsAGlbIntoItsJsonAndBinChunks) {
  const auto glb = make_glb(R"({"asset":{"version":"2.0"}})", std::vector<unsigned char>{1, 2, 3, 4, 5});
  const GltfContainer container = read_gltf_container(glb, "x.glb");
  EXPECT_TRUE(container.binary);
  EXPECT_EQ(container.json_text.substr(0, 27), R"({"asset":{"version":"2.0"}})");
  ASSERT_TRUE(container.binary_chunk.has_value());
  EXPECT_EQ(container.binary_chunk->size(), 8u);  // padded
  EXPECT_EQ((*container.binary_chunk)[4], 5);
}

TEST(GltfContainerTest, AGlbWithoutBinChunkHasNone) {
  const auto glb = make_glb(R"({"asset":{"version":"2.0"}})", std::nullopt);
  EXPECT_FALSE(read_gltf_container(glb, "x.glb").binary_chunk.has_value());
}

TEST(GltfContainerTest, RejectsBrokenGlbHeadersAndChunks) {
  auto glb = make_glb(R"({"asset":{"version":"2.0"}})", std::vector<unsigned char>{1, 2, 3, 4});
  EXPECT_NE(error_of([&] { read_gltf_container(std::span(glb).first(11), "x.glb"); }).find("end of header"),
            std::string::npos);
  auto wrong_version = glb;
  wrong_version[4] = 1;
  EXPECT_NE(error_of([&] { read_gltf_container(wrong_version, "x.glb"); }).find("version 1"), std::string::npos);
  auto truncated = glb;
  truncated.pop_back();
  EXPECT_NE(error_of([&] { read_gltf_container(truncated, "x.glb"); }).find("does not match"), std::string::npos);
  auto too_long_chunk = glb;
  too_long_chunk[12] = 0xFF;  // JSON chunk length far beyond the file
  EXPECT_NE(error_of([&] { read_gltf_container(too_long_chunk, "x.glb"); }).find("runs past the end"),
            std::string::npos);
  auto bad_magic = glb;
  bad_magic[0] = 'X';
  EXPECT_NE(error_of([&] { read_gltf_container(bad_magic, "x.glb"); }).find("invalid magic"), std::string::npos);
}

TEST(GltfContainerTest, RejectsAByteOrderMark) {
  const std::string text = "\xEF\xBB\xBF{}";
  const std::vector<unsigned char> bytes(text.begin(), text.end());
  EXPECT_NE(error_of([&] { read_gltf_container(bytes, "x.gltf"); }).find("byte-order mark"), std::string::npos);
}

TEST(GltfContainerTest, DecodesDataUris) {
  const auto base64 = decode_data_uri("data:application/octet-stream;base64,AAECAw==");
  ASSERT_TRUE(base64.has_value());
  EXPECT_EQ(base64->media_type, "application/octet-stream");
  EXPECT_EQ(base64->bytes, (std::vector<unsigned char>{0, 1, 2, 3}));
  const auto percent = decode_data_uri("data:,a%20b");
  ASSERT_TRUE(percent.has_value());
  EXPECT_EQ(std::string(percent->bytes.begin(), percent->bytes.end()), "a b");
  EXPECT_FALSE(decode_data_uri("data:application/octet-stream;;base64,AA==").has_value());  // empty parameter
  EXPECT_FALSE(decode_data_uri("data:image/png;base64,`").has_value());                     // not base64
  EXPECT_FALSE(decode_data_uri("data:image/png;base64").has_value());                       // no comma
}

class UriPolicyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device entropy;
    root_ = fs::temp_directory_path() / ("glint-uri-" + std::to_string(entropy()));
    fs::create_directories(root_ / "scene" / "textures");
    std::ofstream(root_ / "secret.bin") << "secret";
    std::ofstream(root_ / "scene" / "textures" / "a b.png") << "x";
    fs::create_symlink(root_ / "secret.bin", root_ / "scene" / "link.bin");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path scene() const { return root_ / "scene"; }
  fs::path root_;
};

TEST_F(UriPolicyTest, ResolvesRelativeAndPercentEncodedPathsInsideTheFolder) {
  EXPECT_EQ(resolve_gltf_uri("textures/a%20b.png", scene(), false, "s.gltf", "/images/0/uri", disk_files()),
            (scene() / "textures" / "a b.png").lexically_normal());
  EXPECT_EQ(resolve_gltf_uri("textures/../textures/a b.png", scene(), false, "s.gltf", "/images/0/uri", disk_files()),
            (scene() / "textures" / "a b.png").lexically_normal());
}

TEST_F(UriPolicyTest, RefusesEveryWayOutOfTheFolderUnlessAllowed) {
  const std::string absolute = (root_ / "secret.bin").string();
  std::string file_url = "file://";
  file_url += absolute;
  for (const std::string& uri : std::vector<std::string>{"../secret.bin", "textures/../../secret.bin",
                                                         "%2E%2E/secret.bin", absolute, file_url, "link.bin"}) {
    const std::string message =
        error_of([&] { resolve_gltf_uri(uri, scene(), false, "s.gltf", "/buffers/0/uri", disk_files()); });
    EXPECT_NE(message.find("s.gltf: /buffers/0/uri: URI"), std::string::npos) << uri << ": " << message;
  }
  EXPECT_EQ(resolve_gltf_uri("../secret.bin", scene(), true, "s.gltf", "/buffers/0/uri", disk_files()),
            root_ / "secret.bin");
  EXPECT_EQ(resolve_gltf_uri(file_url, scene(), true, "s.gltf", "/buffers/0/uri", disk_files()), root_ / "secret.bin");
  EXPECT_NE(error_of([&] {
              resolve_gltf_uri("http://example.com/a.bin", scene(), true, "s.gltf", "/buffers/0/uri", disk_files());
            }).find("not URLs"),
            std::string::npos);
}

TEST_F(UriPolicyTest, AFileUrlNamesThisMachineOnly) {
  const std::string absolute = (root_ / "secret.bin").string();
  EXPECT_EQ(resolve_gltf_uri("file://localhost" + absolute, scene(), true, "s.gltf", "/buffers/0/uri", disk_files()),
            root_ / "secret.bin");
  for (const std::string& url : {"file://server" + absolute, std::string("file:secret.bin"), std::string("file://")}) {
    EXPECT_NE(error_of([&] {
                resolve_gltf_uri(url, scene(), true, "s.gltf", "/buffers/0/uri", disk_files());
              }).find("is not a file: URL of this machine"),
              std::string::npos)
        << url;
  }
  EXPECT_EQ(file_url_path("file:///a/b"), fs::path("/a/b"));
  EXPECT_EQ(file_url_path("file://localhost/a/b"), fs::path("/a/b"));
  EXPECT_EQ(file_url_path("file://localhostile/a"), std::nullopt);
  EXPECT_EQ(file_url_path("file:/a"), std::nullopt);
}

std::vector<unsigned char> tiny_png() {
  // 1x1 RGBA PNG: signature, IHDR, IDAT, IEND (CRCs are not checked by the identification).
  std::vector<unsigned char> png{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  const auto chunk = [&png](const char* type, std::vector<unsigned char> data) {
    const auto n = static_cast<std::uint32_t>(data.size());
    png.insert(png.end(), {static_cast<unsigned char>(n >> 24), static_cast<unsigned char>(n >> 16),
                           static_cast<unsigned char>(n >> 8), static_cast<unsigned char>(n)});
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    png.insert(png.end(), {0, 0, 0, 0});
  };
  chunk("IHDR", {0, 0, 0, 3, 0, 0, 0, 2, 8, 6, 0, 0, 0});
  chunk("IDAT", {0x78, 0x9c, 0x63, 0, 0, 0, 1, 0, 1});
  chunk("IEND", {});
  return png;
}

TEST(ImageIdentificationTest, ReadsPngAndJpegSizesWithoutDecoding) {
  std::string problem;
  const auto png = identify_image(tiny_png(), problem);
  ASSERT_TRUE(png.has_value()) << problem;
  EXPECT_EQ(png->mime_type, "image/png");
  EXPECT_EQ(png->width, 3);
  EXPECT_EQ(png->height, 2);
  // SOI, APP0 of length 4, SOF0 with height 5 and width 7.
  const std::vector<unsigned char> jpeg{0xFF, 0xD8, 0xFF, 0xE0, 0, 4, 0, 0, 0xFF, 0xC0, 0,
                                        11,   8,    0,    5,    0, 7, 1, 1, 0x11, 0};
  const auto header = identify_image(jpeg, problem);
  ASSERT_TRUE(header.has_value()) << problem;
  EXPECT_EQ(header->width, 7);
  EXPECT_EQ(header->height, 5);
}

TEST(ImageIdentificationTest, RejectsTruncatedAndUnknownData) {
  std::string problem;
  auto png = tiny_png();
  png.resize(20);
  EXPECT_FALSE(identify_image(png, problem).has_value());
  EXPECT_NE(problem.find("PNG"), std::string::npos);
  const std::vector<unsigned char> bad_jpeg{0xFF, 0xD8, 0xFF, 0x00, 0, 0, 0, 0};
  EXPECT_FALSE(identify_image(bad_jpeg, problem).has_value());
  EXPECT_NE(problem.find("JPEG"), std::string::npos);
  const std::vector<unsigned char> text{'h', 'e', 'l', 'l', 'o'};
  EXPECT_FALSE(identify_image(text, problem).has_value());
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(ImageIdentificationTest, APrefixOfALongerPngIsTrustedOnlyWithinTheStreamsSize) {
  std::string problem;
  auto png = tiny_png();
  const std::size_t idat_end = png.size() - 12;                           // up to IEND
  const std::span<const unsigned char> prefix(png.data(), idat_end - 4);  // cut inside the IDAT chunk
  EXPECT_FALSE(identify_image(prefix, problem).has_value()) << "a complete stream that short is truncated";
  EXPECT_TRUE(identify_image(prefix, problem, png.size()).has_value()) << problem;
  EXPECT_FALSE(identify_image(prefix, problem, idat_end - 2).has_value()) << "the chunk runs past the stream";
}

TEST(ImageIdentificationTest, FilesAreIdentifiedFromTheirStart) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "glint-identify-test.png";
  auto png = tiny_png();
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  std::string problem;
  const auto header = identify_image_file(file, problem, disk_files());
  ASSERT_TRUE(header.has_value()) << problem;
  EXPECT_EQ(header->width, 3);
  std::filesystem::remove(file);
  EXPECT_FALSE(identify_image_file(file, problem, disk_files()).has_value());
  EXPECT_NE(problem.find("cannot read"), std::string::npos);
}

}  // namespace
}  // namespace glint
