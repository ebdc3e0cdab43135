#pragma once
// The GL's own mipmap generation beside uploading a chain built on the CPU, for bench/mipmap_benchmark.cpp: the
// renderer builds its chains on the CPU (image/mipmap.h, docs/dev/architecture.md, "Textures decoded ahead"), and this
// keeps the measurement behind that choice reproducible. Each call makes one GL_SRGB8_ALPHA8 texture in the
// current context and finishes the GL's work before it returns, so that a caller's clock sees all of it.
#include <span>
#include <vector>

#include "renderer/gl/context.h"

namespace glint::gl {

struct MipLevelView {
  int width = 0, height = 0;
  const unsigned char* rgba = nullptr;  // width * height * 4 bytes, sRGB-encoded colour, straight alpha
};

// Uploads `base` as level 0, calls glGenerateMipmap and returns level 1 as the GL made it (for comparing the two
// chains' pixels). Throws BackendError when the context lacks glGenerateMipmap or glGetTexImage.
std::vector<unsigned char> generate_mipmaps(Context& context, MipLevelView base);

// Uploads every level of a chain made elsewhere.
void upload_mip_levels(Context& context, std::span<const MipLevelView> levels);

}  // namespace glint::gl
