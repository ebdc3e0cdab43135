#include "renderer/image/webp_codec.h"

#include <fmt/format.h>
#include <webp/decode.h>

#include <cstddef>
#include <limits>

#include "renderer/base/errors.h"

namespace glint::image_io_detail {
namespace {

const char* status_text(VP8StatusCode status) {
  switch (status) {
    case VP8_STATUS_OUT_OF_MEMORY:
      return "out of memory";
    case VP8_STATUS_INVALID_PARAM:
      return "invalid parameter";
    case VP8_STATUS_BITSTREAM_ERROR:
      return "corrupt bitstream";
    case VP8_STATUS_UNSUPPORTED_FEATURE:
      return "unsupported feature (an animated WebP is not a texture)";
    case VP8_STATUS_NOT_ENOUGH_DATA:
      return "truncated data";
    default:
      return "decoding failed";
  }
}

}  // namespace

Rgba8Image read_webp_texture(std::span<const unsigned char> bytes, const std::string& name, long long max_pixels) {
  const auto fail = [&name](const char* why) {
    throw InputError(name, "", fmt::format("cannot decode image: cannot read WebP: {}", why));
  };
  WebPBitstreamFeatures features;
  const VP8StatusCode status = WebPGetFeatures(bytes.data(), bytes.size(), &features);
  if (status != VP8_STATUS_OK) fail(status_text(status));
  if (features.has_animation) fail(status_text(VP8_STATUS_UNSUPPORTED_FEATURE));
  if (exceeds_pixel_budget(features.width, features.height, max_pixels)) {
    fail(more_pixels_than_budget(features.width, features.height, max_pixels).c_str());
  }
  Rgba8Image texture;
  texture.width = features.width;
  texture.height = features.height;
  const std::size_t stride = static_cast<std::size_t>(features.width) * 4;
  if (stride > static_cast<std::size_t>(std::numeric_limits<int>::max())) fail("image too wide");
  texture.rgba.resize(stride * static_cast<std::size_t>(features.height));
  // Decoded straight into the texture's storage: no second copy of the pixels.
  if (WebPDecodeRGBAInto(bytes.data(), bytes.size(), texture.rgba.data(), texture.rgba.size(),
                         static_cast<int>(stride)) == nullptr) {
    fail(status_text(VP8_STATUS_BITSTREAM_ERROR));
  }
  return texture;
}

}  // namespace glint::image_io_detail
