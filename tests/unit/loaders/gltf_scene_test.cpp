// The glTF loader's conversions, on small documents written by the test: the PBR -> Phong mapping,
// KHR_texture_transform, light falloff, headlight and framing, extras.glint.phong, and what is kept.
#include "renderer/loaders/gltf/gltf_scene.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"
#include "renderer/loaders/gltf/container.h"

namespace glint {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Four float VEC3 positions (0,0,0) (1,0,0) (0,1,0) (5,5,5) and u16 indices 0 1 2 (+ padding): 56 bytes.
const char* const quad_buffer =
    "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAACgQAAAoEAAAKBAAAABAAIAAAA=";

json triangle_document() {
  return json::parse(fmt::format(R"({{
    "asset": {{"version": "2.0"}},
    "buffers": [{{"byteLength": 56, "uri": "{}"}}],
    "bufferViews": [{{"buffer": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 6}}],
    "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [5, 5, 5]}},
                  {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}],
    "materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.5}}}}],
    "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1, "material": 0}}]}}],
    "nodes": [{{"mesh": 0}}],
    "scenes": [{{"nodes": [0]}}]
  }})",
                                 quad_buffer));
}

class GltfSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("glint-gltf-scene-" + std::to_string(std::random_device{}()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  Scene load(const json& doc, const LoadOptions& options = {}) {
    const fs::path file = folder_ / "t.gltf";
    std::ofstream(file) << doc.dump();
    return load_gltf_scene(file, options, disk_files());
  }
  fs::path folder_;
};

TEST(GltfMapping, ShininessFromRoughnessFollowsTheSpecAndIsCapped) {
  EXPECT_DOUBLE_EQ(shininess_from_roughness(0.5), 30.0);  // alpha = 0.25: 2 / 0.0625 - 2
  EXPECT_DOUBLE_EQ(shininess_from_roughness(1.0), 0.0);
  EXPECT_NEAR(shininess_from_roughness(0.2), 1248.0, 1e-9);
  EXPECT_NEAR(shininess_from_roughness(0.0), max_mapped_shininess, 1e-6 * max_mapped_shininess);
}

TEST(GltfMapping, SpecularColourFadesWithRoughness) {
  EXPECT_EQ(specular_from_pbr(glm::dvec3(0.8, 0.1, 0.1), 0.0, 0.5), glm::dvec3(0.02));
  const glm::dvec3 gold = specular_from_pbr(glm::dvec3(1, 0.77, 0.34), 1.0, 0.2);
  EXPECT_NEAR(gold.x, 0.8, 1e-12);
  EXPECT_NEAR(gold.y, 0.616, 1e-12);
  EXPECT_EQ(specular_from_pbr(glm::dvec3(1), 1.0, 1.0), glm::dvec3(0.0));
}

TEST(GltfMapping, TextureTransformIsTranslationRotationScale) {
  // Scale first, then rotate (90 degrees turns +u to -v, the convention of the Khronos sample models and
  // implementations, KhronosGroup/glTF#1563), then offset: (1, 0) -> (2, 0) -> (0, -2) -> (0.5, -2).
  const glm::dmat3 m = texture_transform_matrix({0.5, 0.0}, glm::radians(90.0), {2.0, 2.0});
  const glm::dvec3 uv = m * glm::dvec3(1, 0, 1);
  EXPECT_NEAR(uv.x, 0.5, 1e-12);
  EXPECT_NEAR(uv.y, -2.0, 1e-12);
  const glm::dvec3 origin = m * glm::dvec3(0, 0, 1);
  EXPECT_NEAR(origin.x, 0.5, 1e-12);
  EXPECT_NEAR(origin.y, 0.0, 1e-12);
}

TEST_F(GltfSceneTest, MapsTheMaterialAndKeepsOnlyTheReferencedVertices) {
  const Scene scene = load(triangle_document());
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].vertices.size(), 3u) << "the fourth vertex is never indexed";
  const Material& material = scene.materials.at(scene.instances.at(0).material);
  EXPECT_EQ(material.color, glm::dvec3(0.8, 0.1, 0.1));
  EXPECT_DOUBLE_EQ(material.shininess, 30.0);
  EXPECT_FALSE(material.double_sided);
  // No normals: flat ones, facing +z for this counter-clockwise triangle.
  EXPECT_EQ(scene.meshes[0].vertices[0].normal, glm::vec3(0, 0, 1));
}

