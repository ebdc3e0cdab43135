#pragma once
// What both engines hand over for a frame's ground-truth passes (docs/passes.md): per pixel, the surface at its pass
// sample in the engine's view space, and the filtered albedo and coverage. One writer turns them into the passes'
// values, in double, so that the engines agree on every convention (world or view space, scene units, the
// background) and differ only in what they sampled.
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
  // `view`: world -> view space in units of `unit` (FrameCamera's).
  PassWriter(FramePasses& passes, const glm::dmat4& view, double unit, NormalSpace normal_space);

  // Whether any pass needs the sample at all, and whether any needs the albedo and coverage.
  bool wants_samples() const { return wants_samples_; }
  bool wants_albedo_or_coverage() const { return albedo_ != nullptr || coverage_ != nullptr; }

  // Pixel `pixel` (row-major, top row first) from its sample; a sample that covers nothing leaves the background.
  void write(std::size_t pixel, const PassSample& sample) const;
  // Pixel `pixel`'s albedo (premultiplied by coverage, as the colour is) and coverage, filtered over its samples.
  void write_albedo_coverage(std::size_t pixel, const glm::dvec4& albedo_coverage) const;

 private:
  glm::dvec3 oriented(const glm::dvec3& view_normal) const;

  double unit_ = 1.0;
  glm::dmat4 world_from_view_{1.0};  // in units of `unit`
  glm::dmat3 world_from_view_normal_{1.0};
  NormalSpace normal_space_ = NormalSpace::world;
  bool wants_samples_ = false;
  PassLayer *depth_ = nullptr, *distance_ = nullptr, *normal_ = nullptr, *geometric_normal_ = nullptr,
            *position_ = nullptr, *uv_ = nullptr, *instance_id_ = nullptr, *material_id_ = nullptr, *mesh_id_ = nullptr,
            *albedo_ = nullptr, *coverage_ = nullptr;
};

}  // namespace glint
