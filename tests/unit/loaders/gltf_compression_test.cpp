// The glTF loader's compression extensions, on a grid mesh the test compresses itself with the libraries' own
// encoders: EXT_meshopt_compression (lossless: the Scene mesh must equal the uncompressed file's, value for value)
// and KHR_draco_mesh_compression (quantized: every decoded vertex within half a quantization step of one of the
// originals, the same triangles), and the errors malformed compressed data gets.
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/gltf_scene.h"

namespace glint {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

// A bumpy 12 x 12 grid: positions, unit normals, UVs and a triangle list, with nothing on a quantization grid.
struct Grid {
  static constexpr int side = 12;
  std::vector<std::array<float, 3>> positions, normals;
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::uint16_t> indices;

  Grid() {
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        const float u = static_cast<float>(x) / (side - 1), v = static_cast<float>(y) / (side - 1);
        const float height = 0.3f * std::sin(6.1f * u) * std::cos(4.7f * v);
        positions.push_back({2.0f * u - 1.0f + 0.013f * v, 2.0f * v - 1.0f, height});
        const float dx = 0.3f * 6.1f * std::cos(6.1f * u) * std::cos(4.7f * v) / 2.0f;
        const float dy = -0.3f * 4.7f * std::sin(6.1f * u) * std::sin(4.7f * v) / 2.0f;
        const float length = std::sqrt(dx * dx + dy * dy + 1.0f);
        normals.push_back({-dx / length, -dy / length, 1.0f / length});
        uvs.push_back({u * 0.9f + 0.031f, v * 0.8f + 0.017f});
      }
    }
    for (int y = 0; y + 1 < side; ++y) {
      for (int x = 0; x + 1 < side; ++x) {
        const auto i = static_cast<std::uint16_t>(y * side + x);
        const auto right = static_cast<std::uint16_t>(i + 1), up = static_cast<std::uint16_t>(i + side);
        const auto diagonal = static_cast<std::uint16_t>(i + side + 1);
        indices.insert(indices.end(), {i, right, diagonal, i, diagonal, up});
      }
    }
  }
  std::size_t vertex_count() const { return positions.size(); }

  json position_bounds() const {
    std::array<float, 3> low{1e9f, 1e9f, 1e9f}, high{-1e9f, -1e9f, -1e9f};
    for (const auto& p : positions) {
      for (int c = 0; c < 3; ++c) {
        low[c] = std::min(low[c], p[c]);
        high[c] = std::max(high[c], p[c]);
      }
    }
    return {{"min", low}, {"max", high}};
  }
};

template <typename T>
Bytes bytes_of(const std::vector<T>& values) {
  Bytes out(values.size() * sizeof(T));
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

// A glTF document under construction: one binary buffer (buffer 0, an external .bin), its bufferViews, accessors.
struct Document {
  json doc = json::parse(R"({"asset": {"version": "2.0"}, "buffers": [], "bufferViews": [], "accessors": [],
                             "meshes": [{"primitives": [{"attributes": {}}]}], "nodes": [{"mesh": 0}],
                             "scenes": [{"nodes": [0]}], "scene": 0})");
  Bytes bin;

  std::size_t add_view(const Bytes& data, const json& extra = json::object()) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size()}};
    view.update(extra);
    bin.insert(bin.end(), data.begin(), data.end());
    doc["bufferViews"].push_back(view);
    return doc["bufferViews"].size() - 1;
  }
  std::size_t add_accessor(json accessor) {
    doc["accessors"].push_back(std::move(accessor));
    return doc["accessors"].size() - 1;
  }
  json& primitive() { return doc["meshes"][0]["primitives"][0]; }
  void use(const std::string& extension, bool required) {
    doc["extensionsUsed"].push_back(extension);
    if (required) doc["extensionsRequired"].push_back(extension);
  }
  fs::path write(const fs::path& folder, const std::string& name) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    json out = doc;
    out["buffers"].insert(out["buffers"].begin(), json{{"byteLength", bin.size()}, {"uri", name + ".bin"}});
    std::ofstream(folder / (name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    std::ofstream(folder / (name + ".gltf")) << out.dump();
    return folder / (name + ".gltf");
  }
};

