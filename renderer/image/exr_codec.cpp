// EXR through OpenEXR directly (docs/architecture.md, "image"): linear values as rendered, half or float,
// ZIP-compressed. OpenEXR reports every failure as an exception (Iex::BaseExc, a std::exception); each entry point
// turns it into glint's OutputError or InputError naming the file.
#include "renderer/image/exr_codec.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <fstream>
#include <string>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/quantize.h"

namespace glint::image_io_detail {
namespace {
namespace fs = std::filesystem;

constexpr float half_max = 65504.0f;
// zlib level 1 rather than OpenEXR's default 4: on an 800x600 half frame 20 ms against 27 ms, for a file 12 %
// larger (the same trade as for PNG).
constexpr int exr_zip_level = 1;
constexpr const char* channel_name[4] = {"R", "G", "B", "A"};

// Glint's policy for values beyond the half range (docs/numerics.md, "Half floats"): clamp to +-65504. OpenEXR's own
// conversion would make anything from 65520 up +Inf, which a later tone map or comparison cannot recover from.
Imath::half to_half(float value) {
  return Imath::half(std::clamp(value, -half_max, half_max));
}

// Every attribute of the file's header(s) fits in the file. OpenEXR 3.1 allocates and clears what an attribute's
// size field declares before it reads the value (the image-file fuzzer's first timeout: a small file declaring an
// attribute of hundreds of megabytes). A header this walk cannot follow is left for OpenEXR to report.
void check_exr_attribute_sizes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code error;
  const auto size = static_cast<long long>(fs::file_size(file, error));
  unsigned char start[8];
  if (error || !in.read(reinterpret_cast<char*>(start), sizeof start)) return;
  const bool multipart = (start[5] & 0x10) != 0;  // the version field's bit 12
  const auto read_name = [&in](std::string& name) {
    name.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (name.size() == 255) return false;
      name += c;
    }
    return false;
  };
  std::string name, type;
  for (bool first_header = true;; first_header = false) {
    bool empty_header = true;
    while (read_name(name) && !name.empty()) {
      empty_header = false;
      unsigned char length[4];
      if (!read_name(type) || !in.read(reinterpret_cast<char*>(length), sizeof length)) return;
      const std::int32_t declared = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(length[0]) | static_cast<std::uint32_t>(length[1]) << 8 |
          static_cast<std::uint32_t>(length[2]) << 16 | static_cast<std::uint32_t>(length[3]) << 24);
      const long long remaining = size - static_cast<long long>(in.tellg());
      if (declared < 0 || declared > remaining) {
        throw InputError(
            file.string(), "",
            fmt::format("the EXR attribute '{}' declares {} bytes, more than the file holds", name, declared));
      }
      in.seekg(declared, std::ios::cur);
    }
    if (!multipart || (empty_header && !first_header) || !in) return;
  }
}

