#pragma once
// Image I/O, the only place glint reads or writes image files. PNG and EXR are written through libpng
// and OpenEXR directly (the hot path); textures and other formats go through OpenImageIO, whose headers
// no other module includes (SPEC 4: Debian's libOpenImageIO costs ~200 ms and 128 MiB to load, so a later
// change loads it on demand behind this same interface).
#include <filesystem>
#include <map>
#include <string>

#include "image.h"
#include "settings.h"

namespace glint {

enum class ImageFormat { png, exr, other };  // other: written by OpenImageIO (.tif, .jpg, ...)

// The format an output path asks for, by extension (case-insensitive); UsageError for one glint cannot write.
ImageFormat output_format(const std::filesystem::path& path);

struct EncodeOptions {
  Transfer transfer = Transfer::srgb;  // PNG/JPEG/TIFF 8/16-bit: the encoding curve; EXR is always linear
  double gamma = 2.2;
  int bit_depth = 8;                   // PNG: 8 or 16
  ExrType exr_type = ExrType::half;
  bool write_alpha = false;            // add an alpha channel (transparent background)
  std::map<std::string, std::string> metadata;  // software, scene, settings, GL renderer
};

// Writes `image` to `file` (the exact path; atomicity is AtomicOutputs' job). Throws OutputError, naming
// the file, when it cannot be written.
void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options);

// Reads any image into linear float RGBA: PNG/JPEG colour is decoded from sRGB (16-bit PNG too), EXR is
// taken as linear; a missing alpha channel reads as 1. Throws InputError naming the file.
Image read_image(const std::filesystem::path& file);

// Reads a texture file (PNG, JPEG, anything OpenImageIO reads) as 8-bit sRGB-encoded RGBA with straight
// alpha, top row first. Throws InputError naming the file.
Rgba8Image read_texture_rgba8(const std::filesystem::path& file);

}  // namespace glint