// The grid stored plainly: the reference every compressed variant is compared with.
Document plain_grid(const Grid& grid) {
  Document d;
  const auto n = grid.vertex_count();
  json position = {
      {"bufferView", d.add_view(bytes_of(grid.positions))}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}};
  position.update(grid.position_bounds());
  d.primitive()["attributes"]["POSITION"] = d.add_accessor(position);
  d.primitive()["attributes"]["NORMAL"] = d.add_accessor(
      {{"bufferView", d.add_view(bytes_of(grid.normals))}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  d.primitive()["attributes"]["TEXCOORD_0"] = d.add_accessor(
      {{"bufferView", d.add_view(bytes_of(grid.uvs))}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
  d.primitive()["indices"] = d.add_accessor({{"bufferView", d.add_view(bytes_of(grid.indices))},
                                             {"componentType", 5123},
                                             {"count", grid.indices.size()},
                                             {"type", "SCALAR"}});
  return d;
}

// The same grid with every bufferView compressed by meshoptimizer's encoders into buffer 0; the bufferViews
// themselves point into buffer 1, a fallback buffer without data. `index_mode` is TRIANGLES or INDICES.
Document meshopt_grid(const Grid& grid, const std::string& index_mode = "TRIANGLES") {
  Document d;
  d.use("EXT_meshopt_compression", true);
  d.doc["buffers"].push_back({{"byteLength", 0}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
  std::size_t fallback_offset = 0;
  const auto compressed_view = [&](const Bytes& compressed, std::size_t count, std::size_t stride,
                                   const std::string& mode) {
    json meshopt = {
        {"buffer", 0}, {"byteLength", compressed.size()}, {"byteStride", stride}, {"count", count}, {"mode", mode}};
    const std::size_t view = d.add_view(compressed);
    meshopt["byteOffset"] = d.doc["bufferViews"][view]["byteOffset"];
    json& entry = d.doc["bufferViews"][view];
    entry = {{"buffer", 1},
             {"byteOffset", fallback_offset},
             {"byteLength", count * stride},
             {"extensions", {{"EXT_meshopt_compression", meshopt}}}};
    if (mode == "ATTRIBUTES") entry["byteStride"] = stride;
    fallback_offset += (count * stride + 3) / 4 * 4;
    d.doc["buffers"][0]["byteLength"] = fallback_offset;
    return view;
  };
  const auto vertices = [&](const auto& values) {
    using Element = typename std::decay_t<decltype(values)>::value_type;
    Bytes out(meshopt_encodeVertexBufferBound(values.size(), sizeof(Element)));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), values.data(), values.size(), sizeof(Element)));
    return compressed_view(out, values.size(), sizeof(Element), "ATTRIBUTES");
  };
  const auto n = grid.vertex_count();
  json position = {{"bufferView", vertices(grid.positions)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}};
  position.update(grid.position_bounds());
  d.primitive()["attributes"]["POSITION"] = d.add_accessor(position);
  d.primitive()["attributes"]["NORMAL"] =
      d.add_accessor({{"bufferView", vertices(grid.normals)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  d.primitive()["attributes"]["TEXCOORD_0"] =
      d.add_accessor({{"bufferView", vertices(grid.uvs)}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
  Bytes encoded;
  if (index_mode == "TRIANGLES") {
    encoded.resize(meshopt_encodeIndexBufferBound(grid.indices.size(), n));
    encoded.resize(meshopt_encodeIndexBuffer(encoded.data(), encoded.size(), grid.indices.data(), grid.indices.size()));
  } else {
    encoded.resize(meshopt_encodeIndexSequenceBound(grid.indices.size(), n));
    encoded.resize(
        meshopt_encodeIndexSequence(encoded.data(), encoded.size(), grid.indices.data(), grid.indices.size()));
  }
  d.primitive()["indices"] =
      d.add_accessor({{"bufferView", compressed_view(encoded, grid.indices.size(), 2, index_mode)},
                      {"componentType", 5123},
                      {"count", grid.indices.size()},
                      {"type", "SCALAR"}});
  return d;
}

constexpr int draco_position_bits = 11, draco_normal_bits = 8, draco_uv_bits = 10;

// The grid through Draco's encoder (edgebreaker, which reorders points and faces) at the bits above.
Document draco_grid(const Grid& grid) {
  draco::TriangleSoupMeshBuilder builder;
  const auto faces = static_cast<int>(grid.indices.size() / 3);
  builder.Start(faces);
  const int position = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int normal = builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  const int uv = builder.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
  for (int f = 0; f < faces; ++f) {
    const auto corner = [&](int c) {
      return grid.indices[static_cast<std::size_t>(f) * 3 + static_cast<std::size_t>(c)];
    };
    const draco::FaceIndex face(static_cast<std::uint32_t>(f));
    builder.SetAttributeValuesForFace(position, face, grid.positions[corner(0)].data(),
                                      grid.positions[corner(1)].data(), grid.positions[corner(2)].data());
    builder.SetAttributeValuesForFace(normal, face, grid.normals[corner(0)].data(), grid.normals[corner(1)].data(),
                                      grid.normals[corner(2)].data());
    builder.SetAttributeValuesForFace(uv, face, grid.uvs[corner(0)].data(), grid.uvs[corner(1)].data(),
                                      grid.uvs[corner(2)].data());
  }
  std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, draco_position_bits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, draco_normal_bits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, draco_uv_bits);
  draco::EncoderBuffer out;
  EXPECT_TRUE(encoder.EncodeMeshToBuffer(*mesh, &out).ok());
  Document d;
  d.use("KHR_draco_mesh_compression", true);
  const Bytes data(out.data(), out.data() + out.size());
  const std::size_t view = d.add_view(data);
  const std::size_t points = mesh->num_points();
  json position_accessor = {{"componentType", 5126}, {"count", points}, {"type", "VEC3"}};
  position_accessor.update(grid.position_bounds());
  json& primitive = d.primitive();
  primitive["attributes"]["POSITION"] = d.add_accessor(position_accessor);
  primitive["attributes"]["NORMAL"] = d.add_accessor({{"componentType", 5126}, {"count", points}, {"type", "VEC3"}});
  primitive["attributes"]["TEXCOORD_0"] =
      d.add_accessor({{"componentType", 5126}, {"count", points}, {"type", "VEC2"}});
  primitive["indices"] =
      d.add_accessor({{"componentType", 5123}, {"count", mesh->num_faces() * 3}, {"type", "SCALAR"}});
  const auto id = [&](draco::GeometryAttribute::Type type) {
    return mesh->attribute(mesh->GetNamedAttributeId(type))->unique_id();
  };
  primitive["extensions"]["KHR_draco_mesh_compression"] = {{"bufferView", view},
                                                           {"attributes",
                                                            {{"POSITION", id(draco::GeometryAttribute::POSITION)},
                                                             {"NORMAL", id(draco::GeometryAttribute::NORMAL)},
                                                             {"TEXCOORD_0", id(draco::GeometryAttribute::TEX_COORD)}}}};
  return d;
}

class GltfCompressionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("glint-gltf-compression-" + std::to_string(std::random_device{}()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  Scene load(Document document, const std::string& name) {
    return load_gltf_scene(document.write(folder_, name), {}, disk_files());
  }

  // The InputError a document gets, as "path: message".
  std::string error_of(Document document, const std::string& name) {
    try {
      load(std::move(document), name);
    } catch (const InputError& error) {
      return error.what();
    }
    return "loaded";
  }

  fs::path folder_;
  Grid grid_;
};

TEST_F(GltfCompressionTest, MeshoptDecodesToExactlyTheUncompressedMesh) {
  const Scene plain = load(plain_grid(grid_), "plain");
  for (const std::string mode : {"TRIANGLES", "INDICES"}) {
    SCOPED_TRACE(mode);
    const Scene compressed = load(meshopt_grid(grid_, mode), "meshopt");
    ASSERT_EQ(compressed.meshes.size(), 1u);
    const Mesh& expected = plain.meshes[0];
    const Mesh& actual = compressed.meshes[0];
    if (mode == "INDICES") {
      EXPECT_EQ(actual.indices, expected.indices);
    } else {
      // The triangle codec keeps the triangles and their order but may rotate each one's corners (same winding).
      ASSERT_EQ(actual.indices.size(), expected.indices.size());
      for (std::size_t i = 0; i < expected.indices.size(); i += 3) {
        const std::array<std::uint32_t, 3> e{expected.indices[i], expected.indices[i + 1], expected.indices[i + 2]};
        std::array<std::uint32_t, 3> a{actual.indices[i], actual.indices[i + 1], actual.indices[i + 2]};
        for (int turn = 0; turn < 2 && a[0] != e[0]; ++turn) std::rotate(a.begin(), a.begin() + 1, a.end());
        EXPECT_EQ(a, e) << "triangle " << i / 3;
      }
    }
    ASSERT_EQ(actual.vertices.size(), expected.vertices.size());
    for (std::size_t v = 0; v < expected.vertices.size(); ++v) {
      EXPECT_EQ(actual.vertices[v].position, expected.vertices[v].position) << v;
      EXPECT_EQ(actual.vertices[v].normal, expected.vertices[v].normal) << v;
      EXPECT_EQ(actual.vertices[v].uv, expected.vertices[v].uv) << v;
    }
  }
}

TEST_F(GltfCompressionTest, MeshoptFallbackBufferWithDataIsReplacedByTheDecodedData) {
  // Not required, with a fallback buffer that holds zeros: a loader with the extension decodes, so the mesh is
  // the grid, not a heap of vertices at the origin.
  Document d = meshopt_grid(grid_);
  d.doc["extensionsRequired"] = json::array();
  const std::size_t length = (d.doc["buffers"][0]["byteLength"].get<std::size_t>() + 2) / 3 * 3;
  d.doc["buffers"][0]["uri"] = fmt::format("data:application/octet-stream;base64,{}", std::string(length / 3 * 4, 'A'));
  d.doc["buffers"][0]["byteLength"] = length;
  d.doc["buffers"][0].erase("extensions");
  const Scene compressed = load(d, "meshopt");
  const Scene plain = load(plain_grid(grid_), "plain");
  EXPECT_EQ(compressed.meshes[0].vertices[5].position, plain.meshes[0].vertices[5].position);
}

TEST_F(GltfCompressionTest, MalformedMeshoptDataIsAnInputErrorWithItsPath) {
  {
    Document d = meshopt_grid(grid_);
    json& meshopt = d.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
    meshopt["byteLength"] = meshopt["byteLength"].get<int>() - 9;  // the tail block cut short
    const std::string message = error_of(d, "cut");
    EXPECT_NE(message.find("/bufferViews/0/extensions/EXT_meshopt_compression"), std::string::npos) << message;
    EXPECT_NE(message.find("cannot decode"), std::string::npos) << message;
  }
  {
    Document d = meshopt_grid(grid_);
    d.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["count"] = 7;
    const std::string message = error_of(d, "count");
    EXPECT_NE(message.find("is not the bufferView's byteLength"), std::string::npos) << message;
  }
  {
    Document d = meshopt_grid(grid_);
    d.doc["bufferViews"][3]["extensions"]["EXT_meshopt_compression"]["byteStride"] = 3;
    const std::string message = error_of(d, "stride");
    EXPECT_NE(message.find("/bufferViews/3/extensions/EXT_meshopt_compression"), std::string::npos) << message;
  }
  {
    Document d = meshopt_grid(grid_);
    d.doc["bufferViews"][1]["extensions"].erase("EXT_meshopt_compression");
    d.doc["bufferViews"][1].erase("extensions");
    const std::string message = error_of(d, "uncompressed");
    EXPECT_NE(message.find("/bufferViews/1/buffer"), std::string::npos) << message;
  }
  {
    // Garbage where the compressed indices should be: the decoder refuses it, nothing is read out of range.
    Document d = meshopt_grid(grid_);
    const auto offset =
        d.doc["bufferViews"][3]["extensions"]["EXT_meshopt_compression"]["byteOffset"].get<std::size_t>();
    std::fill(d.bin.begin() + static_cast<std::ptrdiff_t>(offset),
              d.bin.begin() + static_cast<std::ptrdiff_t>(offset) + 4, 0xFF);
    const std::string message = error_of(d, "garbage");
    EXPECT_NE(message.find("/bufferViews/3/extensions/EXT_meshopt_compression"), std::string::npos) << message;
  }
}

// Half a step of `bits` over `range`, and a little float rounding on top.
double half_step(double range, int bits) {
  return 0.5 * range / ((1 << bits) - 1) + 1e-6;
}

TEST_F(GltfCompressionTest, DracoDecodesWithinHalfAQuantizationStepOfTheOriginal) {
  const Scene compressed = load(draco_grid(grid_), "draco");
  ASSERT_EQ(compressed.meshes.size(), 1u);
  const Mesh& mesh = compressed.meshes[0];
  // Draco quantizes over the largest extent of the bounding box (here x: 2.013).
  const json bounds = grid_.position_bounds();
  double range = 0.0;
  for (int c = 0; c < 3; ++c) range = std::max(range, bounds["max"][c].get<double>() - bounds["min"][c].get<double>());
  const double position_tolerance = half_step(range, draco_position_bits);
  const double uv_tolerance = half_step(1.0, draco_uv_bits);
  // Each decoded vertex is one of the originals, moved no more than the quantization allows.
  std::vector<std::size_t> original_of;
  for (const Vertex& vertex : mesh.vertices) {
    std::optional<std::size_t> match;
    for (std::size_t o = 0; o < grid_.vertex_count(); ++o) {
      bool near = true;
      for (int c = 0; c < 3; ++c)
        near = near && std::abs(vertex.position[c] - grid_.positions[o][c]) <= position_tolerance;
      if (near) {
        ASSERT_FALSE(match) << "two originals within the tolerance: the grid is too fine for the test";
        match = o;
      }
    }
    ASSERT_TRUE(match) << vertex.position.x << " " << vertex.position.y << " " << vertex.position.z;
    original_of.push_back(*match);
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(vertex.uv[c], grid_.uvs[*match][c], uv_tolerance);
    // 8-bit octahedral normals: within a few degrees.
    const glm::vec3 expected(grid_.normals[*match][0], grid_.normals[*match][1], grid_.normals[*match][2]);
    EXPECT_GT(glm::dot(glm::normalize(vertex.normal), expected), std::cos(0.02));
  }
  // The same triangles, in whatever order and rotation Draco chose.
  const auto normalized = [](std::array<std::size_t, 3> t) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::set<std::array<std::size_t, 3>> expected, actual;
  for (std::size_t i = 0; i < grid_.indices.size(); i += 3) {
    expected.insert(normalized({grid_.indices[i], grid_.indices[i + 1], grid_.indices[i + 2]}));
  }
  for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
    actual.insert(
        normalized({original_of[mesh.indices[i]], original_of[mesh.indices[i + 1]], original_of[mesh.indices[i + 2]]}));
  }
  EXPECT_EQ(actual, expected);
}

TEST_F(GltfCompressionTest, DracoBoundsAreCheckedToOneQuantizationStep) {
  Document d = draco_grid(grid_);
  const std::size_t position = d.primitive()["attributes"]["POSITION"].get<std::size_t>();
  const double step = 2.013 / ((1 << draco_position_bits) - 1);
  d.doc["accessors"][position]["max"][0] = d.doc["accessors"][position]["max"][0].get<double>() + 3 * step;
  const std::string message = error_of(d, "bounds");
  EXPECT_NE(message.find(fmt::format("/accessors/{}/max/0", position)), std::string::npos) << message;
  EXPECT_NE(message.find("quantization step"), std::string::npos) << message;
}

TEST_F(GltfCompressionTest, MalformedDracoDataIsAnInputErrorWithItsPath) {
  const std::string at = "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression";
  {
    Document d = draco_grid(grid_);
    d.doc["bufferViews"][0]["byteLength"] = d.doc["bufferViews"][0]["byteLength"].get<int>() / 2;
    const std::string message = error_of(d, "cut");
    EXPECT_NE(message.find(at), std::string::npos) << message;
    EXPECT_NE(message.find("Draco"), std::string::npos) << message;
  }
  {
    Document d = draco_grid(grid_);
    std::fill(d.bin.begin(), d.bin.begin() + 8, 0x5A);
    EXPECT_NE(error_of(d, "garbage").find(at), std::string::npos) << error_of(d, "garbage");
  }
  {
    Document d = draco_grid(grid_);
    d.doc["accessors"][1]["count"] = 3;
    d.doc["accessors"][0]["count"] = 3;
    d.doc["accessors"][2]["count"] = 3;
    const std::string message = error_of(d, "count");
    EXPECT_NE(message.find("the Draco data decodes to"), std::string::npos) << message;
  }
  {
    Document d = draco_grid(grid_);
    d.primitive()["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = 99;
    const std::string message = error_of(d, "id");
    EXPECT_NE(message.find(at + "/attributes/NORMAL"), std::string::npos) << message;
    EXPECT_NE(message.find("no attribute with id 99"), std::string::npos) << message;
  }
}

// Seeded corruptions of the compressed bytes (flipped, zeroed and random bytes, cut streams): each file loads or is
// an InputError naming the compressed data's glTF path, never a crash (the sanitized run repeats this under ASan and
// UBSan).
TEST_F(GltfCompressionTest, CorruptedCompressedDataLoadsOrFailsCleanly) {
  std::mt19937 random(20261218);
  int loaded = 0, refused = 0;
  for (const bool draco : {false, true}) {
    const Document original = draco ? draco_grid(grid_) : meshopt_grid(grid_);
    for (int trial = 0; trial < 150; ++trial) {
      Document d = original;
      const auto start = std::uniform_int_distribution<std::size_t>(0, d.bin.size() - 1)(random);
      const int kind = trial % 3;
      const std::size_t run = 1 + trial % 7;
      for (std::size_t i = start; i < std::min(d.bin.size(), start + run); ++i) {
        d.bin[i] = kind == 0   ? static_cast<unsigned char>(d.bin[i] ^ (1u << (trial % 8)))
                   : kind == 1 ? 0
                               : static_cast<unsigned char>(random());
      }
      try {
        load(d, "corrupt");
        ++loaded;
      } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_TRUE(message.find("EXT_meshopt_compression") != std::string::npos ||
                    message.find("KHR_draco_mesh_compression") != std::string::npos ||
                    message.find("/accessors/") != std::string::npos || message.find("/meshes/") != std::string::npos)
            << message;
        ++refused;
      }
    }
  }
  EXPECT_GT(refused, 30) << "the corruptions should often be caught";
  std::printf("corrupted compressed data: %d loaded, %d refused\n", loaded, refused);
}

TEST_F(GltfCompressionTest, UnsupportedRequiredExtensionStillNamesIt) {
  Document d = plain_grid(grid_);
  d.use("KHR_texture_basisu", true);
  const std::string message = error_of(d, "basisu");
  EXPECT_NE(message.find("/extensionsRequired/0"), std::string::npos) << message;
  EXPECT_NE(message.find("KHR_texture_basisu"), std::string::npos) << message;
}

}  // namespace
}  // namespace glint
