#pragma once
// What the shared-asset tests have in common: where ../shared/assets is, the files under a folder, one
// renderer for the whole executable, and a small render of a model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "renderer/loaders/scene_loader.h"
#include "renderer/render/renderer.h"
#include "tests/render/test_support.h"

namespace glint {

inline std::filesystem::path assets_dir() {
  if (const char* configured = std::getenv("GLINT_ASSETS_DIR")) return configured;
  return std::filesystem::path(GLINT_SOURCE_DIR) / ".." / "shared" / "assets";
}

#define SKIP_WITHOUT_ASSETS()                                                                               \
  if (!std::filesystem::is_directory(assets_dir())) {                                                       \
    GTEST_SKIP() << "shared assets not found at " << assets_dir() << " (set GLINT_ASSETS_DIR to run this)"; \
  }

inline std::vector<std::filesystem::path> files_under(const std::filesystem::path& folder,
                                                      std::initializer_list<const char*> extensions) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(folder)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && std::find(extensions.begin(), extensions.end(), extension) != extensions.end()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

constexpr int test_width = 160, test_height = 120;

inline Image render_model(const std::filesystem::path& file, const LoadOptions& options = {}) {
  const Scene scene = load_scene(file, options);
  RenderSettings settings;
  settings.frame.width = test_width;
  settings.frame.height = test_height;
  settings.frame.msaa = 1;
  return shared_renderer().render(scene, settings);
}

}  // namespace glint
