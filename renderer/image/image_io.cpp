// The codec-independent half of image I/O: format choice, validation, quantisation and decoding tables.
#include "renderer/image/image_io.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"
#include "renderer/image/color.h"
#include "renderer/image/exr_codec.h"
#include "renderer/image/jpeg_codec.h"
#include "renderer/image/oiio_codec.h"
#include "renderer/image/png_codec.h"
#include "renderer/image/quantize.h"
#include "renderer/image/tone_map.h"
#include "renderer/image/webp_codec.h"

namespace glint {
namespace image_io_detail {
namespace {

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// glTF names the format of an embedded image by MIME type (required for bufferView images, optional in a
// data: URI); without one, the signature decides. Empty: not a format textures may use.
std::string_view memory_image_extension(std::span<const unsigned char> bytes, std::string_view mime_type) {
  if (mime_type == "image/png") return "png";
  if (mime_type == "image/jpeg") return "jpg";
  if (mime_type == "image/webp") return "webp";
  if (!mime_type.empty()) return {};
  static constexpr std::array<unsigned char, 8> png_signature = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  static constexpr std::array<unsigned char, 3> jpeg_signature = {0xff, 0xd8, 0xff};
  const auto starts_with = [bytes](const auto& signature) {
    return bytes.size() >= signature.size() && std::equal(signature.begin(), signature.end(), bytes.begin());
  };
  if (starts_with(png_signature)) return "png";
  if (starts_with(jpeg_signature)) return "jpg";
  if (bytes.size() >= 12 && std::equal(bytes.begin(), bytes.begin() + 4, "RIFF") &&
      std::equal(bytes.begin() + 8, bytes.begin() + 12, "WEBP")) {
    return "webp";
  }
  return {};
}

enum class FileKind { png, exr, other };

// By content, not by name: a golden named .png that is really an EXR is still read correctly, and a missing or
// unreadable file is reported the same way for every format.
FileKind kind_of_bytes(std::span<const unsigned char> head) {
  static constexpr std::array<unsigned char, 8> png_signature = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  static constexpr std::array<unsigned char, 4> exr_magic = {0x76, 0x2f, 0x31, 0x01};
  if (head.size() >= png_signature.size() && std::equal(png_signature.begin(), png_signature.end(), head.begin()))
    return FileKind::png;
  if (head.size() >= exr_magic.size() && std::equal(exr_magic.begin(), exr_magic.end(), head.begin()))
    return FileKind::exr;
  return FileKind::other;
}

// Opened as a regular file without blocking (renderer/base/file_source.h): a FIFO or a device named as an image
// is refused, not waited on.
FileKind sniff(const std::filesystem::path& file) {
  return kind_of_bytes(read_regular_file(file, file.string(), 8));
}

}  // namespace
}  // namespace image_io_detail

ImageFormat output_format(const std::filesystem::path& path) {
  const std::string extension = image_io_detail::lowercase_extension(path);
  if (extension == ".png") return ImageFormat::png;
  if (extension == ".exr") return ImageFormat::exr;
  if (extension == ".tif" || extension == ".tiff") return ImageFormat::tiff;
  if (extension == ".jpg" || extension == ".jpeg") return ImageFormat::jpeg;
  if (extension.empty())
    throw UsageError(fmt::format("output '{}' has no extension to choose its format by (use .png, .exr, .tif or .jpg)",
                                 path.string()));
  throw UsageError(
      fmt::format("unsupported output format '{}' (use .png, .exr, .tif or .jpg)", path.extension().string()));
}

void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options) {
  write_image(image, file, format, options, nullptr);
}

void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options, StreamedPngData* made_while_drawn) {
  write_image(image, file, format, options, made_while_drawn, nullptr);
}

void write_pass_image(const FramePasses& passes, PassKind pass, const std::filesystem::path& file, ImageFormat format,
                      const EncodeOptions& options) {
  const PassLayer* layer = passes.find(pass);
  GLINT_CHECK(layer != nullptr);
  if (format == ImageFormat::png) {
    // 16-bit grey (docs/passes.md, "Files"): the IDs as they are, a depth over the explicit --depth-range.
    std::vector<std::uint16_t> codes(passes.pixel_count());
    if (is_integer_pass(pass)) {
      for (std::size_t i = 0; i < codes.size(); ++i) {
        if (layer->ids[i] > 65535) {
          throw OutputError(output_display_name(file),
                            fmt::format("{} {} does not fit a 16-bit PNG: write the pass as .exr (UINT channels)",
                                        to_string(pass), layer->ids[i]));
        }
        codes[i] = static_cast<std::uint16_t>(layer->ids[i]);
      }
    } else {
      GLINT_CHECK((pass == PassKind::depth || pass == PassKind::distance) && options.depth_range.has_value());
      const double near = options.depth_range->x, far = options.depth_range->y;
      for (std::size_t i = 0; i < codes.size(); ++i) {
        // Beyond FAR, the background's +inf included, is 65535; nearer than NEAR is 0.
        const double t = (static_cast<double>(layer->values[i]) - near) / (far - near);
        codes[i] = static_cast<std::uint16_t>(std::lround(std::clamp(std::isnan(t) ? 1.0 : t, 0.0, 1.0) * 65535.0));
      }
    }
    image_io_detail::write_png_gray16(passes.width, passes.height, codes, file, options);
    return;
  }
  GLINT_CHECK(format == ImageFormat::exr);
  FramePasses one;
  one.width = passes.width;
  one.height = passes.height;
  one.layers.push_back(*layer);
  if (passes.width == 0 || passes.height == 0) throw OutputError(output_display_name(file), "the image is empty");
  image_io_detail::write_exr_layers(nullptr, one, file, options);
}

