#pragma once
// Everything else through OpenImageIO, which lives in the module libglint_oiio.so (oiio_module.cpp) and is
// loaded on first use (oiio_codec.cpp): Debian's libOpenImageIO costs ~200 ms and 128 MiB per process.
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"

namespace glint::image_io_detail {

// The forwarders to libglint_oiio.so, loaded on first use (oiio_codec.cpp). Writers get a validated, finite image;
// readers fill `info` when it is given. A module
// that cannot be loaded is an InputError (readers) or OutputError (writers) naming the file and the reason.
void write_oiio(const Image& image, const std::filesystem::path& file, const EncodeOptions& options);
Image read_oiio(const std::filesystem::path& file, ImageFileInfo* info);
std::map<std::string, std::string> read_oiio_metadata(const std::filesystem::path& file);
Rgba8Image read_texture_oiio(const std::filesystem::path& file, long long max_pixels = max_texture_pixels);
// `extension` ("png", "jpg") chooses OpenImageIO's reader; errors have an empty file and say "cannot decode image".
Rgba8Image read_texture_oiio_memory(std::span<const unsigned char> bytes, std::string_view extension,
                                    long long max_pixels = max_texture_pixels);

// values -> the map's sRGB-encoded RGB, 3 floats per pixel; false when OpenImageIO does not know the map.
bool color_map_oiio(std::span<const float> values, int width, int height, const std::string& map_name,
                    std::vector<float>& rgb);

// What libglint_oiio.so implements (oiio_module.cpp), as the table its one exported function returns. The module
// is built with this very header by the same compiler, so C++ types may cross.
struct OiioCodec {
  void (*write)(const Image&, const std::filesystem::path&, const EncodeOptions&);
  Image (*read)(const std::filesystem::path&, ImageFileInfo*);
  std::map<std::string, std::string> (*read_metadata)(const std::filesystem::path&);
  Rgba8Image (*read_texture)(const std::filesystem::path&, long long);
  Rgba8Image (*read_texture_memory)(std::span<const unsigned char>, std::string_view, long long);
  bool (*color_map)(std::span<const float>, int, int, const std::string&, std::vector<float>&);
};

}  // namespace glint::image_io_detail
