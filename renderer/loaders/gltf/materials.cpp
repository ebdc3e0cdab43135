#include "renderer/loaders/gltf/materials.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <utility>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/container.h"
#include "renderer/loaders/gltf/gltf_scene.h"

namespace glint {

glm::dmat3 texture_transform_matrix(const glm::dvec2& offset, double rotation, const glm::dvec2& scale) {
  // Column-major: the KHR_texture_transform README writes these row by row.
  const glm::dmat3 translation(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
  const double c = std::cos(rotation), s = std::sin(rotation);
  const glm::dmat3 rotate(c, -s, 0, s, c, 0, 0, 0, 1);
  const glm::dmat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
  return translation * rotate * scaling;
}

namespace gltf {
namespace {

using nlohmann::json;

glm::dvec3 rgb(const std::vector<double>& v, glm::dvec3 fallback) {
  return v.size() >= 3 ? glm::dvec3(v[0], v[1], v[2]) : fallback;
}

Wrap wrap_mode(int gl) {
  switch (gl) {
    case 33071:
      return Wrap::clamp_to_edge;
    case 33648:
      return Wrap::mirrored_repeat;
    default:
      return Wrap::repeat;
  }
}

Sampler sampler_from(const tinygltf::Sampler& s) {
  Sampler sampler;
  sampler.wrap_s = wrap_mode(s.wrapS);
  sampler.wrap_t = wrap_mode(s.wrapT);
  sampler.mag = s.magFilter == 9728 ? Filter::nearest : Filter::linear;
  switch (s.minFilter) {
    case 9728:
      sampler.min = Filter::nearest;
      sampler.mipmaps = false;
      break;
    case 9729:
      sampler.min = Filter::linear;
      sampler.mipmaps = false;
      break;
    case 9984:
      sampler.min = Filter::nearest;
      sampler.mip_filter = Filter::nearest;
      break;
    case 9985:
      sampler.min = Filter::linear;
      sampler.mip_filter = Filter::nearest;
      break;
    case 9986:
      sampler.min = Filter::nearest;
      sampler.mip_filter = Filter::linear;
      break;
    default:
      break;  // 9987 or undefined: trilinear
  }
  return sampler;
}

}  // namespace

std::size_t MaterialBuilder::material_for(int index, const Mesh& mesh, const std::string& primitive_path) {
  const auto key = std::make_tuple(index, mesh.has_uv, mesh.has_uv1);
  if (auto found = materials_.find(key); found != materials_.end()) return found->second;
  Material material;
  if (index < 0) {
    material.name = "default";
    material.source_path = primitive_path;
    material.shininess = shininess_from_roughness(1.0);
    material.specular_color = specular_from_pbr(glm::dvec3(1.0), 1.0, 1.0);
    material.double_sided = false;
    material.flip_back_face_normals = true;
  } else {
    material = convert_material(static_cast<std::size_t>(index), mesh, primitive_path);
  }
  const std::size_t result = scene_.materials.size();
  scene_.materials.push_back(std::move(material));
  materials_.emplace(key, result);
  return result;
}

MaterialBuilder::TextureUse MaterialBuilder::texture_use(int index, int tex_coord, const json& info_json,
                                                         const Mesh& mesh, bool srgb) {
  TextureUse use;
  // A texture without an image samples as white: the factor alone.
  if (index < 0 || model_.textures[static_cast<std::size_t>(index)].source < 0) return use;
  TextureBinding binding;
  binding.uv_set = tex_coord;
  if (info_json.contains("extensions") && info_json["extensions"].contains("KHR_texture_transform")) {
    const json& t = info_json["extensions"]["KHR_texture_transform"];
    const glm::dvec2 offset =
        t.contains("offset") ? glm::dvec2(t["offset"][0].get<double>(), t["offset"][1].get<double>()) : glm::dvec2(0.0);
    const glm::dvec2 scale =
        t.contains("scale") ? glm::dvec2(t["scale"][0].get<double>(), t["scale"][1].get<double>()) : glm::dvec2(1.0);
    binding.uv_transform = texture_transform_matrix(offset, t.value("rotation", 0.0), scale);
    if (t.contains("texCoord")) binding.uv_set = t["texCoord"].get<int>();
  }
  const bool available = (binding.uv_set == 0 && mesh.has_uv) || (binding.uv_set == 1 && mesh.has_uv1);
  if (!available) {
    use.missing_uv = true;
    return use;
  }
  binding.texture = texture_for(static_cast<std::size_t>(index), srgb);
  use.binding = binding;
  return use;
}

std::size_t MaterialBuilder::texture_for(std::size_t index, bool srgb) {
  if (auto found = textures_.find({index, srgb}); found != textures_.end()) return found->second;
  const tinygltf::Texture& source = model_.textures[index];
  Texture texture;
  texture.name = source.name;
  texture.source_path = fmt::format("/textures/{}", index);
  texture.uv_origin_bottom_left = false;
  texture.srgb = srgb;
  if (source.sampler >= 0) texture.sampler = sampler_from(model_.samplers[static_cast<std::size_t>(source.sampler)]);
  {
    const auto image_index = static_cast<std::size_t>(source.source);
    const tinygltf::Image& image = model_.images[image_index];
    texture.source_path = fmt::format("/images/{}", image_index);
    if (!image.image.empty()) {
      texture.encoded = image.image;
      texture.mime_type = image.mimeType;
    } else {
      texture.file = resolve_gltf_uri(image.uri, base_dir_, allow_external_, scene_.file,
                                      fmt::format("/images/{}/uri", image_index), files_);
      // Read once, beneath the glTF file's folder (ConfinedFiles): the renderer decodes these bytes, never the file
      // by its name again. The loader identified the image already, so it is not empty.
      texture.encoded = files_.read(texture.file, texture.file.string());
    }
    used_images_.insert(image_index);
  }
  const std::size_t result = scene_.textures.size();
  scene_.textures.push_back(std::move(texture));
  textures_.emplace(std::pair{index, srgb}, result);
  return result;
}

Material MaterialBuilder::convert_material(std::size_t index, const Mesh& mesh, const std::string& primitive_path) {
  const tinygltf::Material& source = model_.materials[index];
  const json& source_json = doc_["materials"][index];
  const std::string path = fmt::format("/materials/{}", index);
  Material material;
  material.name = source.name;
  material.source_path = path;
  const auto& pbr = source.pbrMetallicRoughness;
  const glm::dvec4 base(pbr.baseColorFactor.size() == 4 ? glm::make_vec4(pbr.baseColorFactor.data()) : glm::dvec4(1.0));
  material.color = glm::dvec3(base);
  material.alpha = base.w;
  const json empty = json::object();
  const json& pbr_json = source_json.contains("pbrMetallicRoughness") ? source_json["pbrMetallicRoughness"] : empty;
  const TextureUse base_texture =
      texture_use(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                  pbr_json.contains("baseColorTexture") ? pbr_json["baseColorTexture"] : empty, mesh, true);
  if (base_texture.binding) {
    material.texture = base_texture.binding->texture;
    material.texture_uv_set = base_texture.binding->uv_set;
    material.texture_uv_transform = base_texture.binding->uv_transform;
  } else if (base_texture.missing_uv) {
    scene_.warnings.push_back(
        fmt::format("{}: {}: material {} has a baseColorTexture but the primitive has no "
                    "TEXCOORD_{}; the base colour factor alone is used",
                    scene_.file, primitive_path, index, pbr.baseColorTexture.texCoord));
  }
  material.shininess = shininess_from_roughness(pbr.roughnessFactor);
  material.specular_color = specular_from_pbr(material.color, pbr.metallicFactor, pbr.roughnessFactor);
  material.metallic_factor = pbr.metallicFactor;
  material.roughness_factor = pbr.roughnessFactor;
  const auto data_texture = [&](int texture, int tex_coord, const json& holder, const char* key) {
    const TextureUse use = texture_use(texture, tex_coord, holder.contains(key) ? holder[key] : empty, mesh, false);
    if (use.missing_uv) {
      scene_.warnings.push_back(fmt::format("{}: {}: material {} has a {} but the primitive has no TEXCOORD_{}; {}",
                                            scene_.file, primitive_path, index, key, tex_coord,
                                            std::string_view(key) == "occlusionTexture" ? "no occlusion is applied"
                                            : std::string_view(key) == "normalTexture"
                                                ? "the vertex normals are used"
                                                : "the metallic and roughness factors alone are used"));
    }
    return use.binding;
  };
  material.metallic_roughness_texture = data_texture(
      pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, pbr_json, "metallicRoughnessTexture");
  material.occlusion_texture =
      data_texture(source.occlusionTexture.index, source.occlusionTexture.texCoord, source_json, "occlusionTexture");
  material.occlusion_strength = source.occlusionTexture.strength;
  material.normal_texture =
      data_texture(source.normalTexture.index, source.normalTexture.texCoord, source_json, "normalTexture");
  material.normal_scale = source.normalTexture.scale;
  double strength = 1.0;
  if (source_json.contains("extensions") && source_json["extensions"].contains("KHR_materials_emissive_strength")) {
    strength = source_json["extensions"]["KHR_materials_emissive_strength"].value("emissiveStrength", 1.0);
  }
  material.emissive = rgb(source.emissiveFactor, glm::dvec3(0.0)) * strength;
  const TextureUse emissive_texture =
      texture_use(source.emissiveTexture.index, source.emissiveTexture.texCoord,
                  source_json.contains("emissiveTexture") ? source_json["emissiveTexture"] : empty, mesh, true);
  if (emissive_texture.binding && material.emissive != glm::dvec3(0.0))
    material.emissive_texture = emissive_texture.binding;
  material.alpha_mode = source.alphaMode == "MASK"    ? AlphaMode::mask
                        : source.alphaMode == "BLEND" ? AlphaMode::blend
                                                      : AlphaMode::opaque;
  material.alpha_cutoff = source.alphaCutoff;
  material.double_sided = source.doubleSided;
  material.flip_back_face_normals = true;
  apply_phong_override(source_json, path, material);
  return material;
}

// extras.glint.phong = {shininess, specular_color, ambient_coefficient}: a material tuned for glint.
void MaterialBuilder::apply_phong_override(const json& source, const std::string& path, Material& material) const {
  const json* extras = source.contains("extras") ? &source["extras"] : nullptr;
  if (!extras || !extras->is_object() || !extras->contains("glint")) return;
  const json& glint = (*extras)["glint"];
  const std::string at = path + "/extras/glint";
  if (!glint.is_object() || !glint.contains("phong")) return;
  const json& phong = glint["phong"];
  const std::string phong_at = at + "/phong";
  if (!phong.is_object()) throw InputError(scene_.file, phong_at, "must be an object");
  for (const auto& [key, value] : phong.items()) {
    const std::string key_at = fmt::format("{}/{}", phong_at, key);
    // Phong values of the material's own replace what its metallic-roughness texture would map to, per pixel too.
    if (key == "shininess" || key == "specular_color") material.metallic_roughness_texture.reset();
    if (key == "shininess" || key == "ambient_coefficient") {
      if (!value.is_number()) throw InputError(scene_.file, key_at, "must be a number");
      (key == "shininess" ? material.shininess : material.ambient_coefficient.emplace()) = value.get<double>();
    } else if (key == "specular_color") {
      if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() ||
          !value[2].is_number()) {
        throw InputError(scene_.file, key_at, "must be an array of 3 numbers (linear RGB)");
      }
      material.specular_color = glm::dvec3(value[0].get<double>(), value[1].get<double>(), value[2].get<double>());
    } else {
      throw InputError(scene_.file, key_at,
                       fmt::format("unknown key {} (expected shininess, specular_color, ambient_coefficient)",
                                   quoted_for_message(key)));
    }
  }
}

}  // namespace gltf
}  // namespace glint
