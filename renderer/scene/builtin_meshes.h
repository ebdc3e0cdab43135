#pragma once
// The built-in meshes of JSON scenes (docs/scenes.md, "`meshes`"). All are indexed triangle lists wound
// counter-clockwise seen from outside (OpenGL's default front face). Names and source paths are left empty: the loader
// sets them.
#include "renderer/scene/scene.h"

namespace glint {

inline constexpr int min_sphere_segments = 3;
inline constexpr int max_sphere_segments = 4096;
inline constexpr int default_sphere_segments = 64;

// The tutorial's cube (tomdalling's opengl-series; docs/dev/shading.md, "The tutorial"): [-1,1]^3, 24 vertices (4 per
// face) with face normals and the tutorial's per-face UVs, each face covering (0,0)..(1,1); 36 indices.
Mesh make_cube();

// The square [-1,1]^2 in the XY plane at z = 0, normal +z, UV (0,0) at (-1,-1) and (1,1) at (1,1).
Mesh make_plane();

// Radius 1 at the origin, poles on the y axis, smooth normals. `segments` slices around y (u) and
// max(2, segments/2) rings from the south pole (v = 0) to the north pole (v = 1); the seam (u = 0 and 1) lies
// on -z, so u = 0.5 faces +z. Each pole is split into one vertex per slice so no triangle is degenerate.
// Precondition: min_sphere_segments <= segments <= max_sphere_segments.
Mesh make_sphere(int segments);

}  // namespace glint
