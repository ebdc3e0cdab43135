#include "renderer/render/texture_footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint {
namespace {

constexpr double no_bound = -std::numeric_limits<double>::infinity();

struct ProjectedVertex {
  glm::dvec2 pixel{0.0};
  glm::dvec2 uv{0.0};
  double w = 1.0;
};

double doubled_area(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const glm::dvec2 ab = b - a, ac = c - a;
  return std::abs(ab.x * ac.y - ab.y * ac.x);
}

// The larger singular value of a 2x2 matrix.
double largest_singular_value(const glm::dmat2& m) {
  const double frobenius = m[0][0] * m[0][0] + m[0][1] * m[0][1] + m[1][0] * m[1][0] + m[1][1] * m[1][1];
  const double det = glm::determinant(m);
  return std::sqrt(0.5 * (frobenius + std::sqrt(std::max(0.0, frobenius * frobenius - 4.0 * det * det))));
}

// A lower bound on rho = max(|J e_x|, |J e_y|) over one triangle, in UV units per pixel. Two bounds, the larger
// taken:
// - Screen to UV is a projective map, so det J varies as w^3 (w the clip w of the point), and over a triangle w
//   lies between its vertices' values. With R the UV area over the pixel area (the mean of det J),
//   det J >= R (w_min / w_max)^3, and rho >= sqrt(det J).
// - With perspective-correct barycentrics, J(q) = sum_i (w(q) / w_i)(t_i - t(q)) grad b_i, b_i the screen-space
//   barycentrics; with all w_i equal it is the affine J_a = sum_i t_i grad b_i. The factors w / w_i lie in
//   [r, 1/r], r = w_min / w_max, so |J(q) - J_a| <= (1/r - 1) D sum_i |grad b_i|, D the UV diameter, and
//   sum_i |grad b_i| is the pixel perimeter over twice the area. rho >= sigma_max(J) / sqrt 2. This one holds for
//   UVs collapsed onto a line, where the determinant is 0.
double least_rho(const ProjectedVertex (&v)[3]) {
  const double pixel_area = 0.5 * doubled_area(v[0].pixel, v[1].pixel, v[2].pixel);
  const double w_ratio = std::min({v[0].w, v[1].w, v[2].w}) / std::max({v[0].w, v[1].w, v[2].w});
  const double uv_area = 0.5 * doubled_area(v[0].uv, v[1].uv, v[2].uv);
  const double from_det = std::sqrt(uv_area / pixel_area * w_ratio * w_ratio * w_ratio);
  const glm::dmat2 screen_edges(v[1].pixel - v[0].pixel, v[2].pixel - v[0].pixel);
  const glm::dmat2 uv_edges(v[1].uv - v[0].uv, v[2].uv - v[0].uv);
  const double affine = largest_singular_value(uv_edges * glm::inverse(screen_edges));
  const double diameter =
      std::max({glm::length(v[1].uv - v[0].uv), glm::length(v[2].uv - v[0].uv), glm::length(v[2].uv - v[1].uv)});
  const double perimeter = glm::length(v[1].pixel - v[0].pixel) + glm::length(v[2].pixel - v[0].pixel) +
                           glm::length(v[2].pixel - v[1].pixel);
  const double perspective_error = (1.0 / w_ratio - 1.0) * diameter * perimeter / (2.0 * pixel_area);
  const double from_singular_value = (affine - perspective_error) / std::sqrt(2.0);
  return std::max(from_det, from_singular_value);
}

}  // namespace

double least_uv_lod(const Mesh& mesh, const glm::dmat4& clip_from_model, int width, int height, int uv_set,
                    const glm::dmat3& uv_transform) {
  if (mesh.mode != PrimitiveMode::triangles) return no_bound;
  const std::size_t corners = mesh.corner_count();
  if (corners / 3 > footprint_triangle_limit) return no_bound;
  const auto project = [&](std::size_t corner, ProjectedVertex& out) {
    const Vertex& vertex = mesh.vertices[mesh.indices.empty() ? corner : mesh.indices[corner]];
    const glm::dvec4 clip = clip_from_model * glm::dvec4(glm::dvec3(vertex.position), 1.0);
    if (!(clip.w > 0.0)) return false;
    out.w = clip.w;
    out.pixel = {(clip.x / clip.w + 1.0) * 0.5 * width, (clip.y / clip.w + 1.0) * 0.5 * height};
    out.uv = glm::dvec2(uv_transform * glm::dvec3(glm::dvec2(uv_set == 1 ? vertex.uv1 : vertex.uv), 1.0));
    return true;
  };
  double least = std::numeric_limits<double>::infinity();
  ProjectedVertex v[3];
  for (std::size_t first = 0; first + 2 < corners; first += 3) {
    for (int i = 0; i < 3; ++i) {
      if (!project(first + static_cast<std::size_t>(i), v[i])) return no_bound;
    }
    if (!(doubled_area(v[0].pixel, v[1].pixel, v[2].pixel) > 0.0)) continue;  // covers no pixel
    const double rho = least_rho(v);
    if (!(rho > 0.0)) return no_bound;
    least = std::min(least, std::log2(rho));
  }
  return least;
}

}  // namespace glint
