#pragma once
// The single internal image type (docs/dev/architecture.md, "image"): linear float RGBA, top row first. Every frame the
// renderer reads back becomes one; every encoder takes one.
#include <cstddef>
#include <string>
#include <vector>

#include "renderer/base/settings.h"

namespace glint {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // width * height * 4 floats, row-major, top row first

  Image() = default;
  Image(int w, int h)
      : width(w), height(h), rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0.0f) {}

  float* pixel(int x, int y) {
    return rgba.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
  const float* pixel(int x, int y) const {
    return rgba.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
  bool empty() const { return width == 0 || height == 0; }
};

// An Image's pixels looked at through its buffer, not the Image object: a vector keeps its buffer when the Image is
// moved, so an encoder working on rows while the frame is drawn (docs/dev/architecture.md, "Encoding while drawing")
// can hold one across the move that returns the frame.
struct ImageView {
  int width = 0;
  int height = 0;
  const float* rgba = nullptr;

  ImageView() = default;
  ImageView(const Image& image)  // NOLINT(google-explicit-constructor): every encoder takes an Image as a view
      : width(image.width), height(image.height), rgba(image.rgba.data()) {}

  const float* pixel(int x, int y) const {
    return rgba + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
};

// The most pixels glint decodes from one image file. A header declaring more is refused before anything is
// allocated, so that a small hostile file cannot make glint allocate gigabytes (docs/robustness.md, "Bad and hostile
// files"). Textures (8-bit RGBA, PNG, JPEG, WebP): by default 8192 x 8192, 256 MiB decoded, and --max-texture-pixels
// otherwise; llvmpipe's largest texture is 16384 x 16384, but one that size costs over 1 GiB to decode and mip-map.
// Images read as linear float (glint compare's PNG and EXR
// readers, 16 bytes a pixel): 2^25, 512 MiB, which holds an 8K UHD frame (7680 x 4320).
inline constexpr long long max_texture_pixels = default_max_texture_pixels;
inline constexpr long long max_float_image_pixels = 1LL << 25;

// Whether a header's width x height (each at least 1) is beyond a budget, without overflow for any int sizes.
inline bool exceeds_pixel_budget(long long width, long long height, long long max_pixels) {
  return width > max_pixels || height > max_pixels || width * height > max_pixels;
}
// Every decoder's words for such a header: "9000 x 9000 is more than the 67108864 pixels glint decodes".
inline std::string more_pixels_than_budget(long long width, long long height, long long max_pixels) {
  return std::to_string(width) + " x " + std::to_string(height) + " is more than the " + std::to_string(max_pixels) +
         " pixels glint decodes";
}

// 8-bit RGBA pixels as stored in a file (sRGB-encoded colour, straight alpha), top row first: what the
// renderer uploads as an SRGB8_ALPHA8 texture so the GPU does the decoding.
struct Rgba8Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgba;
};

}  // namespace glint
