#pragma once
// Which shader features (gl/shader_features.h) a draw needs, decided from the Scene: only what its material,
// mesh, the lights and the camera use.
#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "renderer/gl/shader_features.h"
#include "renderer/scene/scene.h"

namespace glint {

// The key for drawing `mesh` with `material` under the scene's lights and camera; `flattened`: the instance's
// transform flattens it (scene/camera.h, flattens).
ShaderKey shader_key(const Scene& scene, const Material& material, const Mesh& mesh, Projection projection,
                     bool flattened = false);

// The distinct keys the rendered instances need, in first-use order.
std::vector<ShaderKey> required_shader_keys(const Scene& scene, Projection projection);

// The textures (indices into Scene::textures) a draw of `material` under `key` samples: the base colour texture
// where the key is textured, the emissive one where it is emissive-textured.
struct MaterialTextures {
  std::optional<std::size_t> base, emissive, metallic_roughness, occlusion, normal;
  // Every one of them, for what is done to each alike (their content keys, their footprints).
  std::array<std::optional<std::size_t>, 5> all() const {
    return {base, emissive, metallic_roughness, occlusion, normal};
  }
  bool any() const {
    const auto uses = all();
    return std::any_of(uses.begin(), uses.end(), [](const auto& texture) { return texture.has_value(); });
  }
};
MaterialTextures sampled_textures(const Material& material, const ShaderKey& key);

// The textures (indices into Scene::textures) that the rendered instances sample, ascending: a material's
// texture counts only where its key samples it (a black emissive colour never reads its emissive texture).
std::vector<std::size_t> sampled_textures(const Scene& scene, Projection projection);

}  // namespace glint
