#pragma once
// Camera and transform maths, all in double. Nothing here touches GL.
#include <glm/glm.hpp>
#include <limits>
#include <span>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/scene/scene.h"

namespace glint {

// Which depth range the projection targets. reversed_zero_to_one (with glClipControl(GL_LOWER_LEFT,
// GL_ZERO_TO_ONE), a D32F buffer cleared to 0 and GL_GREATER) keeps float precision where the depth values
// are small, i.e. far away; standard is the fallback for GL without clip control (docs/dev/numerics.md, "Depth").
enum class DepthConvention { reversed_zero_to_one, standard };

// The scene's camera with the command line's --look-from/--look-at/--up/--fov applied. Clip planes glint derived
// (Camera::derived_clip) are derived again for the eye it ends with, so that a camera moved away, close up or into
// the model still sees all of it.
Camera effective_camera(const Camera& camera, const CameraSettings& settings);

// Near and far planes that hold a sphere seen from `eye`: half the distance to its surface and twice the distance
// to its far side. From inside the sphere (or on it) near is 1e-4 of the far side's distance, which reversed-Z
// depth resolves (docs/dev/numerics.md, "Depth").
struct ClipPlanes {
  double near_plane;
  double far_plane;
};
ClipPlanes clip_planes_around(const glm::dvec3& eye, const glm::dvec3& center, double radius);

// view = Rx(pitch) Ry(yaw) T(-position) as in the tutorial's camera (docs/dev/shading.md, "The tutorial"), or
// lookAt(position, look_at, up).
glm::dmat4 view_matrix(const Camera& camera);

glm::dmat4 projection_matrix(const Camera& camera, double aspect, DepthConvention depth);

// The length that view space is measured in on the GPU: the power of two nearest the camera's own scale
// (sqrt(near * far) for a perspective camera, the view height for an orthographic one). The renderer divides
// the view matrix, near, far and the view height by it and multiplies attenuation by its square, in double,
// so a scene modelled in units of 1e-20 or 1e20 reaches the float pipeline at unit scale, where llvmpipe's
// flush-to-zero and float overflow cannot touch it (docs/dev/numerics.md, "Scale and position"). A power of two scales
// every float exactly: a scene near unit scale renders bit-identically to no rescale at all.
double view_space_unit(const Camera& camera);

// `camera` with near, far and the orthographic view height in units of `unit`.
Camera in_view_units(const Camera& camera, double unit);

// The normal matrix for a model-view matrix: the cofactor (adjugate transpose) of its upper 3x3, times
// sign(det) so mirrored instances keep outward normals, rescaled so its largest element is 1. Unlike
// transpose(inverse(M)) it stays exact for uniform scales from 1e-13 to 1e13 and never divides by det.
glm::dmat3 normal_matrix(const glm::dmat3& model_view);

// Whether `world` flattens what it places onto a plane, a line or a point (a determinant of zero, or of rounding
// size against its columns' lengths: a zero scale component, which glTF animations use to hide parts). A flattened
// closed mesh's two halves coincide, so each lights with its normal turned to the side it is seen from, as glTF's
// double-sided back faces do; otherwise the half that wins a depth tie would decide whether the surface is lit
// (docs/dev/numerics.md, "Normal matrix").
bool flattens(const glm::dmat4& world);

// Whether a column-major 4x4 matrix (a JSON instance's or a glTF node's) is affine: its last row 0, 0, 0, 1. A
// projective one would move vertices off the affine space the normal matrix assumes, so both loaders refuse it, at
// the matrix's pointer, with `not_affine_problem` (docs/robustness.md, "Bad and hostile files").
inline bool is_affine(std::span<const double, 16> column_major) {
  return column_major[3] == 0 && column_major[7] == 0 && column_major[11] == 0 && column_major[15] == 1;
}
inline constexpr const char* not_affine_problem =
    "must be an affine transform: elements 3, 7, 11 and 15 (the last row, column-major) must be 0, 0, 0, 1";

// The axis-aligned box around every instance's vertices in world space: what auto-framing, glTF's infinite far
// plane and --orbit centre on. Empty when nothing is drawn.
struct Bounds {
  glm::dvec3 low{std::numeric_limits<double>::infinity()};
  glm::dvec3 high{-std::numeric_limits<double>::infinity()};
  bool empty() const { return !(low.x <= high.x); }
  void add(const glm::dvec3& p) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
};
Bounds world_bounds(const Scene& scene);

// `glint render --orbit N` (docs/cli.md, "Several images from one command"): N views of `camera` turned about the axis
// along camera.up through the centre of what the scene draws (its bounding box's), at 360/N degrees apart, view 0
// being the camera itself. Each keeps the camera's distance from the centre, its height along the axis, its roll
// and where it aims relative to the centre (the point on its view ray as far from the eye as the centre is).
struct OrbitView {
  glm::dvec3 eye, target, up;
};
std::vector<OrbitView> orbit_views(const Scene& scene, const Camera& camera, int views);

// world = T(translate) R(axis, deg) S(scale), as a scene instance composes it.
glm::dmat4 compose_transform(const glm::dvec3& translate, const glm::dvec3& rotation_axis, double rotation_deg,
                             const glm::dvec3& scale);

}  // namespace glint
