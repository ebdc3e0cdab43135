#include "renderer/render/shader_key.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <set>

#include "renderer/loaders/json_scene.h"
#include "renderer/scene/camera.h"

namespace glint {
namespace {

TEST(ShaderVariant, CratesNeedOneTexturedSpecularAttenuatedVariant) {
  const Scene scene = builtin_crates_scene();
  const std::vector<ShaderKey> keys = required_shader_keys(scene, Projection::perspective);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_TRUE(keys[0].has(ShaderFeature::textured));
  EXPECT_TRUE(keys[0].has(ShaderFeature::specular));
  EXPECT_TRUE(keys[0].has(ShaderFeature::attenuation));
  EXPECT_FALSE(keys[0].has(ShaderFeature::emissive));
  EXPECT_EQ(keys[0].point_lights, 1);
  EXPECT_EQ(keys[0].directional_lights, 0);
  EXPECT_EQ(keys[0].describe(), "textured specular attenuation | 1 point, 0 directional, 0 spot");
}

TEST(ShaderVariant, FeaturesFollowTheSceneAndNothingElse) {
  Scene scene = builtin_crates_scene({"lights[0].attenuation=0", "materials.crate.specular_color=[0,0,0]"});
  const ShaderKey key = shader_key(scene, scene.materials[0], scene.meshes[0], Projection::orthographic);
  EXPECT_FALSE(key.has(ShaderFeature::attenuation));  // k = 0 everywhere: no attenuation code
  EXPECT_FALSE(key.has(ShaderFeature::specular));     // black specular colour: no specular code
  EXPECT_TRUE(key.has(ShaderFeature::orthographic));
  const std::string defines = key.glsl_defines();
  EXPECT_EQ(defines.find("GLINT_SPECULAR"), std::string::npos);
  EXPECT_EQ(defines.find("GLINT_ATTENUATION"), std::string::npos);
  EXPECT_NE(defines.find("#define GLINT_TEXTURED"), std::string::npos);
  EXPECT_NE(defines.find("#define GLINT_POINT_LIGHTS 1"), std::string::npos);
}

TEST(ShaderVariant, PackedKeysAreDistinctPerFeature) {
  std::set<std::uint64_t> packed{ShaderKey{}.packed()};
  for (const ShaderFeatureRow& row : shader_features) {
    EXPECT_TRUE(packed.insert(ShaderKey{}.set(row.feature).packed()).second) << row.name << " collides";
  }
  EXPECT_TRUE(packed.insert(ShaderKey{.point_lights = 1}.packed()).second);
  EXPECT_TRUE(packed.insert(ShaderKey{.directional_lights = 1}.packed()).second);
  EXPECT_TRUE(packed.insert(ShaderKey{.spot_lights = 1}.packed()).second);
  ShaderKey most;
  most.point_lights = most.directional_lights = most.spot_lights = max_lights_per_type;
  EXPECT_TRUE(packed.insert(most.packed()).second) << "light counts up to the maximum keep their own bits";
}

TEST(ShaderVariant, TheFeatureTableIsTheKeyTheDescriptionAndTheDefines) {
  std::set<std::string_view> names, defines;
  for (std::size_t i = 0; i < shader_features.size(); ++i) {
    const ShaderFeatureRow& row = shader_features[i];
    EXPECT_EQ(static_cast<std::size_t>(row.feature), i) << "rows in enum order";
    EXPECT_TRUE(names.insert(row.name).second) << row.name;
    EXPECT_TRUE(defines.insert(row.define).second) << row.define;
    EXPECT_FALSE(row.meaning.empty()) << row.name;
    const ShaderKey key = ShaderKey{}.set(row.feature);
    EXPECT_EQ(key.describe(), fmt::format("{} | 0 point, 0 directional, 0 spot", row.name));
    EXPECT_EQ(key.glsl_defines().rfind(fmt::format("#define {}\n#define GLINT_POINT_LIGHTS 0", row.define), 0), 0u);
    // Every define is one the shaders test for: a feature the GLSL ignores would compile a useless variant.
    const std::string source = shader_source(key, true) + shader_source(key, false);
    const bool tested = source.find(fmt::format("defined({})", row.define)) != std::string::npos ||
                        source.find(fmt::format("def {}", row.define)) != std::string::npos;
    EXPECT_TRUE(tested) << row.define << " is not used by the shaders";
  }
}

// A plain scene to vary one field of at a time: one point light, one material, one triangle mesh.
struct PlainScene {
  Scene scene;
  PlainScene() {
    scene.lights.emplace_back();
    scene.materials.emplace_back();
    scene.meshes.emplace_back();
  }
  ShaderKey key() const { return shader_key(scene, scene.materials[0], scene.meshes[0], Projection::perspective); }
};

TEST(ShaderVariant, GltfFeaturesAreOffForWhatJsonScenesContain) {
  const ShaderKey key = PlainScene().key();
  EXPECT_EQ(key, ShaderKey{.point_lights = 1});
  EXPECT_EQ(key.describe(), "constant | 1 point, 0 directional, 0 spot");
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(GLINT_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "schema.json") continue;
    const Scene scene = load_json_scene(entry.path());
    for (const ShaderKey& required : required_shader_keys(scene, scene.camera.projection)) {
      EXPECT_EQ(required.glsl_defines().find("GLINT_VERTEX_COLOR"), std::string::npos);
      EXPECT_EQ(required.glsl_defines().find("GLINT_ALPHA"), std::string::npos);
      EXPECT_EQ(required.glsl_defines().find("UV"), std::string::npos);
      EXPECT_EQ(required.glsl_defines().find("GLINT_FLIP_BACK_NORMALS"), std::string::npos);
    }
  }
}

TEST(ShaderVariant, VertexColourFollowsTheMesh) {
  PlainScene plain;
  plain.scene.meshes[0].has_vertex_colors = true;
  EXPECT_TRUE(plain.key().has(ShaderFeature::vertex_color));
  EXPECT_NE(plain.key().glsl_defines().find("#define GLINT_VERTEX_COLOR\n"), std::string::npos);
}

TEST(ShaderVariant, TextureBindingsChooseUvSetsAndTransforms) {
  PlainScene plain;
  Material& material = plain.scene.materials[0];
  material.texture = 0;
  material.texture_uv_set = 1;
  EXPECT_TRUE(plain.key().has(ShaderFeature::texture_uv1));
  EXPECT_FALSE(plain.key().has(ShaderFeature::uv_transform)) << "an identity transform needs no code";
  material.texture_uv_transform[2] = glm::dvec3(0.5, 0.0, 1.0);  // KHR_texture_transform offset
  EXPECT_TRUE(plain.key().has(ShaderFeature::uv_transform));

  material.emissive_texture = TextureBinding{0, 1, glm::dmat3(1.0)};
  EXPECT_FALSE(plain.key().has(ShaderFeature::emissive_textured))
      << "a black emissive colour adds nothing, textured or not";
  material.emissive = glm::dvec3(1.0);
  EXPECT_TRUE(plain.key().has(ShaderFeature::emissive_textured));
  EXPECT_TRUE(plain.key().has(ShaderFeature::emissive_uv1));
  EXPECT_EQ(
      plain.key().describe(),
      "textured emissive emissive-textured texture-uv1 emissive-uv1 uv-transform | 1 point, 0 directional, 0 spot");
}

TEST(ShaderVariant, DataTexturesAreVariantBitsOnlyTheirMaterialsGet) {
  PlainScene plain;
  Material& material = plain.scene.materials[0];
  EXPECT_FALSE(plain.key().has(ShaderFeature::metallic_roughness_textured));
  EXPECT_FALSE(plain.key().has(ShaderFeature::occlusion_textured));
  material.metallic_roughness_texture = TextureBinding{0, 1, glm::dmat3(1.0)};
  material.occlusion_texture = TextureBinding{0, 0, glm::dmat3(1.0)};
  material.occlusion_strength = 0.0;
  const ShaderKey key = plain.key();
  EXPECT_TRUE(key.has(ShaderFeature::metallic_roughness_textured));
  EXPECT_TRUE(key.has(ShaderFeature::metallic_roughness_uv1));
  EXPECT_TRUE(key.has(ShaderFeature::specular)) << "the texture's specular colour is black only at roughness 1";
  EXPECT_FALSE(key.has(ShaderFeature::occlusion_textured)) << "strength 0 occludes nothing: never sampled";
  const MaterialTextures sampled = sampled_textures(material, key);
  const std::optional<TextureBinding>& metallic_roughness = sampled[gl::TextureSlot::metallic_roughness];
  ASSERT_TRUE(metallic_roughness);
  EXPECT_EQ(metallic_roughness->texture, 0u);
  EXPECT_EQ(metallic_roughness->uv_set, 1) << "sampled through the binding's own UV set";
  EXPECT_FALSE(sampled[gl::TextureSlot::occlusion]);
  EXPECT_FALSE(sampled[gl::TextureSlot::base]) << "the material has no base colour texture";
  // The base colour texture is sampled through the material's own UV set and transform.
  material.texture = 0;
  material.texture_uv_set = 1;
  material.texture_uv_transform = glm::dmat3(2.0);
  const std::optional<TextureBinding> base = sampled_textures(material, plain.key())[gl::TextureSlot::base];
  ASSERT_TRUE(base);
  EXPECT_EQ(base->uv_set, 1);
  EXPECT_EQ(base->uv_transform, glm::dmat3(2.0));
  material.occlusion_strength = 1.0;
  EXPECT_TRUE(plain.key().has(ShaderFeature::occlusion_textured));
  material.normal_texture = TextureBinding{0, 0, glm::dmat3(1.0)};
  EXPECT_TRUE(plain.key().has(ShaderFeature::normal_textured));
  EXPECT_FALSE(plain.key().has(ShaderFeature::normal_tangents)) << "the mesh has no TANGENT";
  plain.scene.meshes[0].tangents.assign(3, glm::vec4(1, 0, 0, 1));
  EXPECT_TRUE(plain.key().has(ShaderFeature::normal_tangents));
  plain.scene.meshes[0].mode = PrimitiveMode::lines;
  EXPECT_FALSE(plain.key().has(ShaderFeature::normal_textured)) << "lines have no surface frame";
  EXPECT_NE(plain.key().glsl_defines().find("#define GLINT_OCCLUSION_TEXTURE"), std::string::npos);
}

TEST(ShaderVariant, AlphaModesAreDefines) {
  PlainScene plain;
  plain.scene.materials[0].alpha_mode = AlphaMode::mask;
  EXPECT_TRUE(plain.key().has(ShaderFeature::alpha_mask));
  EXPECT_NE(plain.key().glsl_defines().find("#define GLINT_ALPHA_MASK\n"), std::string::npos);
  plain.scene.materials[0].alpha_mode = AlphaMode::blend;
  EXPECT_NE(plain.key().glsl_defines().find("#define GLINT_ALPHA_BLEND\n"), std::string::npos);
  EXPECT_EQ(plain.key().glsl_defines().find("GLINT_ALPHA_MASK"), std::string::npos);
}

TEST(ShaderVariant, BackFaceNormalsFlipOnlyForDoubleSidedTrianglesThatAskForIt) {
  PlainScene plain;
  Material& material = plain.scene.materials[0];
  EXPECT_FALSE(plain.key().has(ShaderFeature::flip_back_normals)) << "JSON materials are double-sided without the flip";
  material.flip_back_face_normals = true;
  EXPECT_TRUE(plain.key().has(ShaderFeature::flip_back_normals));
  material.double_sided = false;
  EXPECT_FALSE(plain.key().has(ShaderFeature::flip_back_normals)) << "culled back faces are never shaded";
  material.double_sided = true;
  plain.scene.meshes[0].mode = PrimitiveMode::lines;
  EXPECT_FALSE(plain.key().has(ShaderFeature::flip_back_normals)) << "lines have no back";
}

TEST(ShaderVariant, AFlattenedInstanceFlipsItsBackNormalsWhateverTheMaterial) {
  PlainScene plain;
  const Material& material = plain.scene.materials[0];  // JSON's: double-sided, no flip
  const Mesh& mesh = plain.scene.meshes[0];
  EXPECT_TRUE(
      shader_key(plain.scene, material, mesh, Projection::perspective, true).has(ShaderFeature::flip_back_normals));
  Instance flattened;
  flattened.world = glm::scale(glm::dmat4(1.0), glm::dvec3(0.4, 0.4, 0.0));
  plain.scene.instances.push_back(flattened);
  EXPECT_TRUE(flattens(flattened.world));
  EXPECT_FALSE(flattens(glm::scale(glm::dmat4(1.0), glm::dvec3(0.4, 0.4, 1e-300))));
  // A zero scale between two rotations (a parent's and a child's) leaves a determinant of rounding size.
  const glm::dmat4 turned = glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 2, 3))) *
                            glm::scale(glm::dmat4(1.0), glm::dvec3(2.0, 0.5, 0.0)) *
                            glm::rotate(glm::dmat4(1.0), -1.1, glm::normalize(glm::dvec3(-2, 1, 1)));
  EXPECT_TRUE(flattens(turned));
  const std::vector<ShaderKey> keys = required_shader_keys(plain.scene, Projection::perspective);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_TRUE(keys[0].has(ShaderFeature::flip_back_normals));
}

