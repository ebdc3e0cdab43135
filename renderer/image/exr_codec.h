#pragma once
// OpenEXR through the OpenEXR library (exr_codec.cpp): linear half or float output.
#include <filesystem>
#include <map>
#include <span>
#include <string>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"
#include "renderer/image/pass_layers.h"

namespace glint::image_io_detail {

// Writers get a validated, finite image; readers throw InputError and fill `info` when it is given.
void write_exr(const Image& image, const std::filesystem::path& file, const EncodeOptions& options);
// One file of the colour (none: nullptr), as write_exr writes it, and every layer of `passes`, float32 or UINT.
void write_exr_layers(const Image* color, const FramePasses& passes, const std::filesystem::path& file,
                      const EncodeOptions& options);
Image read_exr(const std::filesystem::path& file, ImageFileInfo* info);

// OpenEXRCore's strict header check and glint's bounds on the window and chunks (exr_codec.cpp): an InputError for a
// file OpenEXR's C++ reader (glint's, or OpenImageIO's for an EXR texture) should never be given.
void check_exr_header(const std::filesystem::path& file);
// The same on a file's bytes, read already; `named_as` names them in messages.
void check_exr_header(std::span<const unsigned char> bytes, const std::filesystem::path& named_as);
std::map<std::string, std::string> read_exr_metadata(const std::filesystem::path& file);
// `values` as the bits of halves into `halves` (as many), each clamped to +-65504 first (docs/dev/numerics.md, "Half
// floats") and rounded to nearest even, as Imath::half rounds; eight at a time with the CPU's F16C conversion where
// it has one. Finite values only: write_image refuses the others before.
void to_halves(std::span<const float> values, std::span<std::uint16_t> halves);
}  // namespace glint::image_io_detail
