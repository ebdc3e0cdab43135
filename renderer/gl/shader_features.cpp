#include "renderer/gl/shader_features.h"

#include <fmt/format.h>

namespace glint::shaders {
extern const std::string_view common_glsl;
extern const std::string_view lighting_glsl;
extern const std::string_view phong_vert;
extern const std::string_view phong_frag;
extern const std::string_view resolve_vert;
extern const std::string_view resolve_frag;
extern const std::string_view clear_frag;
}  // namespace glint::shaders

namespace glint {

static_assert(shader_features.size() <= 32, "feature bits below the light counts of packed()");

std::uint64_t ShaderKey::packed() const {
  return static_cast<std::uint64_t>(features) | static_cast<std::uint64_t>(point_lights) << 32 |
         static_cast<std::uint64_t>(directional_lights) << 40 | static_cast<std::uint64_t>(spot_lights) << 48;
}

bool is_pass_feature(ShaderFeature feature) {
  return feature >= ShaderFeature::pass_geometry && feature <= ShaderFeature::pass_albedo;
}

std::vector<std::string_view> ShaderKey::feature_names() const {
  std::vector<std::string_view> names;
  for (const ShaderFeatureRow& row : shader_features) {
    if (has(row.feature)) names.push_back(row.name);
  }
  return names;
}

std::string ShaderKey::describe() const {
  std::string features_text;
  for (std::string_view name : feature_names())
    features_text += fmt::format("{}{}", features_text.empty() ? "" : " ", name);
  if (features_text.empty()) features_text = "constant";
  return fmt::format("{} | {} point, {} directional, {} spot", features_text, point_lights, directional_lights,
                     spot_lights);
}

std::string ShaderKey::glsl_defines() const {
  std::string defines;
  for (const ShaderFeatureRow& row : shader_features) {
    if (has(row.feature)) defines += fmt::format("#define {}\n", row.define);
  }
  defines +=
      fmt::format("#define GLINT_POINT_LIGHTS {}\n#define GLINT_DIRECTIONAL_LIGHTS {}\n#define GLINT_SPOT_LIGHTS {}\n",
                  point_lights, directional_lights, spot_lights);
  return defines;
}

std::string shader_source(const ShaderKey& key, bool fragment_stage) {
  std::string source = "#version 330 core\n";
  source += key.glsl_defines();
  source += "#line 1 1\n";  // source string 1: common.glsl, so compile errors name the right line
  source += shaders::common_glsl;
  source += "\n#line 1 4\n";  // source string 4: lighting.glsl
  source += shaders::lighting_glsl;
  source += fragment_stage ? "\n#line 1 3\n" : "\n#line 1 2\n";
  source += fragment_stage ? shaders::phong_frag : shaders::phong_vert;
  return source;
}

std::string resolve_shader_source(int samples, bool fragment_stage, const ShaderKey& passes) {
  std::string source = fmt::format("#version 330 core\n#define GLINT_SAMPLES {}\n", samples);
  for (const ShaderFeatureRow& row : shader_features) {
    if (is_pass_feature(row.feature) && passes.has(row.feature)) source += fmt::format("#define {}\n", row.define);
  }
  source += "#line 1 1\n";
  source += fragment_stage ? shaders::resolve_frag : shaders::resolve_vert;
  return source;
}

std::string clear_shader_source(const ShaderKey& passes, bool fragment_stage) {
  std::string source = "#version 330 core\n";
  for (const ShaderFeatureRow& row : shader_features) {
    if (is_pass_feature(row.feature) && passes.has(row.feature)) source += fmt::format("#define {}\n", row.define);
  }
  source += "#line 1 1\n";
  source += fragment_stage ? shaders::clear_frag : shaders::resolve_vert;
  return source;
}

}  // namespace glint
