#pragma once
// The front door for scenes: picks the loader by extension (or the built-in crates scene when no file is
// given), applies --set overrides, and runs the validator, so every caller gets a validated Scene.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "renderer/scene.h"

namespace glint {

Scene load_scene(const std::optional<std::filesystem::path>& file, const std::vector<std::string>& set_overrides);

}  // namespace glint
