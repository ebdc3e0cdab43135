#pragma once
// JPEG textures through libjpeg(-turbo) (jpeg_codec.cpp), the library OpenImageIO itself decodes JPEG with: the
// same pixels without loading OpenImageIO (docs/dev/architecture.md, "image"). Writing JPEG stays with OpenImageIO.
#include <span>
#include <string>

#include "renderer/image/image.h"

namespace glint::image_io_detail {

// The decoded RGB (gray spread to RGB, CMYK refused: OpenImageIO reads those) with alpha 255; InputError naming
// `name` for data libjpeg cannot decode.
Rgba8Image read_jpeg_texture(std::span<const unsigned char> bytes, const std::string& name,
                             long long max_pixels = max_texture_pixels);

}  // namespace glint::image_io_detail
