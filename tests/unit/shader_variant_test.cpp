#include "renderer/shader_variant.h"

#include <gtest/gtest.h>

#include <set>

#include "renderer/json_scene.h"

namespace glint {
namespace {

TEST(ShaderVariant, CratesNeedOneTexturedSpecularAttenuatedVariant) {
  const Scene scene = builtin_crates_scene();
  const std::vector<ShaderKey> keys = required_shader_keys(scene, Projection::perspective);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_TRUE(keys[0].textured);
  EXPECT_TRUE(keys[0].specular);
  EXPECT_TRUE(keys[0].attenuation);
  EXPECT_FALSE(keys[0].emissive);
  EXPECT_EQ(keys[0].point_lights, 1);
  EXPECT_EQ(keys[0].directional_lights, 0);
  EXPECT_EQ(keys[0].describe(), "textured specular attenuation | 1 point, 0 directional, 0 spot");
}

TEST(ShaderVariant, FeaturesFollowTheSceneAndNothingElse) {
  Scene scene = builtin_crates_scene({"lights[0].attenuation=0", "materials.crate.specular_color=[0,0,0]"});
  const ShaderKey key = shader_key(scene, scene.materials[0], Projection::orthographic);
  EXPECT_FALSE(key.attenuation);  // k = 0 everywhere: no attenuation code
  EXPECT_FALSE(key.specular);     // black specular colour: no specular code
  EXPECT_TRUE(key.orthographic);
  const std::string defines = key.glsl_defines();
  EXPECT_EQ(defines.find("GLINT_SPECULAR"), std::string::npos);
  EXPECT_EQ(defines.find("GLINT_ATTENUATION"), std::string::npos);
  EXPECT_NE(defines.find("#define GLINT_TEXTURED"), std::string::npos);
  EXPECT_NE(defines.find("#define GLINT_POINT_LIGHTS 1"), std::string::npos);
}

TEST(ShaderVariant, PackedKeysAreDistinctPerFeature) {
  std::set<std::uint32_t> packed;
  ShaderKey base;
  packed.insert(base.packed());
  for (int feature = 0; feature < 8; ++feature) {
    ShaderKey key;
    switch (feature) {
      case 0: key.textured = true; break;
      case 1: key.specular = true; break;
      case 2: key.attenuation = true; break;
      case 3: key.emissive = true; break;
      case 4: key.orthographic = true; break;
      case 5: key.point_lights = 1; break;
      case 6: key.directional_lights = 1; break;
      case 7: key.spot_lights = 1; break;
    }
    EXPECT_TRUE(packed.insert(key.packed()).second) << "feature " << feature << " collides";
  }
}

TEST(ShaderVariant, SourceStartsWithVersionThenDefines) {
  ShaderKey key;
  key.textured = true;
  const std::string source = shader_source(key, true);
  EXPECT_EQ(source.rfind("#version 330 core\n#define GLINT_TEXTURED\n", 0), 0u);
  EXPECT_NE(source.find("uniform sampler2D base_texture"), std::string::npos);
  EXPECT_NE(shader_source(key, false).find("gl_Position"), std::string::npos);
}

}  // namespace
}  // namespace glint
