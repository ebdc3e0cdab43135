// libFuzzer target: a stranger's bytes as an image file for glint compare (read_image: PNG through libpng, EXR
// through OpenEXR, told by the first bytes). Inputs with neither signature are passed over: every other format goes
// to OpenImageIO's module, which is not glint's code. Either glint's own error, or a linear image whose size matches
// its samples.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static constexpr std::array<unsigned char, 8> png{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  static constexpr std::array<unsigned char, 4> exr{0x76, 0x2F, 0x31, 0x01};
  const auto starts_with = [&](const auto& signature) {
    return size >= signature.size() && std::equal(signature.begin(), signature.end(), data);
  };
  if (!starts_with(png) && !starts_with(exr)) return 0;
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("glint-fuzz-image-" + std::to_string(getpid()));
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const glint::Image image = glint::read_image(file);
    if (image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4) {
      std::fprintf(stderr, "fuzz invariant violated: a %dx%d image of %zu samples\n", image.width, image.height,
                   image.rgba.size());
      std::abort();
    }
  } catch (const glint::Error&) {
  }
  return 0;
}
