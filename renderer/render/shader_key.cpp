#include "renderer/render/shader_key.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "renderer/scene/camera.h"

namespace glint {
namespace {

std::uint8_t count_lights(const Scene& scene, LightType type) {
  const auto count = std::count_if(scene.lights.begin(), scene.lights.end(),
                                   [type](const Light& light) { return light.type == type; });
  return static_cast<std::uint8_t>(std::min<long>(count, max_lights_per_type));
}

bool has_uv_transform(const Material& material) {
  const glm::dmat3 identity(1.0);
  const auto transformed = [&](const std::optional<TextureBinding>& binding) {
    return binding && binding->uv_transform != identity;
  };
  return (material.texture && material.texture_uv_transform != identity) || transformed(material.emissive_texture) ||
         transformed(material.metallic_roughness_texture) || transformed(material.occlusion_texture) ||
         transformed(material.normal_texture);
}

}  // namespace

ShaderKey shader_key(const Scene& scene, const Material& material, const Mesh& mesh, Projection projection,
                     bool flattened) {
  using enum ShaderFeature;
  ShaderKey key;
  const bool is_textured = material.texture.has_value();
  // An emissive texture multiplies the emissive colour, so with a black one it adds nothing either.
  const bool is_emissive = material.emissive != glm::dvec3(0.0);
  const bool is_emissive_textured = is_emissive && material.emissive_texture.has_value();
  key.set(textured, is_textured);
  key.set(specular, material.specular_color != glm::dvec3(0.0));
  key.set(emissive, is_emissive);
  key.set(emissive_textured, is_emissive_textured);
  key.set(orthographic, projection == Projection::orthographic);
  key.set(attenuation, std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& light) {
            return light.type != LightType::directional && light.attenuation > 0.0;
          }));
  key.set(vertex_color, mesh.has_vertex_colors);
  key.set(texture_uv1, is_textured && material.texture_uv_set == 1);
  key.set(emissive_uv1, is_emissive_textured && material.emissive_texture->uv_set == 1);
  // Data textures of the lit path only: points and lines without normals (below) have no specular or ambient.
  const bool lit = mesh.mode == PrimitiveMode::triangles || mesh.has_normals;
  const bool is_pbr_textured = lit && material.metallic_roughness_texture.has_value();
  const bool is_occlusion_textured = lit && material.occlusion_texture.has_value() && material.occlusion_strength > 0.0;
  key.set(metallic_roughness_textured, is_pbr_textured);
  key.set(metallic_roughness_uv1, is_pbr_textured && material.metallic_roughness_texture->uv_set == 1);
  key.set(occlusion_textured, is_occlusion_textured);
  key.set(occlusion_uv1, is_occlusion_textured && material.occlusion_texture->uv_set == 1);
  // A normal texture on triangles with normals: lines and points have no surface frame.
  const bool is_normal_textured =
      material.normal_texture.has_value() && mesh.mode == PrimitiveMode::triangles && mesh.has_normals;
  key.set(normal_textured, is_normal_textured);
  key.set(normal_uv1, is_normal_textured && material.normal_texture->uv_set == 1);
  key.set(normal_tangents, is_normal_textured && !mesh.tangents.empty());
  // The texture's specular colour is black only where roughness is 1: the lobe stays in the program.
  if (is_pbr_textured) key.set(specular);
  key.set(uv_transform,
          (is_textured || is_emissive_textured || is_pbr_textured || is_occlusion_textured || is_normal_textured) &&
              has_uv_transform(material));
  key.set(alpha_mask, material.alpha_mode == AlphaMode::mask);
  key.set(alpha_blend, material.alpha_mode == AlphaMode::blend);
  // Single-sided materials are culled, and points and lines have no back: neither ever shows a back face.
  key.set(flip_back_normals, material.double_sided && (material.flip_back_face_normals || flattened) &&
                                 mesh.mode == PrimitiveMode::triangles);
  if (mesh.mode != PrimitiveMode::triangles && !mesh.has_normals) {
    key.set(unlit);
    key.set(specular, false).set(attenuation, false);  // no light reaches it: leave out every lighting feature
    return key;
  }
  key.point_lights = count_lights(scene, LightType::point);
  key.directional_lights = count_lights(scene, LightType::directional);
  key.spot_lights = count_lights(scene, LightType::spot);
  return key;
}

std::vector<ShaderKey> required_shader_keys(const Scene& scene, Projection projection) {
  std::vector<ShaderKey> keys;
  for (const Instance& instance : scene.instances) {
    const ShaderKey key = shader_key(scene, scene.materials.at(instance.material), scene.meshes.at(instance.mesh),
                                     projection, flattens(instance.world));
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

MaterialTextures sampled_textures(const Material& material, const ShaderKey& key) {
  using gl::TextureSlot;
  MaterialTextures textures;
  if (key.has(ShaderFeature::textured))
    textures[TextureSlot::base] =
        TextureBinding{*material.texture, material.texture_uv_set, material.texture_uv_transform};
  if (key.has(ShaderFeature::emissive_textured)) textures[TextureSlot::emissive] = material.emissive_texture;
  if (key.has(ShaderFeature::metallic_roughness_textured))
    textures[TextureSlot::metallic_roughness] = material.metallic_roughness_texture;
  if (key.has(ShaderFeature::occlusion_textured)) textures[TextureSlot::occlusion] = material.occlusion_texture;
  if (key.has(ShaderFeature::normal_textured)) textures[TextureSlot::normal] = material.normal_texture;
  return textures;
}

std::vector<std::size_t> sampled_textures(const Scene& scene, Projection projection) {
  std::set<std::size_t> sampled;
  for (const Instance& instance : scene.instances) {
    const Material& material = scene.materials.at(instance.material);
    const MaterialTextures textures =
        sampled_textures(material, shader_key(scene, material, scene.meshes.at(instance.mesh), projection));
    for (const auto& binding : textures.slots) {
      if (binding) sampled.insert(binding->texture);
    }
  }
  return {sampled.begin(), sampled.end()};
}

}  // namespace glint
