#pragma once
// Which shader features (gl/shader_features.h) a draw needs, decided from the Scene: only what its material,
// mesh, the lights and the camera use.
#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "renderer/gl/shader_features.h"
#include "renderer/gl/texture_slots.h"
#include "renderer/scene/scene.h"

namespace glint {

// The key for drawing `mesh` with `material` under the scene's lights and camera; `flattened`: the instance's
// transform flattens it (scene/camera.h, flattens).
ShaderKey shader_key(const Scene& scene, const Material& material, const Mesh& mesh, Projection projection,
                     bool flattened = false);

// The distinct keys the rendered instances need, in first-use order.
std::vector<ShaderKey> required_shader_keys(const Scene& scene, Projection projection);

// The textures a draw of `material` under `key` samples, by slot (gl/texture_slots.h), each with the UV set and
// transform it is sampled through: only those the key samples (a black emissive colour never reads its emissive
// texture), the base colour texture as a binding of the material's own UV set and transform.
struct MaterialTextures {
  gl::PerTextureSlot<std::optional<TextureBinding>> slots;
  const std::optional<TextureBinding>& operator[](gl::TextureSlot slot) const { return slots[gl::slot_index(slot)]; }
  std::optional<TextureBinding>& operator[](gl::TextureSlot slot) { return slots[gl::slot_index(slot)]; }
  bool any() const {
    return std::any_of(slots.begin(), slots.end(), [](const auto& texture) { return texture.has_value(); });
  }
};
MaterialTextures sampled_textures(const Material& material, const ShaderKey& key);

// The textures (indices into Scene::textures) that the rendered instances sample, ascending: a material's
// texture counts only where its key samples it (a black emissive colour never reads its emissive texture).
std::vector<std::size_t> sampled_textures(const Scene& scene, Projection projection);

}  // namespace glint
