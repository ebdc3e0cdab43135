// libFuzzer target: a stranger's bytes as an embedded glTF image (a data: URI or bufferView image), through the
// decoders glint owns for textures: libpng, libjpeg and libwebp, told apart by the bytes' signature
// (read_texture_rgba8_from_memory). Either glint's own error, or an image whose pixel count matches its size.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const glint::Rgba8Image image = glint::read_texture_rgba8_from_memory(std::span(data, size), "");
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4) {
      std::fprintf(stderr, "fuzz invariant violated: a %dx%d texture of %zu bytes\n", image.width, image.height,
                   image.rgba.size());
      std::abort();
    }
  } catch (const glint::Error&) {
  }
  return 0;
}
