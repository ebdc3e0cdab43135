#include "renderer/shading/texture_decode.h"

#include <algorithm>

#include "renderer/base/errors.h"
#include "renderer/image/crate_texture.h"
#include "renderer/image/image_io.h"
#include "renderer/image/mipmap.h"

namespace glint {
namespace {

Rgba8Image decode_texture(const Scene& scene, const Texture& texture) {
  if (texture.builtin_crate) return make_crate_texture();
  if (!texture.encoded.empty() && !texture.file.empty()) {
    // A file's bytes, read by the loader beneath the scene's folder: decoded as the file would be.
    try {
      return read_texture_rgba8(texture.encoded, texture.file, scene.max_texture_pixels);
    } catch (const InputError& failure) {
      throw InputError(scene.file, texture.source_path + "/file", message_with_file(failure));
    }
  }
  if (!texture.encoded.empty()) {
    try {
      return read_texture_rgba8_from_memory(texture.encoded, texture.mime_type, scene.max_texture_pixels);
    } catch (const InputError& failure) {
      throw InputError(scene.file, texture.source_path, failure.message());
    }
  }
  try {
    return read_texture_rgba8(texture.file, scene.max_texture_pixels);
  } catch (const InputError& failure) {
    throw InputError(scene.file, texture.source_path + "/file", message_with_file(failure));
  }
}

// Image rows are top first, and GL's t = 0 is the first row uploaded. JSON scenes follow the tutorial
// (docs/dev/shading.md, "The tutorial"), UV (0,0) at the picture's bottom-left corner, so their rows go up bottom
// first; glTF's (0,0) is the top-left. In place, after the chain is built: the chain's odd-size rule folds the last row
// into its neighbours, so flipping before building would fold the other end.
void flip_rows(Rgba8Image& image) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 4;
  for (int top = 0, bottom = image.height - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(top)),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(top + 1)),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(bottom)));
  }
}

}  // namespace

std::vector<Rgba8Image> decode_texture_levels(const Scene& scene, const Texture& texture, bool mipmaps) {
  Rgba8Image base = decode_texture(scene, texture);
  std::vector<Rgba8Image> levels;
  if (mipmaps) {
    levels = build_mip_chain(std::move(base), texture.srgb);
  } else {
    levels.push_back(std::move(base));
  }
  if (texture.uv_origin_bottom_left) {
    for (Rgba8Image& level : levels) flip_rows(level);
  }
  return levels;
}

Sampler effective_sampler(const Sampler& sampler, std::optional<TextureFilter> filter) {
  if (!filter) return sampler;
  Sampler chosen = sampler;
  chosen.mag = chosen.min = *filter == TextureFilter::nearest ? Filter::nearest : Filter::linear;
  chosen.mipmaps = *filter == TextureFilter::trilinear || *filter == TextureFilter::anisotropic;
  chosen.mip_filter = Filter::linear;
  chosen.max_anisotropy = *filter == TextureFilter::anisotropic ? 16.0 : 1.0;
  return chosen;
}

}  // namespace glint
