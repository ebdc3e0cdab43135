#pragma once
// WebP textures (glTF's EXT_texture_webp) through libwebp (webp_codec.cpp), the library OpenImageIO itself reads
// WebP with: a textured render does not pay OpenImageIO's load for them either (docs/dev/architecture.md, "image").
#include <span>
#include <string>

#include "renderer/image/image.h"

namespace glint::image_io_detail {

// The decoded RGBA, straight alpha as WebP stores it (255 where the image has no alpha), top row first;
// InputError naming `name` for data libwebp cannot decode.
Rgba8Image read_webp_texture(std::span<const unsigned char> bytes, const std::string& name,
                             long long max_pixels = max_texture_pixels);

}  // namespace glint::image_io_detail
