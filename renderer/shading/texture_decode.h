#pragma once
// A texture's pixels as both engines sample them: decoded, its mip chain built when a sampler needs one, each
// level's rows in upload order (GL's t = 0 first). The GL engine uploads them (render/texture_levels.h decodes them
// ahead); the reference engine filters them in double (reference/texture_sampler.h).
#include <optional>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/image/image.h"
#include "renderer/scene/scene.h"

namespace glint {

// Level 0 first; with `mipmaps` down to 1x1 (image/mipmap.h), else level 0 alone. Rows are top-down as decoded, or
// bottom-up for a texture whose UV origin is its bottom-left corner (a JSON scene's). Throws InputError naming the
// scene file and the texture's path.
std::vector<Rgba8Image> decode_texture_levels(const Scene& scene, const Texture& texture, bool mipmaps);

// `sampler` with --texture-filter applied: its wrap modes kept, its filters replaced (nearest and bilinear without
// mipmaps; trilinear; anisotropic is trilinear with max_anisotropy 16). Unset: the sampler as it is.
Sampler effective_sampler(const Sampler& sampler, std::optional<TextureFilter> filter);

}  // namespace glint
