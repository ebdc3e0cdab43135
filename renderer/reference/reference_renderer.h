#pragma once
// The reference engine (docs/dev/reference.md): the same Scene and settings as the GL engine, rendered on the CPU in
// double precision by casting rays through a BVH of the scene's triangles, with S x S samples per pixel at the
// centres of an S x S grid of sub-pixels (S = 1: the pixel centre, where the GL engine evaluates a pixel) and the
// very equations of docs/dev/shading.md, "The Phong model". It is the ground truth that glint's quality settings are
// measured against; it shares the lights and camera (shading/view_space.h) and the decoded textures
// (shading/texture_decode.h) with the GL engine, none of its GL code.
#include <cstddef>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/image/image.h"
#include "renderer/image/pass_layers.h"
#include "renderer/scene/scene.h"

namespace glint {

struct ReferenceStats {
  int width = 0, height = 0;
  int samples_per_axis = 1;
  bool jittered = false;
  unsigned threads = 1;
  std::size_t triangles = 0;    // in the BVH
  double build_ms = 0.0;        // textures decoded, triangles transformed, BVH built
  double trace_ms = 0.0;        // every sample traced and shaded
  bool anything_drawn = false;  // the first sample of some pixel met a surface
  // What the engine left out, one line each: points and lines, which have no area to hit.
  std::vector<std::string> warnings;
};

// What the first sample of each pixel (its centre at S = 1) met first: an instance and the unit geometric normal of
// its triangle, or nothing. Tests tell a surface's interior from its edges with it.
struct ReferenceSurface {
  static constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::size_t instance = none;  // index into Scene::instances
  glm::dvec3 face_normal{0.0};  // in view space
};

// The engine's result before it is rounded to float: premultiplied linear RGBA, top row first.
struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<glm::dvec4> pixels;
  std::vector<ReferenceSurface> surfaces;  // per pixel
  FramePasses passes;                      // settings.frame.passes (docs/passes.md), in double, rounded to float
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
  const glm::dvec4& at(int x, int y) const { return pixels[index(x, y)]; }
  const ReferenceSurface& surface_at(int x, int y) const { return surfaces[index(x, y)]; }
};

// The pixels near a geometric edge: those with, within `radius` pixels (a square), a pixel whose first sample met
// another instance, nothing, or a face turned by more than `crease_degrees` (a smooth mesh's facets meet at a few
// degrees; a cube's faces at 90). The rest is the interior, where only shading and texture filtering err.
std::vector<bool> edge_pixels(const ReferenceImage& image, int radius = 1, double crease_degrees = 10.0);

// Renders a validated scene. FrameSettings' width, height, background, transparent, texture_lod_bias,
// reference_samples and reference_jitter apply; msaa, ssaa and precision are the GL engine's and are ignored.
// `progress`, when given, is called from the calling thread with the share of rows done, [0, 1], a few times a
// second. Throws InputError for textures that cannot be decoded.
ReferenceImage render_reference_exact(const Scene& scene, const RenderSettings& settings,
                                      ReferenceStats* stats = nullptr,
                                      const std::function<void(double)>& progress = {});
// `exact` rounded to the float Image every encoder takes.
Image rounded_image(const ReferenceImage& exact);

// render_reference_exact, rounded.
Image render_reference(const Scene& scene, const RenderSettings& settings, ReferenceStats* stats = nullptr,
                       const std::function<void(double)>& progress = {});

}  // namespace glint
