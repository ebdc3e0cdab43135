// Loads libglint_oiio.so (image_io_oiio.cpp) the first time an OpenImageIO path is taken, and forwards to it.
// Where the module is looked for, in order: $GLINT_OIIO_MODULE; beside the running executable (the build tree's
// glint); where `cmake --install` puts it relative to the executable (GLINT_LIB_DIR_FROM_BIN: bin/glint ->
// lib/<arch>/glint/, wherever the prefix is); the path the build wrote it to (test executables live in build/tests/).
#include "renderer/image/oiio_codec.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <mutex>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"

namespace glint::image_io_detail {
namespace {
namespace fs = std::filesystem;

constexpr const char* module_name = "libglint_oiio.so";
std::atomic<bool> loaded{false};
std::string loaded_path;  // written once, before `loaded` is set

fs::path executable_folder() {
  std::array<char, 4096> buffer{};
  const ssize_t length = ::readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
  if (length <= 0) return {};
  return fs::path(std::string(buffer.data(), static_cast<std::size_t>(length))).parent_path();
}

struct LoadedCodec {
  const OiioCodec* codec = nullptr;
  std::string failure;  // why it could not be loaded
};

LoadedCodec load() {
  std::vector<fs::path> candidates;
  if (const char* chosen = std::getenv("GLINT_OIIO_MODULE"); chosen && *chosen) {
    candidates.emplace_back(chosen);  // an explicit choice is the only one tried
  } else {
    if (const fs::path folder = executable_folder(); !folder.empty()) {
      candidates.push_back(folder / module_name);
      candidates.push_back((folder / GLINT_LIB_DIR_FROM_BIN / module_name).lexically_normal());
    }
    candidates.emplace_back(GLINT_OIIO_MODULE_PATH);
  }
  std::string failures;
  for (const fs::path& candidate : candidates) {
    std::error_code ignored;
    if (!fs::exists(candidate, ignored)) {
      failures += fmt::format("{}{}: not found", failures.empty() ? "" : "; ", candidate.string());
      continue;
    }
    // Never closed: the codec's functions and OpenImageIO's own state live until the process ends.
    void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      failures += fmt::format("{}{}", failures.empty() ? "" : "; ", ::dlerror());
      continue;
    }
    using Entry = const OiioCodec* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "glint_oiio_codec_v2"));
    if (!entry) {
      failures += fmt::format("{}{}: no glint_oiio_codec_v2", failures.empty() ? "" : "; ", candidate.string());
      continue;
    }
    loaded_path = candidate.string();
    loaded = true;
    return {entry(), {}};
  }
  return {nullptr,
          fmt::format("cannot load glint's OpenImageIO module ({}); set GLINT_OIIO_MODULE to its path", failures)};
}

const LoadedCodec& loaded_codec() {
  static const LoadedCodec codec = load();  // thread-safe, once
  return codec;
}

const OiioCodec& reader(const std::string& file) {
  const LoadedCodec& loaded_module = loaded_codec();
  if (!loaded_module.codec) throw InputError(file, "", loaded_module.failure);
  return *loaded_module.codec;
}

const OiioCodec& writer(const fs::path& file) {
  const LoadedCodec& loaded_module = loaded_codec();
  if (!loaded_module.codec) throw OutputError(output_display_name(file), loaded_module.failure);
  return *loaded_module.codec;
}

}  // namespace

void write_oiio(const Image& image, const fs::path& file, const EncodeOptions& options) {
  writer(file).write(image, file, options);
}

Image read_oiio(const fs::path& file, ImageFileInfo* info) {
  return reader(file.string()).read(file, info);
}

std::map<std::string, std::string> read_oiio_metadata(const fs::path& file) {
  return reader(file.string()).read_metadata(file);
}

Rgba8Image read_texture_oiio(const fs::path& file, long long max_pixels) {
  return reader(file.string()).read_texture(file, max_pixels);
}

Rgba8Image read_texture_oiio_memory(std::span<const unsigned char> bytes, std::string_view extension,
                                    long long max_pixels) {
  return reader("").read_texture_memory(bytes, extension, max_pixels);
}

bool color_map_oiio(std::span<const float> values, int width, int height, const std::string& map_name,
                    std::vector<float>& rgb) {
  const LoadedCodec& loaded_module = loaded_codec();
  if (!loaded_module.codec) throw UsageError(loaded_module.failure);
  return loaded_module.codec->color_map(values, width, height, map_name, rgb);
}

}  // namespace glint::image_io_detail

namespace glint {

bool openimageio_loaded() {
  return image_io_detail::loaded;
}

std::string openimageio_module_path() {
  return image_io_detail::loaded ? image_io_detail::loaded_path : std::string();
}

}  // namespace glint
