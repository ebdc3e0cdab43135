#pragma once
// What both engines hand over for a frame's ground-truth passes (docs/passes.md): per pixel, the surface at its pass
// sample in the engine's view space, and the filtered albedo and coverage. One writer turns them into the passes'
// values, in double, so that the engines agree on every convention (world or view space, scene units, the
// background) and differ only in what they sampled.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>

#include "renderer/base/settings.h"
#include "renderer/image/pass_layers.h"
#include "renderer/scene/scene.h"

namespace glint {

// The opaque or masked surface nearest the eye at a pixel's pass sample, in view space (FrameCamera: units of
// `unit`). Blended surfaces hide nothing from these passes; they are in the albedo and coverage only.
struct PassSample {
  bool covered = false;
  glm::dvec3 view_position{0.0};
  glm::dvec3 normal{0.0};            // unit: the shading normal, after normal maps and back-face flips
  glm::dvec3 geometric_normal{0.0};  // unit: the face's, on the side the eye sees; 0 for points and lines
  glm::dvec2 uv{0.0};                // TEXCOORD_0, untransformed
  std::uint32_t instance_id = 0, material_id = 0, mesh_id = 0;  // index + 1
};

// The IDs a pass writes for a scene's instance: its index + 1, its material's and its mesh's (0 is the background).
struct InstanceIds {
  std::uint32_t instance = 0, material = 0, mesh = 0;
};
InstanceIds instance_ids(const Scene& scene, std::size_t instance);

class PassWriter {
 public:
  // `view`: world -> view space in units of `unit` (FrameCamera's); `depth_background` what the depth and distance
  // passes hold where nothing was sampled.
  PassWriter(FramePasses& passes, const glm::dmat4& view, double unit, NormalSpace normal_space,
             double depth_background);

  // Whether any pass needs the sample at all, and whether any needs the albedo and coverage.
  bool wants_samples() const { return wants_samples_; }
  bool wants_albedo_or_coverage() const { return albedo_ != nullptr || coverage_ != nullptr; }

  // Pixel `pixel` (row-major, top row first) from its sample; a sample that covers nothing writes the background
  // (depth_background, zeros), so that the passes need no fill before.
  void write(std::size_t pixel, const PassSample& sample) const;
  // Pixel `pixel`'s albedo (premultiplied by coverage, as the colour is) and coverage, filtered over its samples.
  void write_albedo_coverage(std::size_t pixel, const glm::dvec4& albedo_coverage) const;

 private:
  glm::dvec3 oriented(const glm::dvec3& view_normal) const;

  double unit_ = 1.0;
  glm::dmat4 world_from_view_{1.0};  // in units of `unit`
  glm::dmat3 world_from_view_normal_{1.0};
  NormalSpace normal_space_ = NormalSpace::world;
  float depth_background_ = 0.0f;
  bool wants_samples_ = false;
  PassLayer *depth_ = nullptr, *distance_ = nullptr, *normal_ = nullptr, *geometric_normal_ = nullptr,
            *position_ = nullptr, *uv_ = nullptr, *instance_id_ = nullptr, *material_id_ = nullptr, *mesh_id_ = nullptr,
            *albedo_ = nullptr, *coverage_ = nullptr;
};

// Inline: the GL engine calls it for every pixel of every frame (docs/passes.md, "Cost").
inline glm::dvec3 PassWriter::oriented(const glm::dvec3& view_normal) const {
  if (normal_space_ == NormalSpace::view) return view_normal;
  const glm::dvec3 turned = world_from_view_normal_ * view_normal;
  const double length = std::sqrt(glm::dot(turned, turned));
  return length > 0.0 ? turned / length : glm::dvec3(0.0);
}

inline void PassWriter::write(std::size_t pixel, const PassSample& sample) const {
  if (!sample.covered) {
    if (depth_) depth_->values[pixel] = depth_background_;
    if (distance_) distance_->values[pixel] = depth_background_;
    for (PassLayer* layer : {position_, normal_, geometric_normal_, uv_}) {
      if (layer) {
        const auto components = static_cast<std::size_t>(layer->components);
        std::fill_n(layer->values.begin() + static_cast<std::ptrdiff_t>(pixel * components), components, 0.0f);
      }
    }
    for (PassLayer* layer : {instance_id_, material_id_, mesh_id_}) {
      if (layer) layer->ids[pixel] = 0u;
    }
    return;
  }
  const auto put = [pixel](PassLayer* layer, const auto& value, int components) {
    if (!layer) return;
    for (int c = 0; c < components; ++c)
      layer->values[pixel * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
          static_cast<float>(value[c]);
  };
  if (depth_) depth_->values[pixel] = static_cast<float>(-sample.view_position.z * unit_);
  if (distance_)
    distance_->values[pixel] =
        static_cast<float>(std::sqrt(glm::dot(sample.view_position, sample.view_position)) * unit_);
  if (position_) {
    // Camera-relative until here, in double: the offset back to the world origin is the last step, so a model far
    // from the origin keeps what float32 can hold of its precision (docs/passes.md, "Precision").
    put(position_, glm::dvec3(world_from_view_ * glm::dvec4(sample.view_position, 1.0)), 3);
  }
  if (normal_) put(normal_, oriented(sample.normal), 3);
  if (geometric_normal_) put(geometric_normal_, oriented(sample.geometric_normal), 3);
  if (uv_) put(uv_, sample.uv, 2);
  if (instance_id_) instance_id_->ids[pixel] = sample.instance_id;
  if (material_id_) material_id_->ids[pixel] = sample.material_id;
  if (mesh_id_) mesh_id_->ids[pixel] = sample.mesh_id;
}

}  // namespace glint
