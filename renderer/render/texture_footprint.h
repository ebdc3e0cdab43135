#pragma once
// How finely a frame can sample a texture: a lower bound on the level of detail over every pixel a textured mesh
// covers, from its triangles' footprint on screen (docs/dev/architecture.md, "Texture footprint"). The renderer then
// uploads no mip level finer than any pixel can sample.
#include <glm/glm.hpp>

#include "renderer/scene/scene.h"

namespace glint {

// Meshes with more triangles than this get no bound (-infinity), and so do frames with more textured triangles in
// all: the bound would cost more than it can save.
inline constexpr std::size_t footprint_triangle_limit = 100000;

// A lower bound on log2 rho over the pixels the mesh's triangles cover: rho is GL's scale factor, the longer
// column of J, the Jacobian of the mesh's UVs (set `uv_set`, after `uv_transform`) against window pixels under
// clip_from_model and a width x height viewport, and log2 rho is the unbiased level of detail. In UV units: adding
// log2 of the texture's smaller side turns it into a bound in texels. -infinity where none holds: a vertex at or
// behind the eye (w <= 0), lines or points, a triangle whose UVs collapse to a point, more than
// footprint_triangle_limit triangles. +infinity when no triangle covers any area.
double least_uv_lod(const Mesh& mesh, const glm::dmat4& clip_from_model, int width, int height, int uv_set,
                    const glm::dmat3& uv_transform);

}  // namespace glint
