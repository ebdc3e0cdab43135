#pragma once
// The textures a material samples, named once: every list of them (a material's sampled textures in the shader key,
// a program's sampler uniforms, a draw's bindings) is a PerTextureSlot indexed by TextureSlot, and a slot's texture
// unit is its index.
#include <array>
#include <cstddef>

#include "renderer/gl/gl_api.h"

namespace glint::gl {

enum class TextureSlot : std::size_t { base, emissive, metallic_roughness, occlusion, normal };
inline constexpr std::size_t texture_slot_count = 5;
inline constexpr std::array<TextureSlot, texture_slot_count> texture_slots = {
    TextureSlot::base, TextureSlot::emissive, TextureSlot::metallic_roughness, TextureSlot::occlusion,
    TextureSlot::normal};

template <typename T>
using PerTextureSlot = std::array<T, texture_slot_count>;

// The sampler uniform of each slot in shaders/phong.frag.
inline constexpr PerTextureSlot<const char*> texture_slot_samplers = {
    "base_texture", "emissive_texture", "metallic_roughness_texture", "occlusion_texture", "normal_texture"};

inline constexpr std::size_t slot_index(TextureSlot slot) {
  return static_cast<std::size_t>(slot);
}
// texture_slots lists the slots in the enum's order, so that a slot's index, its unit and its sampler agree.
static_assert([] {
  for (std::size_t i = 0; i < texture_slot_count; ++i) {
    if (slot_index(texture_slots[i]) != i) return false;
  }
  return true;
}());
inline constexpr GLint texture_unit(TextureSlot slot) {
  return static_cast<GLint>(slot);
}

}  // namespace glint::gl
