// libFuzzer targets json_scene_fuzzer, gltf_fuzzer and glb_fuzzer (this file, built with GLINT_FUZZ_EXTENSION
// ".json", ".gltf" or ".glb"): a stranger's bytes as a scene file through glint's front door (load_scene: by
// extension, the JSON or glTF loader, validation), written to a private folder so that the loaders' own file
// access reads it, and what it names, as glint render would. A JSON scene's first lines "--set PATH=VALUE" (up to
// three) are overrides, as the command line gives them. A load either fails with glint's own error or yields a
// Scene that meets check_scene_invariants.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/loaders/scene_loader.h"
#include "tests/fuzz/invariants.h"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path made = [] {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("glint-fuzz-scene-" + std::to_string(getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return made;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view extension = GLINT_FUZZ_EXTENSION;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  glint::LoadOptions options;
  if (extension == ".json") {
    // Lines starting "--set " before the document are overrides, as the command line would give them.
    while (options.set_overrides.size() < 3 && rest.starts_with("--set ")) {
      const std::size_t end = rest.find('\n');
      options.set_overrides.emplace_back(
          rest.substr(6, end == std::string_view::npos ? std::string_view::npos : end - 6));
      rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    }
  }
  const std::filesystem::path file = folder() / ("input" + std::string(extension));
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(rest.data(), static_cast<std::streamsize>(rest.size()));
  try {
    glint::fuzz::check_scene_invariants(glint::load_scene(file, options));
  } catch (const glint::Error&) {
    // Refused with glint's own error: what a stranger's file should get.
  }
  return 0;
}