Image read_exr_pixels(const fs::path& file, ImageFileInfo* info) {
  check_exr_attribute_sizes(file);
  Imf::InputFile input(file.c_str());
  const Imath::Box2i window = input.header().dataWindow();
  // In 64 bits: a hostile window's corners are any two ints.
  const long long window_width = static_cast<long long>(window.max.x) - window.min.x + 1;
  const long long window_height = static_cast<long long>(window.max.y) - window.min.y + 1;
  if (window_width <= 0 || window_height <= 0) throw InputError(file.string(), "", "the EXR data window is empty");
  if (window_width > max_float_image_pixels || window_height > max_float_image_pixels ||
      window_width * window_height > max_float_image_pixels) {
    throw InputError(file.string(), "",
                     fmt::format("the EXR data window {} x {} is more than the {} pixels glint decodes", window_width,
                                 window_height, max_float_image_pixels));
  }
  const auto width = static_cast<int>(window_width), height = static_cast<int>(window_height);
  Image image(width, height);

  const Imf::ChannelList& channels = input.header().channels();
  const bool has_colour = channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
  const bool luminance_only = !has_colour && channels.findChannel("Y");
  if (info) {
    const Imf::Channel* first = channels.begin() != channels.end() ? &channels.begin().channel() : nullptr;
    const int bits = first && first->type == Imf::HALF ? 16 : 32;
    const bool alpha = channels.findChannel("A") != nullptr;
    *info = ImageFileInfo{"exr", luminance_only ? 1 : 3, alpha, bits, true, Transfer::gamma, 1.0, alpha};
  }

  constexpr std::size_t x_stride = 4 * sizeof(float);
  const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
  char* base = reinterpret_cast<char*>(image.rgba.data());
  Imf::FrameBuffer frame;
  for (int c = 0; c < 4; ++c) {
    const char* name = luminance_only && c == 0 ? "Y" : channel_name[c];
    if (luminance_only && (c == 1 || c == 2)) continue;  // copied from Y below
    // Missing colour reads as 0 and missing alpha as 1 (opaque), as the fill values of the slices.
    frame.insert(name, Imf::Slice::Make(Imf::FLOAT, base + static_cast<std::size_t>(c) * sizeof(float), window,
                                        x_stride, y_stride, 1, 1, c == 3 ? 1.0 : 0.0));
  }
  input.setFrameBuffer(frame);
  input.readPixels(window.min.y, window.max.y);

  if (luminance_only) {
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) image.rgba[i + 1] = image.rgba[i + 2] = image.rgba[i];
  }
  return image;
}

}  // namespace

void write_exr(const Image& image, const fs::path& file, const EncodeOptions& options) {
  const std::string name = output_display_name(file);
  const int channels = options.write_alpha ? 4 : 3;
  const bool half = options.exr_type == ExrType::half;
  const Imf::PixelType pixel_type = half ? Imf::HALF : Imf::FLOAT;
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.zipCompressionLevel() = exr_zip_level;
    header.lineOrder() = Imf::INCREASING_Y;  // top row first, as Image stores it
    for (int c = 0; c < channels; ++c) header.channels().insert(channel_name[c], Imf::Channel(pixel_type));
    for (const auto& [key, value] : options.metadata) header.insert(key, Imf::StringAttribute(value));

    std::vector<Imath::half> halves;
    char* base = nullptr;
    std::size_t x_stride = 0;
    if (half) {
      halves.resize(image.rgba.size());
      std::transform(image.rgba.begin(), image.rgba.end(), halves.begin(), to_half);
      base = reinterpret_cast<char*>(halves.data());
      x_stride = 4 * sizeof(Imath::half);
    } else {
      // OpenEXR only reads through a FrameBuffer's pointers when writing; the cast does not lead to a write.
      base = const_cast<char*>(reinterpret_cast<const char*>(image.rgba.data()));
      x_stride = 4 * sizeof(float);
    }
    const std::size_t y_stride = x_stride * static_cast<std::size_t>(image.width);
    const std::size_t sample_size = half ? sizeof(Imath::half) : sizeof(float);
    Imf::FrameBuffer frame;
    for (int c = 0; c < channels; ++c)
      frame.insert(channel_name[c],
                   Imf::Slice(pixel_type, base + static_cast<std::size_t>(c) * sample_size, x_stride, y_stride));

    Imf::OutputFile output(file.c_str(), header);
    output.setFrameBuffer(frame);
    output.writePixels(image.height);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& error) {
    throw OutputError(name, fmt::format("cannot write EXR: {}", error.what()));
  }
}

Image read_exr(const fs::path& file, ImageFileInfo* info) {
  try {
    return read_exr_pixels(file, info);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& error) {
    throw InputError(file.string(), "", fmt::format("cannot read EXR: {}", error.what()));
  }
}

std::map<std::string, std::string> read_exr_metadata(const fs::path& file) {
  check_exr_attribute_sizes(file);
  try {
    Imf::InputFile input(file.c_str());
    std::map<std::string, std::string> metadata;
    for (auto it = input.header().begin(); it != input.header().end(); ++it) {
      if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
        metadata[it.name()] = text->value();
    }
    return metadata;
  } catch (const std::exception& error) {
    throw InputError(file.string(), "", fmt::format("cannot read EXR: {}", error.what()));
  }
}

}  // namespace glint::image_io_detail
