#pragma once
// The window pixels a frame's geometry can reach, from the meshes' bounding boxes, so that the multisample work
// is done only there (docs/dev/architecture.md, "MSAA only where the geometry is"); every other pixel is the
// background.
#include <glm/glm.hpp>

namespace glint {

// Pixels [x0, x1) x [y0, y1) of a viewport, in GL's rows from the bottom.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return empty() ? 0 : x1 - x0; }
  int height() const { return empty() ? 0 : y1 - y0; }
};

// Pixels more on each side than the box's projected corners span: the GL transforms in float, a line or a point
// reaches half a pixel past its vertices, and a multisample pixel is covered by its samples, not its centre.
inline constexpr int covered_pixels_margin = 2;

// The pixels of a width x height viewport that can hold a sample of the box [low, high] under clip_from_model (GL
// clip space; the viewport maps NDC [-1, 1] onto it): the corners' projected rectangle grown by
// covered_pixels_margin, within the viewport. A box in front of the eye projects inside its corners' convex hull;
// when a corner is at or behind the eye plane (w <= 0), or not finite, the whole viewport. Empty for a box whose
// corners are all outside one of the planes w = 0, x = -w, x = w, y = -w, y = w (it cannot be seen), or whose
// rectangle misses the viewport.
PixelRect pixels_reached(const glm::dvec3& low, const glm::dvec3& high, const glm::dmat4& clip_from_model, int width,
                         int height);

// The smallest rectangle holding both (an empty one adds nothing).
PixelRect united(const PixelRect& a, const PixelRect& b);

}  // namespace glint