void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options, StreamedPngData* made_while_drawn, const FramePasses* passes) {
  GLINT_CHECK(image.width >= 0 && image.height >= 0);
  GLINT_CHECK(image.rgba.size() == static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4);
  if (image.empty()) throw OutputError(output_display_name(file), "the image is empty");
  const int channels = options.write_alpha ? 4 : 3;
  // The image is premultiplied; EXR stores it so, the others straight (docs/dev/architecture.md, "Alpha"). Without an
  // alpha channel every format stores the colour as it is: the image composited over black.
  const bool to_straight = options.write_alpha && format != ImageFormat::exr;
  // Display formats only: EXR stays linear (docs/tone-mapping.md).
  const bool tone_mapped = options.tone_map != ToneMap::none && format != ImageFormat::exr;
  Image adjusted;  // one copy, only when exposure, un-premultiplying or a tone map changes the values
  if (options.exposure != 0.0 || to_straight || tone_mapped) adjusted = image;
  if (options.exposure != 0.0) {
    // In double, saturated at the float range: a finite value stays finite at any exposure, and 0 stays 0 (a
    // float scale of 2^128 would be Inf, and 0 x Inf NaN).
    const double scale = std::exp2(options.exposure);
    constexpr double largest = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < adjusted.rgba.size(); ++i) {
      if (i % 4 == 3) continue;
      const double value = static_cast<double>(adjusted.rgba[i]) * scale;
      adjusted.rgba[i] =
          static_cast<float>(std::isfinite(adjusted.rgba[i]) ? std::clamp(value, -largest, largest) : value);
    }
  }
  if (to_straight) unpremultiply_alpha(adjusted);
  // On straight colour: a tone map is not linear, so it does not commute with the premultiplication.
  if (tone_mapped) apply_tone_map(adjusted, options.tone_map);
  const Image& encoded = adjusted.empty() ? image : adjusted;
  // PNG data made while drawing has seen every value already as it quantised them: the pass of check_finite is
  // needed only when it found one that is not finite, to name it.
  const bool streamed = format == ImageFormat::png && made_while_drawn && made_while_drawn->serves(encoded, options);
  // Before the file is opened, so that a refused image leaves nothing behind (libpng would write NaN as 0,
  // OpenEXR would keep it: both are silent).
  if (!streamed || !made_while_drawn->all_finite()) image_io_detail::check_finite(encoded, channels, file);
  switch (format) {
    case ImageFormat::png:
      image_io_detail::write_png(encoded, file, options, 0, streamed ? &made_while_drawn->image_data() : nullptr);
      return;
    case ImageFormat::exr:
      image_io_detail::write_exr_layers(&encoded, passes ? *passes : FramePasses{}, file, options);
      return;
    case ImageFormat::tiff:
    case ImageFormat::jpeg:
      image_io_detail::write_oiio(encoded, file, options);
      return;
  }
  GLINT_CHECK(!"unknown ImageFormat");
}

Image read_image(const std::filesystem::path& file) {
  return read_image(file, nullptr);
}

Image read_image(const std::filesystem::path& file, ImageFileInfo* info) {
  switch (image_io_detail::sniff(file)) {
    case image_io_detail::FileKind::png:
      return image_io_detail::read_png(file, info);
    case image_io_detail::FileKind::exr:
      return image_io_detail::read_exr(file, info);
    case image_io_detail::FileKind::other:
      break;
  }
  return image_io_detail::read_oiio(file, info);
}

std::map<std::string, std::string> read_image_metadata(const std::filesystem::path& file) {
  switch (image_io_detail::sniff(file)) {
    case image_io_detail::FileKind::png:
      return image_io_detail::read_png_metadata(file);
    case image_io_detail::FileKind::exr:
      return image_io_detail::read_exr_metadata(file);
    case image_io_detail::FileKind::other:
      break;
  }
  return image_io_detail::read_oiio_metadata(file);
}