TEST_F(GltfSceneTest, WithoutCameraOrLightsTheSceneIsFramedAndLitByAHeadlight) {
  const Scene scene = load(triangle_document());
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_TRUE(scene.lights[0].headlight);
  ASSERT_TRUE(scene.camera.look_at.has_value());
  EXPECT_NEAR(scene.camera.look_at->x, 0.5, 1e-12);  // the triangle's bounding-box centre
  EXPECT_NEAR(scene.camera.look_at->y, 0.5, 1e-12);
  EXPECT_GT(scene.camera.position.z, 1.0);
  EXPECT_DOUBLE_EQ(scene.camera.fov_y_deg, 50.0);
  EXPECT_LT(scene.camera.near_plane, scene.camera.position.z);
  EXPECT_GT(scene.camera.far_plane, scene.camera.position.z);
}

TEST_F(GltfSceneTest, PointLightFalloffMapsOntoTheTutorialsAttenuation) {
  json doc = triangle_document();
  doc["extensionsUsed"] = {"KHR_lights_punctual"};
  doc["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 2.0}, {"range", 10.0}}};
  doc["nodes"].push_back({{"translation", {0, 0, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  doc["scenes"][0]["nodes"] = {0, 1};
  const Scene inverse_square = load(doc);
  ASSERT_EQ(inverse_square.lights.size(), 1u);
  const Light& light = inverse_square.lights[0];
  const double k = 1.0 / (gltf_light_core_radius * gltf_light_core_radius);
  EXPECT_DOUBLE_EQ(light.attenuation, k);
  EXPECT_DOUBLE_EQ(light.intensities.x, 2.0 * k);
  EXPECT_DOUBLE_EQ(light.ambient_scale, 1.0 / k);
  EXPECT_EQ(light.position, glm::dvec3(0, 0, 3));
  // At 2 m the tutorial's formula (docs/dev/shading.md, "glTF lights") with these values is the inverse-square law
  // within 1e-6.
  const double d = 2.0;
  EXPECT_NEAR(light.intensities.x / (1 + light.attenuation * d * d), 2.0 / (d * d), 1e-6 * 2.0 / (d * d));
  LoadOptions phong;
  phong.light_falloff = LightFalloff::phong;
  const Scene tutorial_scene = load(doc, phong);
  const Light& tutorial = tutorial_scene.lights.at(0);
  EXPECT_DOUBLE_EQ(tutorial.attenuation, 0.01);  // 1 / range^2
  EXPECT_DOUBLE_EQ(tutorial.intensities.x, 2.0);
}

TEST_F(GltfSceneTest, ExtrasGlintPhongOverridesTheMapping) {
  json doc = triangle_document();
  doc["materials"][0]["extras"] = {
      {"glint", {{"phong", {{"shininess", 80}, {"specular_color", {1, 1, 1}}, {"ambient_coefficient", 0.005}}}}}};
  const Scene scene = load(doc);
  const Material& material = scene.materials.at(0);
  EXPECT_DOUBLE_EQ(material.shininess, 80.0);
  EXPECT_EQ(material.specular_color, glm::dvec3(1.0));
  EXPECT_EQ(material.ambient_coefficient, 0.005);
  doc["materials"][0]["extras"]["glint"]["phong"]["roughness"] = 1;
  try {
    load(doc);
    ADD_FAILURE() << "accepted an unknown key";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/materials/0/extras/glint/phong/roughness");
  }
}

TEST_F(GltfSceneTest, ATextureWithoutItsUvSetIsDroppedWithAWarning) {
  json doc = triangle_document();
  doc["images"] = {{{"uri", "missing-is-fine-it-is-never-read.png"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  // The image must exist (the validator's IO_ERROR), though it is never decoded: a 1x1 PNG header suffices.
  const unsigned char png[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13,  'I', 'H', 'D', 'R', 0, 0, 0,
                               1,    0,   0,   0,   1,    8,    6,    0,    0, 0, 0, 0,   0,   0,   0,   0,   0, 0, 'I',
                               'D',  'A', 'T', 0,   0,    0,    0,    0,    0, 0, 0, 'I', 'E', 'N', 'D', 0,   0, 0, 0};
  std::ofstream(folder_ / "missing-is-fine-it-is-never-read.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png), sizeof(png));
  const Scene scene = load(doc);
  EXPECT_FALSE(scene.materials.at(0).texture.has_value());
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("/meshes/0/primitives/0: material 0 has a baseColorTexture but the primitive has no "
                                   "TEXCOORD_0"),
            std::string::npos)
      << scene.warnings[0];
  EXPECT_EQ(scene.load_report.at(0), "images: 1 in the file, 0 used by rendered materials, 1 never decoded");
}

TEST_F(GltfSceneTest, MetallicRoughnessAndOcclusionTexturesAreDataTexturesOfTheirOwn) {
  json doc = triangle_document();
  // TEXCOORD_0 for the triangle (three UVs after the positions' 48 bytes and the indices' 8).
  doc["buffers"].push_back(
      {{"byteLength", 24}, {"uri", "data:application/octet-stream;base64,AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/"}});
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteLength", 24}});
  doc["accessors"].push_back({{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}});
  doc["accessors"][0]["count"] = 3;
  doc["accessors"][0]["max"] = {1, 1, 0};
  doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
  doc["images"] = {{{"uri", "orm.png"}}};
  doc["textures"] = {{{"source", 0}}};
  json& pbr = doc["materials"][0]["pbrMetallicRoughness"];
  pbr["baseColorTexture"] = {{"index", 0}};
  pbr["metallicRoughnessTexture"] = {{"index", 0}};
  doc["materials"][0]["occlusionTexture"] = {{"index", 0}, {"strength", 0.25}};
  const unsigned char png[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13,  'I', 'H', 'D', 'R', 0, 0, 0,
                               1,    0,   0,   0,   1,    8,    6,    0,    0, 0, 0, 0,   0,   0,   0,   0,   0, 0, 'I',
                               'D',  'A', 'T', 0,   0,    0,    0,    0,    0, 0, 0, 'I', 'E', 'N', 'D', 0,   0, 0, 0};
  std::ofstream(folder_ / "orm.png", std::ios::binary).write(reinterpret_cast<const char*>(png), sizeof(png));
  const Scene scene = load(doc);
  const Material& material = scene.materials.at(0);
  ASSERT_TRUE(material.texture && material.metallic_roughness_texture && material.occlusion_texture);
  EXPECT_TRUE(scene.textures.at(*material.texture).srgb);
  // One image, two uses: colour for the base, data for the other two, which share one texture.
  EXPECT_NE(material.metallic_roughness_texture->texture, *material.texture);
  EXPECT_EQ(material.occlusion_texture->texture, material.metallic_roughness_texture->texture);
  EXPECT_FALSE(scene.textures.at(material.occlusion_texture->texture).srgb);
  EXPECT_EQ(material.metallic_factor, 0.0);
  EXPECT_EQ(material.roughness_factor, 0.5);
  EXPECT_EQ(material.occlusion_strength, 0.25);
  doc["materials"][0]["normalTexture"] = {{"index", 0}, {"scale", 0.5}};
  const Scene with_normals = load(doc);
  ASSERT_TRUE(with_normals.materials.at(0).normal_texture);
  EXPECT_EQ(with_normals.materials.at(0).normal_scale, 0.5);
  EXPECT_FALSE(with_normals.textures.at(with_normals.materials.at(0).normal_texture->texture).srgb);
  EXPECT_TRUE(with_normals.meshes.at(0).tangents.empty()) << "no TANGENT in the file: derived per pixel";
  // Phong values of the material's own replace the texture's mapping.
  doc["materials"][0]["extras"]["glint"]["phong"] = {{"shininess", 12}};
  EXPECT_FALSE(load(doc).materials.at(0).metallic_roughness_texture);
}

TEST_F(GltfSceneTest, UsedExtensionsGlintLacksAreIgnoredWithOneWarning) {
  json doc = triangle_document();
  doc["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_texture_transform", "KHR_xmp_json_ld"};
  doc["materials"][0]["extensions"]["KHR_materials_clearcoat"] = {{"clearcoatFactor", 1.0}};
  const Scene scene = load(doc);
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("ignoring extensions glint does not implement: KHR_materials_clearcoat, "
                                   "KHR_xmp_json_ld (used, not required"),
            std::string::npos)
      << scene.warnings[0];
  EXPECT_NE(
      std::find(scene.load_report.begin(), scene.load_report.end(),
                "extensions: implemented KHR_texture_transform; ignored KHR_materials_clearcoat, KHR_xmp_json_ld"),
      scene.load_report.end());
  // The same extension required is still an error naming it.
  doc["extensionsRequired"] = {"KHR_materials_clearcoat"};
  try {
    load(doc);
    FAIL() << "loaded";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/extensionsRequired/0");
    EXPECT_NE(error.message().find("KHR_materials_clearcoat"), std::string::npos) << error.message();
  }
}

// A buffer's data: URI is decoded once and tinygltf given a stand-in (issue 28), except for a buffer that holds an
// image in a bufferView, which tinygltf reads while it parses: the image's bytes are the file's, not past the end of
// a one-byte stand-in. And a data: URI holding more than its byteLength is refused, as tinygltf refused it.
TEST_F(GltfSceneTest, AnImageInADataBuffersBufferViewKeepsItsBytes) {
  const std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0,   0,   0,   13, 'I', 'H', 'D',
                                          'R',  0,   0,   0,   1,    0,    0,    0,    1,   8,   6,   0,  0,   0,   0,
                                          0,    0,   0,   0,   0,    0,    0,    'I',  'D', 'A', 'T', 0,  0,   0,   0,
                                          0,    0,   0,   0,   'I',  'E',  'N',  'D',  0,   0,   0,   0};
  std::vector<unsigned char> bytes = decode_data_uri(quad_buffer)->bytes;
  bytes.insert(bytes.end(), png.begin(), png.end());
  const auto base64 = [](const std::vector<unsigned char>& data) {
    static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
      const std::size_t left = data.size() - i;
      const unsigned value = (unsigned{data[i]} << 16) | (left > 1 ? unsigned{data[i + 1]} << 8 : 0u) |
                             (left > 2 ? unsigned{data[i + 2]} : 0u);
      out += alphabet[(value >> 18) & 63];
      out += alphabet[(value >> 12) & 63];
      out += left > 1 ? alphabet[(value >> 6) & 63] : '=';
      out += left > 2 ? alphabet[value & 63] : '=';
    }
    return out;
  };
  json doc = triangle_document();
  doc["buffers"][0] = {{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}};
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 56}, {"byteLength", png.size()}});
  doc["accessors"].push_back(
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}, {"byteOffset", 0}});
  doc["bufferViews"][0]["byteStride"] = 12;
  doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
  doc["images"] = {{{"bufferView", 2}, {"mimeType", "image/png"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  const Scene scene = load(doc);
  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_EQ(scene.textures[0].encoded, png);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].vertices[1].position, glm::vec3(1, 0, 0));

  json longer = triangle_document();
  longer["buffers"][0]["byteLength"] = 55;  // the URI holds 56
  try {
    load(longer);
    ADD_FAILURE() << "a data: URI longer than its byteLength loaded";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/buffers/0/uri");
    EXPECT_NE(error.message().find("not the declared byteLength 55"), std::string::npos) << error.what();
  }
}

// The loader reads every file through its FileSource: a scene in a folder that exists only in memory loads as it
// would from disk, its buffers and images included, with the same confinement (what the fuzz targets rely on).
TEST_F(GltfSceneTest, AFolderInMemoryLoadsAsTheSameFolderOnDisk) {
  json doc = triangle_document();
  const std::vector<unsigned char> buffer = decode_data_uri(quad_buffer)->bytes;
  doc["buffers"][0]["uri"] = "mesh/tri.bin";
  // TEXCOORD_0 from the positions' first two floats, so that the base colour texture is used.
  doc["accessors"].push_back(
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}, {"byteOffset", 0}});
  doc["bufferViews"][0]["byteStride"] = 12;
  doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
  doc["images"] = {{{"uri", "base%20colour.png"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  const std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0,   0,   0,   13, 'I', 'H', 'D',
                                          'R',  0,   0,   0,   1,    0,    0,    0,    1,   8,   6,   0,  0,   0,   0,
                                          0,    0,   0,   0,   0,    0,    0,    'I',  'D', 'A', 'T', 0,  0,   0,   0,
                                          0,    0,   0,   0,   'I',  'E',  'N',  'D',  0,   0,   0,   0};
  const std::string text = doc.dump();
  const fs::path root = "/glint-test-folder-that-is-not-on-disk";
  ASSERT_FALSE(fs::exists(root));
  InMemoryFolder memory(root);
  memory.add("scene/t.gltf", {text.begin(), text.end()});
  memory.add("scene/mesh/tri.bin", buffer);
  memory.add("scene/base colour.png", png);
  const Scene from_memory = load_gltf_scene(root / "scene/t.gltf", {}, memory);

  fs::create_directories(folder_ / "mesh");
  std::ofstream(folder_ / "mesh/tri.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(buffer.data()), static_cast<std::streamsize>(buffer.size()));
  std::ofstream(folder_ / "base colour.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const Scene from_disk = load(doc);

  ASSERT_EQ(from_memory.meshes.size(), 1u);
  ASSERT_EQ(from_disk.meshes.size(), 1u);
  ASSERT_EQ(from_memory.meshes[0].vertices.size(), from_disk.meshes[0].vertices.size());
  for (std::size_t v = 0; v < from_disk.meshes[0].vertices.size(); ++v) {
    EXPECT_EQ(from_memory.meshes[0].vertices[v].position, from_disk.meshes[0].vertices[v].position);
    EXPECT_EQ(from_memory.meshes[0].vertices[v].uv, from_disk.meshes[0].vertices[v].uv);
  }
  EXPECT_EQ(from_memory.meshes[0].indices, from_disk.meshes[0].indices);
  ASSERT_EQ(from_memory.textures.size(), 1u);
  ASSERT_EQ(from_disk.textures.size(), 1u);
  EXPECT_EQ(from_memory.textures[0].file, root / "scene/base colour.png");
  // Both keep the image's bytes as the loader read them: the renderer never opens the file by name again.
  EXPECT_EQ(from_memory.textures[0].encoded, png);
  EXPECT_EQ(from_disk.textures[0].encoded, png);

  // The same refusals as on disk: a URI out of the folder, a missing buffer, a missing scene file.
  const auto message_of = [&](const json& changed) {
    const std::string changed_text = changed.dump();
    memory.add("scene/t.gltf", {changed_text.begin(), changed_text.end()});
    try {
      load_gltf_scene(root / "scene/t.gltf", {}, memory);
    } catch (const InputError& error) {
      return error.path() + ": " + error.message();
    }
    return std::string("loaded");
  };
  json outside = doc;
  outside["buffers"][0]["uri"] = "../scene/mesh/tri.bin";
  EXPECT_EQ(message_of(outside), "/buffers/0/uri: URI '../scene/mesh/tri.bin' leaves the scene's folder");
  json missing = doc;
  missing["buffers"][0]["uri"] = "mesh/other.bin";
  EXPECT_EQ(message_of(missing), "/buffers/0/uri: resource not found: " + (root / "scene/mesh/other.bin").string());
  json folder_as_image = doc;
  folder_as_image["images"][0]["uri"] = "mesh";
  EXPECT_EQ(message_of(folder_as_image), "/images/0/uri: resource not found: " + (root / "scene/mesh").string());
  try {
    load_gltf_scene(root / "scene/absent.gltf", {}, memory);
    ADD_FAILURE() << "loaded a file the folder does not hold";
  } catch (const InputError& error) {
    EXPECT_EQ(error.message(), "cannot read: No such file or directory");
  }
}

}  // namespace
}  // namespace glint
