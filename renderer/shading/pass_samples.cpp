#include "renderer/shading/pass_samples.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace glint {

InstanceIds instance_ids(const Scene& scene, std::size_t instance) {
  const Instance& placed = scene.instances.at(instance);
  return {static_cast<std::uint32_t>(instance + 1), static_cast<std::uint32_t>(placed.material + 1),
          static_cast<std::uint32_t>(placed.mesh + 1)};
}

PassWriter::PassWriter(FramePasses& passes, const glm::dmat4& view, double unit, NormalSpace normal_space,
                       double depth_background)
    : unit_(unit),
      world_from_view_(glm::inverse(view)),
      // View space is world space turned and scaled uniformly: a normal turns back by the transpose.
      world_from_view_normal_(glm::transpose(glm::dmat3(view))),
      normal_space_(normal_space),
      depth_background_(static_cast<float>(depth_background)) {
  depth_ = passes.find(PassKind::depth);
  distance_ = passes.find(PassKind::distance);
  normal_ = passes.find(PassKind::normal);
  geometric_normal_ = passes.find(PassKind::geometric_normal);
  position_ = passes.find(PassKind::position);
  uv_ = passes.find(PassKind::uv);
  instance_id_ = passes.find(PassKind::instance_id);
  material_id_ = passes.find(PassKind::material_id);
  mesh_id_ = passes.find(PassKind::mesh_id);
  albedo_ = passes.find(PassKind::albedo);
  coverage_ = passes.find(PassKind::coverage);
  wants_samples_ = depth_ || distance_ || normal_ || geometric_normal_ || position_ || uv_ || instance_id_ ||
                   material_id_ || mesh_id_;
}

void PassWriter::write_albedo_coverage(std::size_t pixel, const glm::dvec4& albedo_coverage) const {
  if (albedo_) {
    for (int c = 0; c < 3; ++c)
      albedo_->values[pixel * 3 + static_cast<std::size_t>(c)] = static_cast<float>(albedo_coverage[c]);
  }
  if (coverage_) coverage_->values[pixel] = static_cast<float>(albedo_coverage.w);
}

}  // namespace glint