TEST(ShaderVariant, PointsAndLinesWithoutNormalsAreUnlitAndNeedNoLights) {
  PlainScene plain;
  plain.scene.lights[0].attenuation = 1.0;
  plain.scene.materials[0].specular_color = glm::dvec3(1.0);
  plain.scene.meshes[0].has_normals = false;
  EXPECT_FALSE(plain.key().has(ShaderFeature::unlit)) << "triangles get flat normals from the loader";
  for (PrimitiveMode mode : {PrimitiveMode::points, PrimitiveMode::lines}) {
    plain.scene.meshes[0].mode = mode;
    EXPECT_EQ(plain.key(), ShaderKey{}.set(ShaderFeature::unlit));
  }
  plain.scene.meshes[0].has_normals = true;
  EXPECT_FALSE(plain.key().has(ShaderFeature::unlit));
  EXPECT_EQ(plain.key().point_lights, 1);
}

TEST(ShaderVariant, SourceStartsWithVersionThenDefines) {
  ShaderKey key;
  key.set(ShaderFeature::textured);
  const std::string source = shader_source(key, true);
  EXPECT_EQ(source.rfind("#version 330 core\n#define GLINT_TEXTURED\n", 0), 0u);
  EXPECT_NE(source.find("uniform sampler2D base_texture"), std::string::npos);
  EXPECT_NE(shader_source(key, false).find("gl_Position"), std::string::npos);
}

}  // namespace
}  // namespace glint
