#include "renderer/render/prepared_scene.h"

#include <fmt/format.h>

#include <set>
#include <span>

#include "renderer/base/content_hash.h"
#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"
#include "renderer/render/shader_key.h"
#include "renderer/scene/camera.h"

namespace glint {
namespace {

std::uint64_t mesh_key(const Mesh& mesh) {
  ContentHash hash;
  hash.add_values(std::span<const Vertex>(mesh.vertices));
  hash.add("|tangents|");
  hash.add_values(std::span<const glm::vec4>(mesh.tangents));
  hash.add("|indices|");
  hash.add_values(std::span<const std::uint32_t>(mesh.indices));
  hash.add(fmt::format("|mode {}", static_cast<int>(mesh.mode)));
  return hash.value();
}

// A hash of the image's bytes (so a file and an embedded copy of it share one upload) and of the row order it
// is uploaded in.
std::uint64_t texture_key(const Scene& scene, const Texture& texture) {
  ContentHash hash;
  hash.add(texture.uv_origin_bottom_left ? "rows bottom-up|" : "rows top-down|");
  hash.add(texture.srgb ? "srgb|" : "data|");
  // A texture uploaded under one job's --max-texture-pixels is not reused by a later job with a smaller one.
  hash.add(fmt::format("at most {} pixels|", scene.max_texture_pixels));
  if (texture.builtin_crate) {
    hash.add("builtin:crate");
    return hash.value();
  }
  hash.add("bytes:");
  if (!texture.encoded.empty()) {
    hash.add_values(std::span<const unsigned char>(texture.encoded));
    return hash.value();
  }
  try {
    hash.add(read_image_file_bytes(texture.file));
  } catch (const InputError& failure) {
    throw InputError(scene.file, texture.source_path + "/file", message_with_file(failure));
  }
  return hash.value();
}

}  // namespace

PreparedScene prepare_scene(const Scene& scene) {
  PreparedScene prepared;
  prepared.scene = &scene;
  prepared.mesh_keys.assign(scene.meshes.size(), 0);
  prepared.texture_keys.assign(scene.textures.size(), 0);
  std::set<std::size_t> sampled;
  for (const Instance& instance : scene.instances) {
    std::uint64_t& key = prepared.mesh_keys.at(instance.mesh);
    if (key == 0) key = mesh_key(scene.meshes[instance.mesh]);
    const Material& material = scene.materials.at(instance.material);
    const ShaderKey& shader = prepared.shader_keys.emplace_back(
        shader_key(scene, material, scene.meshes[instance.mesh], scene.camera.projection, flattens(instance.world)));
    const MaterialTextures textures = sampled_textures(material, shader);
    for (const auto& binding : textures.slots) {
      if (binding) sampled.insert(binding->texture);
    }
  }
  // In index order, so that of several unreadable files the first is the one named.
  for (std::size_t texture : sampled) prepared.texture_keys.at(texture) = texture_key(scene, scene.textures[texture]);
  return prepared;
}

}  // namespace glint
