#pragma once
// What every part of the glTF loader reads: a file that passed the container and document checks, its JSON
// and the tinygltf model made of it. Private to the glTF loader (tiny_gltf.h is included only inside
// loaders/gltf, whose target gives every file the same TINYGLTF_* configuration; see tinygltf.cpp).
#include <tiny_gltf.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace glint::gltf {

struct LoadedGltf {
  nlohmann::json doc;
  tinygltf::Model model;
  std::string file;
  std::filesystem::path base_dir;
  // Accessors decoded from KHR_draco_mesh_compression's quantized data, with how far (in the accessor's units)
  // a value may lie outside the declared min/max: one quantization step, as the encoder rounded.
  std::map<std::size_t, double> quantized_bounds_slack;
};

// How --camera and --animation name what they choose: all digits is an index, anything else a name.
inline bool names_an_index(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The first of `items` (cameras, animations) that `requested` names by index or by name; nothing when none does.
template <typename Item>
std::optional<std::size_t> find_by_index_or_name(const std::vector<Item>& items, const std::string& requested) {
  const bool index = names_an_index(requested);
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (index ? std::to_string(i) == requested : items[i].name == requested) return i;
  }
  return std::nullopt;
}

}  // namespace glint::gltf
