#pragma once
// Texture lookups in double, as OpenGL 4.6 specifies them (§8.14, "Texture Minification"; §8.15, "Texture
// Magnification"): the level of detail from the lookup's screen-space derivatives, the sampler's minification and
// magnification filters, wrap modes, and sRGB texels decoded by the exact curve before filtering
// (docs/dev/reference.md, "Textures").
#include <glm/glm.hpp>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/scene/scene.h"

namespace glint::reference {

class TextureSampler {
 public:
  // `levels` as decode_texture_levels gives them (shading/texture_decode.h): level 0 first, rows in GL's t order.
  // `srgb` false: a data texture, whose codes are the values (code / 255).
  TextureSampler(std::vector<Rgba8Image> levels, const Sampler& sampler, double lod_bias, bool srgb = true);

  // Linear RGBA (colour decoded from sRGB, alpha as stored) at `uv`, whose derivatives along the two screen axes
  // of one sample's footprint are `duv_dx` and `duv_dy`.
  glm::dvec4 sample(const glm::dvec2& uv, const glm::dvec2& duv_dx, const glm::dvec2& duv_dy) const;

  // The level of detail lambda of GL's §8.14.1 (bias included) for these derivatives.
  double level_of_detail(const glm::dvec2& duv_dx, const glm::dvec2& duv_dy) const;

 private:
  glm::dvec4 texel(const Rgba8Image& level, int i, int j) const;
  glm::dvec4 filtered(std::size_t level, Filter filter, const glm::dvec2& uv) const;

  std::vector<Rgba8Image> levels_;
  Sampler sampler_;
  double lod_bias_ = 0.0;
  bool srgb_ = true;
};

// GL's wrap of an integer texel coordinate into [0, size) (§8.14.2, table 8.20).
int wrap_texel(int i, int size, Wrap wrap);

}  // namespace glint::reference
