#pragma once
// The plan of one GL frame, decided from the scene and the settings before any GL call (docs/dev/architecture.md,
// "MSAA in bands"): its size and samples within what the GL offers, its camera, how it samples textures, and the
// bands its multisample storage is drawn in. Pure: unit-tested without a context
// (tests/unit/render/frame_plan_test.cpp).
#include <cstddef>
#include <glm/glm.hpp>
#include <optional>

#include "renderer/base/settings.h"
#include "renderer/gl/gl_info.h"
#include "renderer/render/attachments.h"
#include "renderer/render/covered_pixels.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/scene.h"

namespace glint {

// How a frame samples its textures: the level-of-detail bias and --texture-filter.
struct TextureSampling {
  float lod_bias = 0.0f;  // added to every minified texture's level of detail
  std::optional<TextureFilter> filter;
};

// What the GL draws for one frame: `width` x `height` is the drawn size (the image's times ssaa), `view` and
// `projection` the camera's in view-space units of `unit`.
struct FrameView {
  int width = 0, height = 0;
  int samples = 1;  // MSAA samples to ask for: the settings' within the GL's maximum
  DepthConvention depth = DepthConvention::standard;
  double unit = 1.0;  // view_space_unit of the camera
  int ssaa = 1;       // the final image is width / ssaa x height / ssaa
  TextureSampling sampling;
  bool vertex_lighting = false;            // --lighting vertex: every lit variant gets ShaderFeature::vertex_lighting
  bool skip_texture_levels = true;         // FrameSettings::skip_unsampled_texture_levels
  AttachmentSet attachments = color_only;  // the colour, and what the passes asked for need
  glm::dmat4 view{1.0}, projection{1.0};
};

// The frame `settings` ask of `scene` on a GL that offers `info`: BackendError (exit 4) for an image larger than
// the GL draws, InputError (exit 3) for more lights of one type than a program holds; MSAA samples within the GL's.
FrameView frame_view(const Scene& scene, const RenderSettings& settings, const GlInfo& info);
// The most MSAA samples a frame can have on the GL `info` describes: GL_MAX_SAMPLES, lowered by what its multisample
// colour textures allow (the colour's and the albedo's); 1 where none is known. The passes never lower it: those
// that are not filtered are drawn single-sample (attachments.h).
int most_samples(const GlInfo& info);

// MSAA in bands (docs/dev/architecture.md, "MSAA in bands"): multisample colour and depth are allocated for a band of
// rows of at most FrameSettings::multisample_band_bytes, and the frame is drawn and resolved band by band, each
// band drawing every instance again. Above this many triangles, drawing the geometry again costs more than the
// memory saves.
constexpr std::size_t banding_triangle_limit = 200000;

// Where a frame's multisample bands go (docs/dev/architecture.md, "MSAA only where the geometry is"): over `area`
// only, the pixels the geometry can reach, in `bands` bands of `band_rows` rows from its bottom row up; every
// other pixel is the background. Without MSAA, one band over the whole frame.
struct BandLayout {
  PixelRect area;
  int band_rows = 0;
  int bands = 0;
};

// Bytes per pixel of a colour sample at `precision`.
std::size_t color_bytes(Precision precision);

// The rows of each band over `height` rows of `width` columns with `samples` samples of `attachments`: equal bands of
// at most band_bytes each (0: the cheapest size for `triangles`, below), or the whole height without MSAA or above
// banding_triangle_limit triangles.
int band_rows_for(int width, int height, int samples, Precision precision, std::size_t triangles,
                  std::size_t band_bytes, AttachmentSet attachments = color_only);

// The bands of `view`: over `reached` (the pixels the draws can cover, covered_pixels.h) where
// frame.multisample_only_where_drawn, else over the whole frame; one band of the whole frame without MSAA.
BandLayout band_layout(PixelRect reached, const FrameView& view, const FrameSettings& frame, std::size_t triangles);

}  // namespace glint
