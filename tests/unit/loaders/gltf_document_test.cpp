// The JSON-level checks of a glTF document: every message names the glTF path the validator names.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/document.h"
#include "renderer/loaders/gltf/element_formats.h"

namespace glint {
namespace {

using nlohmann::json;

// A valid document: one triangle in an 36-byte data: buffer, one node, one scene.
json triangle() {
  return json::parse(R"({
    "asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}],
    "scenes": [{"nodes": [0]}],
    "scene": 0
  })");
}

// The path of the first problem, or "ok".
std::string problem(const json& doc, std::int64_t max_vertices = default_max_vertices) {
  try {
    GltfDocumentContext context{"t.gltf", ".", false, false, std::nullopt};
    context.max_vertices = max_vertices;
    check_gltf_document(doc, context);
  } catch (const InputError& error) {
    return error.path() + ": " + error.message();
  }
  return "ok";
}

std::string path_of(const json& doc) {
  const std::string p = problem(doc);
  return p.substr(0, p.find(':'));
}

TEST(GltfDocumentTest, AcceptsAValidTriangle) {
  EXPECT_EQ(problem(triangle()), "ok");
}

// A buffer's data: URI is decoded once, by this check, and the bytes handed to the loader (issue 28: a 300 MB URI
// took 2.41 GB, decoded here, dropped, then copied and decoded again by tinygltf).
TEST(GltfDocumentTest, HandsOverTheDataBuffersItDecoded) {
  std::map<std::size_t, std::vector<unsigned char>> decoded;
  GltfDocumentContext context{"t.gltf", ".", false, false, std::nullopt};
  context.decoded_data_buffers = &decoded;
  check_gltf_document(triangle(), context);
  ASSERT_EQ(decoded.size(), 1u);
  ASSERT_EQ(decoded.at(0).size(), 36u);
  float second_x = 0.0f;
  std::memcpy(&second_x, decoded.at(0).data() + 12, sizeof second_x);
  EXPECT_EQ(second_x, 1.0f);
}

TEST(GltfDocumentTest, NamesUnresolvedReferences) {
  json doc = triangle();
  doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 7;
  EXPECT_EQ(path_of(doc), "/meshes/0/primitives/0/attributes/NORMAL");
  doc = triangle();
  doc["nodes"][0]["children"] = {3};
  EXPECT_EQ(path_of(doc), "/nodes/0/children/0");
  doc = triangle();
  doc["scene"] = 1;
  EXPECT_EQ(path_of(doc), "/scene");
  doc = triangle();
  doc["meshes"][0]["primitives"][0]["material"] = -1;
  EXPECT_EQ(path_of(doc), "/meshes/0/primitives/0/material");
}

TEST(GltfDocumentTest, RejectsAccessorsBeyondTheirBufferViewEvenWhenTheArithmeticWouldOverflow) {
  json doc = triangle();
  doc["accessors"][0]["count"] = 4;
  EXPECT_EQ(path_of(doc), "/accessors/0");
  doc["accessors"][0]["count"] = 9223372036854775807LL;                               // count * 12 overflows 64 bits
  EXPECT_EQ(path_of(doc), "/accessors/0/count");                                      // over --max-vertices first
  const std::string beyond = problem(doc, std::numeric_limits<std::int64_t>::max());  // no budget at all
  EXPECT_EQ(beyond.substr(0, beyond.find(':')), "/accessors/0");
  doc = triangle();
  doc["accessors"][0]["byteOffset"] = 2;
  EXPECT_EQ(path_of(doc), "/accessors/0/byteOffset");  // not a multiple of 4
  doc = triangle();
  doc["bufferViews"][0]["byteStride"] = 8;  // smaller than the 12-byte element
  EXPECT_EQ(path_of(doc), "/accessors/0");
  doc = triangle();
  doc["bufferViews"][0]["byteLength"] = 40;
  EXPECT_EQ(path_of(doc), "/bufferViews/0/byteLength");
}

TEST(GltfDocumentTest, RejectsLoopsAndNodesWithTwoParents) {
  json doc = triangle();
  doc["nodes"] = json::parse(R"([{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}])");
  EXPECT_EQ(path_of(doc), "/nodes/2/children/0");  // node 1 already has parent 0
  doc["nodes"] = json::parse(R"([{"mesh": 0}, {"children": [2]}, {"children": [1]}])");
  EXPECT_EQ(path_of(doc), "/nodes/1");
  doc["nodes"] = json::parse(R"([{"mesh": 0, "children": [1]}, {}])");
  doc["scenes"][0]["nodes"] = {0, 1};
  EXPECT_EQ(path_of(doc), "/scenes/0/nodes/1");  // node 1 is not a root
}

// Chains far deeper than a stack, each walked once (the old check walked every node's whole chain: quadratic): a loop
// at the far end of 300,000 nodes, a loop that a long chain leads into, and a chain of 10^6 nodes that is fine.
TEST(GltfDocumentTest, LoopsAreFoundInChainsOfAnyLength) {
  const auto chain = [](std::size_t length) {
    json nodes = json::array();
    for (std::size_t i = 0; i + 1 < length; ++i) nodes.push_back({{"children", {i + 1}}});
    nodes.push_back({{"mesh", 0}});
    json doc = triangle();
    doc["nodes"] = std::move(nodes);
    return doc;
  };
  json doc = chain(1'000'000);
  EXPECT_EQ(problem(doc), "ok");
  doc = chain(300'000);
  doc["nodes"][299'999]["children"] = {200'000};
  doc["nodes"][199'999].erase("children");  // node 200000 keeps one parent: the loop 200000 -> ... -> 299999
  doc["scenes"][0]["nodes"] = {0};
  EXPECT_EQ(problem(doc), "/nodes/200000: the node is part of a node loop");
  // A node whose parent lies on a loop leads into it, and is named as before: the first node, in index order, whose
  // ancestors never end.
  doc = triangle();
  doc["nodes"] = json::parse(R"([{"mesh": 0}, {"children": [2, 0]}, {"children": [1]}])");
  EXPECT_EQ(path_of(doc), "/nodes/0");
}

// --max-vertices: an accessor's count is checked against the budget before anything is allocated for it, whether or
// not a bufferView pays for its elements.
TEST(GltfDocumentTest, AccessorsBeyondTheVertexBudgetAreRefusedByTheirCount) {
  json doc = triangle();
  GltfDocumentContext context{"t.gltf", ".", false, false, std::nullopt};
  context.max_vertices = 3;
  EXPECT_NO_THROW(check_gltf_document(doc, context));
  context.max_vertices = 2;
  try {
    check_gltf_document(doc, context);
    ADD_FAILURE() << "over the budget";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/accessors/0/count");
    EXPECT_EQ(error.message(), "the accessor has 3 elements, more than the budget of 2 (--max-vertices)");
  }
  // No bufferView at all: 2^24 + 1 zeros declared in a few bytes.
  doc["accessors"].push_back({{"componentType", 5126}, {"count", (1 << 24) + 1}, {"type", "VEC3"}});
  EXPECT_EQ(problem(doc),
            "/accessors/1/count: the accessor has 16777217 elements, more than the budget of 16777216 "
            "(--max-vertices)");
}

TEST(GltfDocumentTest, RequiredExtensionsMustBeUsedAndSupported) {
  json doc = triangle();
  doc["extensionsRequired"] = {"KHR_texture_basisu"};
  EXPECT_EQ(path_of(doc), "/extensionsRequired/0");
  doc["extensionsUsed"] = {"KHR_texture_basisu"};
  EXPECT_NE(problem(doc).find("glint does not support"), std::string::npos);
  doc["extensionsUsed"] = {"KHR_texture_transform"};
  doc["extensionsRequired"] = {"KHR_texture_transform"};
  EXPECT_EQ(problem(doc), "ok");
}

TEST(GltfDocumentTest, WebpImagesNeedTheExtensionAndItsSourceMustResolve) {
  json doc = triangle();
  doc["images"] = json::parse(R"([{"bufferView": 0, "mimeType": "image/webp"}])");
  doc["textures"] = json::parse(R"([{"extensions": {"EXT_texture_webp": {"source": 0}}}])");
  EXPECT_EQ(path_of(doc), "/images/0/mimeType");
  doc["extensionsUsed"] = {"EXT_texture_webp"};
  EXPECT_EQ(problem(doc), "ok");
  doc["textures"][0]["extensions"]["EXT_texture_webp"]["source"] = 4;
  EXPECT_EQ(path_of(doc), "/textures/0/extensions/EXT_texture_webp/source");
}

TEST(GltfDocumentTest, ChecksMeshoptViewsAndFallbackBuffers) {
  json doc = triangle();
  doc["extensionsUsed"] = {"EXT_meshopt_compression"};
  doc["buffers"].push_back(
      json::parse(R"({"byteLength": 36, "extensions": {"EXT_meshopt_compression": {"fallback": true}}})"));
  doc["bufferViews"][0] = json::parse(R"({"buffer": 1, "byteLength": 36, "byteStride": 12, "extensions":
      {"EXT_meshopt_compression": {"buffer": 0, "byteLength": 30, "byteStride": 12, "count": 3, "mode": "ATTRIBUTES"}}})");
  EXPECT_EQ(problem(doc), "ok");
  json bad = doc;
  bad["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["count"] = 4;
  EXPECT_EQ(path_of(bad), "/bufferViews/0/extensions/EXT_meshopt_compression/count");
  bad = doc;
  bad["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["filter"] = "QUATERNION";
  EXPECT_EQ(path_of(bad), "/bufferViews/0/extensions/EXT_meshopt_compression");
  bad = doc;
  bad["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 37;
  EXPECT_EQ(path_of(bad), "/bufferViews/0/extensions/EXT_meshopt_compression/byteLength");
  bad = doc;
  bad["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["buffer"] = 1;
  EXPECT_EQ(path_of(bad), "/bufferViews/0/extensions/EXT_meshopt_compression/buffer");
  bad = doc;
  bad["bufferViews"][0].erase("extensions");
  EXPECT_EQ(path_of(bad), "/bufferViews/0/buffer") << "an uncompressed view of a buffer without data";
  bad = doc;
  bad["extensionsUsed"] = json::array();
  bad["buffers"][1].erase("extensions");
  EXPECT_EQ(path_of(bad), "/buffers/1") << "without the extension, a second buffer needs a URI";
}

TEST(GltfDocumentTest, ChecksDracoPrimitives) {
  json doc = triangle();
  doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  doc["accessors"][0].erase("bufferView");
  json& primitive = doc["meshes"][0]["primitives"][0];
  primitive["extensions"]["KHR_draco_mesh_compression"] =
      json::parse(R"({"bufferView": 0, "attributes": {"POSITION": 0}})");
  EXPECT_EQ(problem(doc), "ok");
  json bad = doc;
  bad["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = 1;
  EXPECT_EQ(path_of(bad), "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/attributes/NORMAL");
  bad = doc;
  bad["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = 3;
  EXPECT_EQ(path_of(bad), "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/bufferView");
  bad = doc;
  bad["meshes"][0]["primitives"][0]["mode"] = 5;
  EXPECT_EQ(path_of(bad), "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression");
}

TEST(GltfDocumentTest, ChecksAttributeAndIndexFormats) {
  json doc = triangle();
  doc["accessors"][0]["type"] = "VEC4";
  doc["accessors"][0]["count"] = 2;
  EXPECT_EQ(path_of(doc), "/meshes/0/primitives/0/attributes/POSITION");
  doc = triangle();
  doc["accessors"].push_back({{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "SCALAR"}});
  doc["meshes"][0]["primitives"][0]["indices"] = 1;
  EXPECT_EQ(path_of(doc), "/meshes/0/primitives/0/indices");
}

TEST(GltfDocumentTest, RejectsNonUnitRotationsAndMatrixWithTrs) {
  json doc = triangle();
  doc["nodes"][0]["rotation"] = {0, 0, 0, 0.5};
  EXPECT_EQ(path_of(doc), "/nodes/0/rotation");
  doc = triangle();
  doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  doc["nodes"][0]["scale"] = {1, 1, 1};
  EXPECT_EQ(path_of(doc), "/nodes/0/matrix");
}

// The same rules for a node's transform as for a JSON instance's (docs/robustness.md, "Bad and hostile files"): a
// projective matrix is refused, a zero scale is not.
TEST(GltfDocumentTest, RejectsAProjectiveMatrixButNotAZeroScale) {
  json doc = triangle();
  doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1};
  EXPECT_EQ(path_of(doc), "/nodes/0/matrix");
  EXPECT_NE(problem(doc).find("must be an affine transform"), std::string::npos);
  doc = triangle();
  doc["nodes"][0]["scale"] = {0.4, 0.4, 0};
  EXPECT_EQ(problem(doc), "ok");
}

TEST(GltfDocumentTest, BufferUrisMayNotLeaveTheFolder) {
  json doc = triangle();
  doc["buffers"][0]["uri"] = "../outside.bin";
  EXPECT_EQ(path_of(doc), "/buffers/0/uri");
  EXPECT_NE(problem(doc).find("leaves the scene's folder"), std::string::npos);
}

TEST(GltfDocumentTest, ElementSizesIncludeMatrixColumnPadding) {
  EXPECT_EQ(gltf_element_size(5126, "VEC3"), 12u);
  EXPECT_EQ(gltf_element_size(5121, "MAT2"), 8u);
  EXPECT_EQ(gltf_element_size(5121, "MAT3"), 12u);
  EXPECT_EQ(gltf_element_size(5123, "MAT3"), 24u);
  EXPECT_EQ(gltf_element_size(5126, "MAT4"), 64u);
}

}  // namespace
}  // namespace glint
