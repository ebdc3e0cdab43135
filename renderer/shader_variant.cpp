#include "renderer/shader_variant.h"

#include <fmt/format.h>

#include <algorithm>
#include <string_view>

namespace glint::shaders {
extern const std::string_view common_glsl;
extern const std::string_view phong_vert;
extern const std::string_view phong_frag;
}  // namespace glint::shaders

namespace glint {
namespace {

std::uint8_t count_lights(const Scene& scene, LightType type) {
  const auto count = std::count_if(scene.lights.begin(), scene.lights.end(),
                                   [type](const Light& light) { return light.type == type; });
  return static_cast<std::uint8_t>(std::min<long>(count, max_lights_per_type));
}

}  // namespace

std::uint32_t ShaderKey::packed() const {
  return static_cast<std::uint32_t>(textured) | static_cast<std::uint32_t>(specular) << 1 |
         static_cast<std::uint32_t>(attenuation) << 2 | static_cast<std::uint32_t>(emissive) << 3 |
         static_cast<std::uint32_t>(orthographic) << 4 | static_cast<std::uint32_t>(point_lights) << 8 |
         static_cast<std::uint32_t>(directional_lights) << 16 | static_cast<std::uint32_t>(spot_lights) << 24;
}

std::string ShaderKey::describe() const {
  std::string features;
  auto add = [&features](bool on, std::string_view name) {
    if (!on) return;
    if (!features.empty()) features += ' ';
    features += name;
  };
  add(textured, "textured");
  add(specular, "specular");
  add(attenuation, "attenuation");
  add(emissive, "emissive");
  add(orthographic, "orthographic");
  if (features.empty()) features = "constant";
  return fmt::format("{} | {} point, {} directional, {} spot", features, point_lights, directional_lights,
                     spot_lights);
}

std::string ShaderKey::glsl_defines() const {
  std::string defines;
  auto flag = [&defines](bool on, std::string_view name) {
    if (on) defines += fmt::format("#define {}\n", name);
  };
  flag(textured, "GLINT_TEXTURED");
  flag(specular, "GLINT_SPECULAR");
  flag(attenuation, "GLINT_ATTENUATION");
  flag(emissive, "GLINT_EMISSIVE");
  flag(orthographic, "GLINT_ORTHOGRAPHIC");
  defines += fmt::format("#define GLINT_POINT_LIGHTS {}\n#define GLINT_DIRECTIONAL_LIGHTS {}\n#define GLINT_SPOT_LIGHTS {}\n",
                         point_lights, directional_lights, spot_lights);
  return defines;
}

ShaderKey shader_key(const Scene& scene, const Material& material, Projection projection) {
  ShaderKey key;
  key.textured = material.texture.has_value();
  key.specular = material.specular_color != glm::dvec3(0.0);
  key.emissive = material.emissive != glm::dvec3(0.0);
  key.orthographic = projection == Projection::orthographic;
  key.attenuation = std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& light) {
    return light.type != LightType::directional && light.attenuation > 0.0;
  });
  key.point_lights = count_lights(scene, LightType::point);
  key.directional_lights = count_lights(scene, LightType::directional);
  key.spot_lights = count_lights(scene, LightType::spot);
  return key;
}

std::vector<ShaderKey> required_shader_keys(const Scene& scene, Projection projection) {
  std::vector<ShaderKey> keys;
  for (const Instance& instance : scene.instances) {
    const ShaderKey key = shader_key(scene, scene.materials.at(instance.material), projection);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

std::string shader_source(const ShaderKey& key, bool fragment_stage) {
  std::string source = "#version 330 core\n";
  source += key.glsl_defines();
  source += "#line 1 1\n";  // source string 1: common.glsl, so compile errors name the right line
  source += shaders::common_glsl;
  source += fragment_stage ? "\n#line 1 3\n" : "\n#line 1 2\n";
  source += fragment_stage ? shaders::phong_frag : shaders::phong_vert;
  return source;
}

}  // namespace glint
