#pragma once
// "Model only what the scene requires": each material/light combination gets a program compiled with just
// the features it uses. The key is a small POD, hashed by its packed value and never by strings.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/scene.h"

namespace glint {

struct ShaderKey {
  bool textured = false;
  bool specular = false;     // a non-black specular colour
  bool attenuation = false;  // some point or spot light has k > 0
  bool emissive = false;
  bool orthographic = false;  // constant view direction
  std::uint8_t point_lights = 0;
  std::uint8_t directional_lights = 0;
  std::uint8_t spot_lights = 0;

  std::uint32_t packed() const;
  bool operator==(const ShaderKey&) const = default;
  std::string describe() const;      // "textured specular attenuation | 1 point"
  std::string glsl_defines() const;  // "#define GLINT_TEXTURED\n..."
};

constexpr int max_lights_per_type = 64;  // 3 x 64 lights x 64 bytes fits the 16 KiB minimum block size

// The key of one instance's material under the scene's lights and camera.
ShaderKey shader_key(const Scene& scene, const Material& material, Projection projection);

// The distinct keys the rendered instances need, in first-use order.
std::vector<ShaderKey> required_shader_keys(const Scene& scene, Projection projection);

// The full source of one stage: "#version 330 core", the defines, common.glsl, then the stage's file.
std::string shader_source(const ShaderKey& key, bool fragment_stage);

}  // namespace glint
