#pragma once
// The PBR -> Phong mapping, for the glTF loader (constant factors) and both engines (a metallic-roughness texture's
// per-pixel values; the GL engine's shader repeats the formulas in GLSL, docs/dev/shading.md, "From PBR to Phong").
#include <glm/glm.hpp>

namespace glint {

// The PBR -> Phong mapping (docs/dev/shading.md, "From PBR to Phong"): shininess = 2/alpha^2 - 2 with alpha =
// roughness^2 (capped at max_mapped_shininess, where roughness 0 would make it infinite); specular colour = F0 (1 -
// roughness) with F0 = mix(0.04, base colour, metallic). The (1 - roughness) factor is glint's own: at roughness 1 the
// exponent is 0, and the tutorial's x^0 = 1 would add F0 (for glTF's default material, the full base colour) to every
// lit pixel; fading the highlight as the lobe widens keeps rough materials diffuse, as they look in every PBR viewer.
inline constexpr double max_mapped_shininess = 1e6;
double shininess_from_roughness(double roughness);
glm::dvec3 specular_from_pbr(const glm::dvec3& base_color, double metallic, double roughness);
// alpha = max(roughness^2, least_mapped_alpha()) is what keeps shininess at or below max_mapped_shininess.
double least_mapped_alpha();

}  // namespace glint
