#pragma once
// PNG through libpng (png_codec.cpp): the hot path of 8- and 16-bit output.
#include <filesystem>
#include <map>
#include <span>
#include <string>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"

namespace glint::image_io_detail {

// Writers get a validated, finite image; readers throw InputError and fill `info` when it is given.
void write_png(const Image& image, const std::filesystem::path& file, const EncodeOptions& options);
// The same with the image data deflated in `segments` pieces on parallel threads (docs/architecture.md,
// "Encoding"); 0, what write_png uses, is one per hardware thread, at most 8, each of at least 64 rows. Any count
// gives the same pixels and the same filtered rows.
void write_png(const Image& image, const std::filesystem::path& file, const EncodeOptions& options, int segments);
Image read_png(const std::filesystem::path& file, ImageFileInfo* info);
std::map<std::string, std::string> read_png_metadata(const std::filesystem::path& file);
// A texture: the file's 8-bit codes as RGBA (gray spread, palettes and tRNS expanded, 16-bit rounded to 8), the
// same pixels OpenImageIO gives, without loading it (docs/architecture.md, "image"). `name` is what errors call it.
Rgba8Image read_png_texture(std::span<const unsigned char> bytes, const std::string& name,
                            long long max_pixels = max_texture_pixels);
}  // namespace glint::image_io_detail
