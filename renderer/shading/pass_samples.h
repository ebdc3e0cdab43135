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

// A row of the GL engine's pass attachments as read back, float32 as the GL wrote them (null: not drawn): pixel i's
// values start at element i * step * (the attachment's components), so that a supersampled row is read at one
// sub-pixel of each block. Where nothing was drawn the GL holds zeros (and geometry's w is 0).
struct PassRowSource {
  const float* geometry = nullptr;  // the view-space position and 1
  const float* normal = nullptr;    // xyz and 0
  const float* geometric_normal = nullptr;
  const float* uv = nullptr;           // 2 components
  const std::uint32_t* ids = nullptr;  // instance, material, mesh and 0
  std::size_t step = 1;
};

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
  // Pixels [first_pixel, first_pixel + count) from one row of the GL's attachments: what write() gives each pixel
  // for the sample those values make, a layer at a time (the GL engine's every frame, docs/passes.md, "Cost").
  void write_row(std::size_t first_pixel, std::size_t count, const PassRowSource& source) const;
  // Pixel `pixel`'s albedo (premultiplied by coverage, as the colour is) and coverage, filtered over its samples.
  void write_albedo_coverage(std::size_t pixel, const glm::dvec4& albedo_coverage) const;

 private:
  glm::dvec3 oriented(const glm::dvec3& view_normal) const;
  float depth_of(const glm::dvec3& view_position) const { return static_cast<float>(-view_position.z * unit_); }
  float distance_of(const glm::dvec3& view_position) const {
    return static_cast<float>(std::sqrt(glm::dot(view_position, view_position)) * unit_);
  }
  // Camera-relative until here, in double: the offset back to the world origin is the last step, so a model far from
  // the origin keeps what float32 can hold of its precision (docs/passes.md, "Precision").
  glm::dvec3 position_of(const glm::dvec3& view_position) const {
    return glm::dvec3(world_from_view_ * glm::dvec4(view_position, 1.0));
  }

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
  if (depth_) depth_->values[pixel] = depth_of(sample.view_position);
  if (distance_) distance_->values[pixel] = distance_of(sample.view_position);
  if (position_) put(position_, position_of(sample.view_position), 3);
  if (normal_) put(normal_, oriented(sample.normal), 3);
  if (geometric_normal_) put(geometric_normal_, oriented(sample.geometric_normal), 3);
  if (uv_) put(uv_, sample.uv, 2);
  if (instance_id_) instance_id_->ids[pixel] = sample.instance_id;
  if (material_id_) material_id_->ids[pixel] = sample.material_id;
  if (mesh_id_) mesh_id_->ids[pixel] = sample.mesh_id;
}

inline void PassWriter::write_row(std::size_t first_pixel, std::size_t count, const PassRowSource& source) const {
  const std::size_t step = source.step;
  const auto view_position = [&](std::size_t i) {
    const float* g = source.geometry + i * step * 4;
    return glm::dvec3(g[0], g[1], g[2]);
  };
  const auto covered = [&](std::size_t i) { return source.geometry[i * step * 4 + 3] > 0.5f; };
  // Depth, distance and position come with the geometry; without it every other pass is covered wherever the GL
  // drew, its zeros elsewhere being the background write() gives.
  if (depth_) {
    float* out = depth_->values.data() + first_pixel;
    for (std::size_t i = 0; i < count; ++i) out[i] = covered(i) ? depth_of(view_position(i)) : depth_background_;
  }
  if (distance_) {
    float* out = distance_->values.data() + first_pixel;
    for (std::size_t i = 0; i < count; ++i) out[i] = covered(i) ? distance_of(view_position(i)) : depth_background_;
  }
  if (position_) {
    float* out = position_->values.data() + first_pixel * 3;
    for (std::size_t i = 0; i < count; ++i) {
      const glm::dvec3 p = covered(i) ? position_of(view_position(i)) : glm::dvec3(0.0);
      for (int c = 0; c < 3; ++c) out[i * 3 + static_cast<std::size_t>(c)] = static_cast<float>(p[c]);
    }
  }
  const auto normals = [&](PassLayer* layer, const float* from) {
    if (!layer) return;
    float* out = layer->values.data() + first_pixel * 3;
    for (std::size_t i = 0; i < count; ++i) {
      const float* n = from + i * step * 4;
      const bool drawn = !source.geometry || covered(i);
      const glm::dvec3 turned = drawn ? oriented(glm::dvec3(n[0], n[1], n[2])) : glm::dvec3(0.0);
      for (int c = 0; c < 3; ++c) out[i * 3 + static_cast<std::size_t>(c)] = static_cast<float>(turned[c]);
    }
  };
  normals(normal_, source.normal);
  normals(geometric_normal_, source.geometric_normal);
  if (uv_) {
    float* out = uv_->values.data() + first_pixel * 2;
    for (std::size_t i = 0; i < count; ++i) {
      const bool drawn = !source.geometry || covered(i);
      out[i * 2] = drawn ? source.uv[i * step * 2] : 0.0f;
      out[i * 2 + 1] = drawn ? source.uv[i * step * 2 + 1] : 0.0f;
    }
  }
  const auto ids = [&](PassLayer* layer, int which) {
    if (!layer) return;
    std::uint32_t* out = layer->ids.data() + first_pixel;
    for (std::size_t i = 0; i < count; ++i) {
      const bool drawn = !source.geometry || covered(i);
      out[i] = drawn ? source.ids[i * step * 4 + static_cast<std::size_t>(which)] : 0u;
    }
  };
  ids(instance_id_, 0);
  ids(material_id_, 1);
  ids(mesh_id_, 2);
}

}  // namespace glint
