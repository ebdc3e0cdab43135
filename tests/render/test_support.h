#pragma once
// Helpers shared by the rendering tests: the one GL context of a test program, and a per-test temporary folder,
// removed afterwards.
#include <filesystem>
#include <random>
#include <string>

#include "renderer/render/renderer.h"

namespace glint {

// One renderer per test program: a context costs ~50 ms to make, and every test may draw with the same one.
inline Renderer& shared_renderer() {
  static Renderer renderer(BackendKind::automatic, 0);
  return renderer;
}

class TempFolder {
 public:
  TempFolder() {
    std::random_device entropy;
    path_ = std::filesystem::temp_directory_path() /
            ("glint-test-" + std::to_string(entropy()) + std::to_string(entropy()));
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace glint
