// libFuzzer targets json_scene_fuzzer, gltf_fuzzer and glb_fuzzer (this file, built with GLINT_FUZZ_EXTENSION
// ".json", ".gltf" or ".glb"): a stranger's bytes as a scene file through glint's front door (load_scene: by
// extension, the JSON or glTF loader, validation), read from an in-memory folder through the same file access the
// loaders use on disk (renderer/base/file_source.h), so that nothing touches the disk. The folder also holds the
// resources of the generated glTF fixtures (their buffers and images, under their own names, which the fixture
// seeds refer to), and "texture.png" and "model.gltf" for JSON scenes to name. A JSON scene's first lines
// "--set PATH=VALUE" (up to three) are overrides, as the command line gives them. A load either fails with glint's
// own error or yields a Scene that meets check_scene_invariants.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"
#include "renderer/loaders/scene_loader.h"
#include "tests/fuzz/invariants.h"

namespace {

namespace fs = std::filesystem;

std::vector<unsigned char> file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every resource of the fixtures (GLINT_FUZZ_RESOURCES, made by the build), read once.
glint::InMemoryFolder& folder() {
  static glint::InMemoryFolder made = [] {
    glint::InMemoryFolder files("/glint-fuzz");
    std::error_code error;
    for (const fs::directory_entry& entry : fs::directory_iterator(GLINT_FUZZ_RESOURCES, error)) {
      const std::string extension = entry.path().extension().string();
      if (extension == ".bin" || extension == ".png" || extension == ".gltf") {
        files.add(entry.path().filename(), file_bytes(entry.path()));
      }
    }
    // For JSON scenes: a texture, and a glTF model with a buffer and a texture of its own.
    const fs::path resources(GLINT_FUZZ_RESOURCES);
    files.add("texture.png", file_bytes(resources / "alpha_modes_0.png"));
    files.add("model.gltf", file_bytes(resources / "alpha_modes.gltf"));
    return files;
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
  glint::InMemoryFolder& files = folder();
  const fs::path file = files.root() / ("input" + std::string(extension));
  files.add(file, {rest.begin(), rest.end()});
  try {
    glint::fuzz::check_scene_invariants(glint::load_scene(file, options, files));
  } catch (const glint::Error&) {
    // Refused with glint's own error: what a stranger's file should get.
  }
  return 0;
}
