#include "renderer/shading/pass_samples.h"

#include <cmath>

namespace glint {

InstanceIds instance_ids(const Scene& scene, std::size_t instance) {
  const Instance& placed = scene.instances.at(instance);
  return {static_cast<std::uint32_t>(instance + 1), static_cast<std::uint32_t>(placed.material + 1),
          static_cast<std::uint32_t>(placed.mesh + 1)};
}

PassWriter::PassWriter(FramePasses& passes, const glm::dmat4& view, double unit, NormalSpace normal_space)
    : unit_(unit),
      world_from_view_(glm::inverse(view)),
      // View space is world space turned and scaled uniformly: a normal turns back by the transpose.
      world_from_view_normal_(glm::transpose(glm::dmat3(view))),
      normal_space_(normal_space) {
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

glm::dvec3 PassWriter::oriented(const glm::dvec3& view_normal) const {
  if (normal_space_ == NormalSpace::view) return view_normal;
  const glm::dvec3 turned = world_from_view_normal_ * view_normal;
  const double length = std::sqrt(glm::dot(turned, turned));
  return length > 0.0 ? turned / length : glm::dvec3(0.0);
}

void PassWriter::write(std::size_t pixel, const PassSample& sample) const {
  if (!sample.covered) return;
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

void PassWriter::write_albedo_coverage(std::size_t pixel, const glm::dvec4& albedo_coverage) const {
  if (albedo_) {
    for (int c = 0; c < 3; ++c)
      albedo_->values[pixel * 3 + static_cast<std::size_t>(c)] = static_cast<float>(albedo_coverage[c]);
  }
  if (coverage_) coverage_->values[pixel] = static_cast<float>(albedo_coverage.w);
}

}  // namespace glint
