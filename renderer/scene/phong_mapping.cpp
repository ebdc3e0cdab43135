#include "renderer/scene/phong_mapping.h"

#include <algorithm>
#include <cmath>

namespace glint {

double least_mapped_alpha() {
  return std::sqrt(2.0 / (max_mapped_shininess + 2.0));
}

double shininess_from_roughness(double roughness) {
  const double a = std::max(roughness * roughness, least_mapped_alpha());
  return std::max(0.0, 2.0 / (a * a) - 2.0);
}

glm::dvec3 specular_from_pbr(const glm::dvec3& base_color, double metallic, double roughness) {
  return glm::mix(glm::dvec3(0.04), base_color, metallic) * (1.0 - roughness);
}

}  // namespace glint