std::string read_image_file_bytes(const std::filesystem::path& file) {
  const std::vector<unsigned char> bytes = read_regular_file(file, file.string());
  return {bytes.begin(), bytes.end()};
}

// PNG, JPEG and WebP textures are decoded by libpng, libjpeg and libwebp directly, the libraries OpenImageIO itself
// uses for them, so that a textured render does not pay OpenImageIO's ~200 ms and ~130 MiB load
// (docs/dev/architecture.md, "image"); every other format goes to OpenImageIO.
Rgba8Image read_texture_rgba8(const std::filesystem::path& file, long long max_pixels) {
  return read_texture_rgba8(read_regular_file(file, file.string()), file, max_pixels);
}

Rgba8Image read_texture_rgba8(std::span<const unsigned char> bytes, const std::filesystem::path& named_as,
                              long long max_pixels) {
  const std::string name = named_as.string();
  const image_io_detail::FileKind kind = image_io_detail::kind_of_bytes(bytes);
  if (kind == image_io_detail::FileKind::png || kind == image_io_detail::FileKind::other) {
    const std::string_view extension = image_io_detail::memory_image_extension(bytes, "");
    if (extension == "png") return image_io_detail::read_png_texture(bytes, name, max_pixels);
    if (extension == "jpg") return image_io_detail::read_jpeg_texture(bytes, name, max_pixels);
    if (extension == "webp") return image_io_detail::read_webp_texture(bytes, name, max_pixels);
  }
  // OpenImageIO reads the bytes through a memory proxy and picks its reader by the extension it is given: the
  // format the bytes say for EXR, else the file's own extension.
  std::string extension = "exr";
  if (kind == image_io_detail::FileKind::exr) {
    image_io_detail::check_exr_header(bytes, named_as);  // before OpenImageIO reads it
  } else {
    extension = image_io_detail::lowercase_extension(named_as);
    if (!extension.empty()) extension.erase(0, 1);
    if (extension.empty())
      throw InputError(name, "", "cannot read image: not PNG, JPEG, WebP or EXR data, and no extension to read it by");
  }
  try {
    return image_io_detail::read_texture_oiio_memory(bytes, extension, max_pixels);
  } catch (const InputError& failure) {
    throw InputError(name, "", std::string(failure.message()));
  }
}

Rgba8Image read_texture_rgba8_from_memory(std::span<const unsigned char> bytes, std::string_view mime_type,
                                          long long max_pixels) {
  const std::string_view extension = image_io_detail::memory_image_extension(bytes, mime_type);
  if (extension.empty() && mime_type.empty())
    throw InputError("", "", "cannot decode image: not PNG, JPEG or WebP data");
  if (extension.empty()) {
    throw InputError("", "",
                     fmt::format("cannot decode image: unsupported MIME type '{}' (glint reads image/png, "
                                 "image/jpeg and image/webp)",
                                 mime_type));
  }
  if (extension == "png") return image_io_detail::read_png_texture(bytes, "", max_pixels);
  if (extension == "jpg") return image_io_detail::read_jpeg_texture(bytes, "", max_pixels);
  if (extension == "webp") return image_io_detail::read_webp_texture(bytes, "", max_pixels);
  return image_io_detail::read_texture_oiio_memory(bytes, extension, max_pixels);
}

namespace {
constexpr std::array<std::string_view, 8> known_color_maps = {"inferno", "magma",    "plasma",   "viridis",
                                                              "turbo",   "blue-red", "spectrum", "heat"};
}  // namespace

std::span<const std::string_view> color_map_names() {
  return known_color_maps;
}

Image color_map_image(std::span<const float> values, int width, int height, const std::string& map_name) {
  GLINT_CHECK(values.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  if (std::find(known_color_maps.begin(), known_color_maps.end(), map_name) == known_color_maps.end()) {
    throw UsageError(
        fmt::format("unknown colour map '{}' (use one of {})", map_name, fmt::join(known_color_maps, ", ")));
  }
  std::vector<float> rgb;
  if (!image_io_detail::color_map_oiio(values, width, height, map_name, rgb))
    throw UsageError(fmt::format("OpenImageIO cannot apply the colour map '{}'", map_name));
  Image image(width, height);
  for (std::size_t i = 0, n = values.size(); i < n; ++i) {
    for (std::size_t c = 0; c < 3; ++c)
      image.rgba[i * 4 + c] = static_cast<float>(srgb_decode(static_cast<double>(rgb[i * 3 + c])));
    image.rgba[i * 4 + 3] = 1.0f;
  }
  return image;
}

}  // namespace glint
