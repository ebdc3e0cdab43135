#include "renderer/image/pass_layers.h"

#include <algorithm>
#include <array>
#include <limits>

namespace glint {

std::span<const std::string_view> pass_channels(PassKind pass) {
  static constexpr std::array<std::string_view, 1> depth{"Z"};
  static constexpr std::array<std::string_view, 1> distance{"distance"};
  static constexpr std::array<std::string_view, 3> normal{"N.X", "N.Y", "N.Z"};
  static constexpr std::array<std::string_view, 3> geometric_normal{"Ng.X", "Ng.Y", "Ng.Z"};
  static constexpr std::array<std::string_view, 3> position{"P.X", "P.Y", "P.Z"};
  static constexpr std::array<std::string_view, 2> uv{"uv.U", "uv.V"};
  static constexpr std::array<std::string_view, 1> instance_id{"instance_id"};
  static constexpr std::array<std::string_view, 1> material_id{"material_id"};
  static constexpr std::array<std::string_view, 1> mesh_id{"mesh_id"};
  static constexpr std::array<std::string_view, 3> albedo{"albedo.R", "albedo.G", "albedo.B"};
  static constexpr std::array<std::string_view, 1> coverage{"coverage"};
  switch (pass) {
    case PassKind::depth:
      return depth;
    case PassKind::distance:
      return distance;
    case PassKind::normal:
      return normal;
    case PassKind::geometric_normal:
      return geometric_normal;
    case PassKind::position:
      return position;
    case PassKind::uv:
      return uv;
    case PassKind::instance_id:
      return instance_id;
    case PassKind::material_id:
      return material_id;
    case PassKind::mesh_id:
      return mesh_id;
    case PassKind::albedo:
      return albedo;
    case PassKind::coverage:
      return coverage;
  }
  return depth;
}

bool is_integer_pass(PassKind pass) {
  return pass == PassKind::instance_id || pass == PassKind::material_id || pass == PassKind::mesh_id;
}

FramePasses::FramePasses(int w, int h, std::span<const PassKind> passes, double depth_background) {
  reuse_for(w, h, passes);
  for (PassLayer& layer : layers) {
    const bool depth_like = layer.pass == PassKind::depth || layer.pass == PassKind::distance;
    std::fill(layer.values.begin(), layer.values.end(), depth_like ? static_cast<float>(depth_background) : 0.0f);
  }
}

void FramePasses::reuse_for(int w, int h, std::span<const PassKind> passes) {
  width = w;
  height = h;
  std::vector<PassLayer> previous = std::move(layers);
  layers.clear();
  for (const PassKind pass : passes) {
    PassLayer layer;
    const auto kept =
        std::find_if(previous.begin(), previous.end(), [pass](const PassLayer& old) { return old.pass == pass; });
    if (kept != previous.end()) layer = std::move(*kept);
    layer.pass = pass;
    layer.components = static_cast<int>(pass_channels(pass).size());
    if (is_integer_pass(pass)) {
      layer.ids.resize(pixel_count());
    } else {
      layer.values.resize(pixel_count() * static_cast<std::size_t>(layer.components));
    }
    layers.push_back(std::move(layer));
  }
}

const PassLayer* FramePasses::find(PassKind pass) const {
  for (const PassLayer& layer : layers) {
    if (layer.pass == pass) return &layer;
  }
  return nullptr;
}

PassLayer* FramePasses::find(PassKind pass) {
  for (PassLayer& layer : layers) {
    if (layer.pass == pass) return &layer;
  }
  return nullptr;
}

}  // namespace glint
