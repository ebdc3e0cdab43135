#pragma once
// glTF materials -> Scene materials: metallic-roughness to Phong (the mapping is declared in gltf_scene.h), the
// base colour, metallic-roughness and occlusion textures with their samplers and KHR_texture_transform, emissive and
// its strength (KHR_materials_emissive_strength), alpha mode and cutoff, double-sidedness, and the extras.glint.phong
// override. Only the textures of built materials are made; their images are decoded later, by the renderer.
// Private to the glTF loader.
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <tuple>

#include "renderer/base/file_source.h"
#include "renderer/loaders/gltf/loaded_gltf.h"
#include "renderer/scene/scene.h"

namespace glint::gltf {

// Builds materials and textures into `scene` (their warnings too).
class MaterialBuilder {
 public:
  MaterialBuilder(const tinygltf::Model& model, const nlohmann::json& doc, Scene& scene,
                  const std::filesystem::path& base_dir, bool allow_external, const FileSource& files)
      : model_(model), doc_(doc), scene_(scene), base_dir_(base_dir), allow_external_(allow_external), files_(files) {}

  // The Scene material of glTF material `index` (-1: glTF's default material) as used on `mesh`, made once
  // per material and texture coordinate sets the mesh has.
  std::size_t material_for(int index, const Mesh& mesh, const std::string& primitive_path);

  // How many of the file's images the built materials use (the renderer decodes those, and only those).
  std::size_t images_decoded_later() const { return used_images_.size(); }

 private:
  struct TextureUse {
    std::optional<TextureBinding> binding;
    bool missing_uv = false;
  };

  // A texture info's binding: glTF texture `index` read through TEXCOORD_`tex_coord`, as colour (`srgb`) or data.
  TextureUse texture_use(int index, int tex_coord, const nlohmann::json& info_json, const Mesh& mesh, bool srgb);
  std::size_t texture_for(std::size_t index, bool srgb);
  Material convert_material(std::size_t index, const Mesh& mesh, const std::string& primitive_path);
  void apply_phong_override(const nlohmann::json& source, const std::string& path, Material& material) const;

  const tinygltf::Model& model_;
  const nlohmann::json& doc_;
  Scene& scene_;
  std::filesystem::path base_dir_;
  bool allow_external_;
  const FileSource& files_;
  std::map<std::tuple<int, bool, bool>, std::size_t> materials_;
  std::map<std::pair<std::size_t, bool>, std::size_t> textures_;  // (glTF texture, srgb) -> Scene texture
  std::set<std::size_t> used_images_;
};

}  // namespace glint::gltf
