#include "renderer/render/frame_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/gl/shader_features.h"
#include "renderer/shading/view_space.h"

namespace glint {
namespace {

// The band size trades two costs measured on llvmpipe (docs/dev/architecture.md, "MSAA in bands"): fresh multisample
// storage costs ~2 ms per MiB to fault in; each band draws every instance again, ~43 ns a triangle plus ~0.1 ms.
// For M MiB of storage in all and T triangles, f b + (M / b)(c T + o) is least at b = sqrt(M (c T + o) / f):
// 1.4 MiB for a few triangles at 800x600 4x RGBA32F, 5 MiB at 30k, 9 MiB at 100k.
constexpr double fault_ms_per_mib = 2.0;
constexpr double redraw_ms_per_triangle = 43e-6;
constexpr double ms_per_band = 0.1;
constexpr double smallest_band_mib = 1.0;
constexpr double largest_band_mib = 6.0;  // a bound on the memory, whatever the model says

std::size_t cheapest_band_bytes(std::size_t frame_bytes, std::size_t triangles) {
  const double frame_mib = static_cast<double>(frame_bytes) / (1 << 20);
  const double redraw_ms = redraw_ms_per_triangle * static_cast<double>(triangles) + ms_per_band;
  const double band_mib =
      std::clamp(std::sqrt(frame_mib * redraw_ms / fault_ms_per_mib), smallest_band_mib, largest_band_mib);
  return static_cast<std::size_t>(band_mib * (1 << 20));
}

}  // namespace

int most_samples(const GlInfo& info) {
  // Every attachment of a framebuffer holds the same number of samples, or it is incomplete.
  const auto limit = [](int value) { return value > 0 ? value : std::numeric_limits<int>::max(); };
  const int most = std::min(limit(info.max_samples), limit(info.max_color_texture_samples));
  return std::max(1, most == std::numeric_limits<int>::max() ? 1 : most);
}

FrameView frame_view(const Scene& scene, const RenderSettings& settings, const GlInfo& info) {
  FrameView view;
  view.ssaa = settings.frame.ssaa;
  const auto [width, height] = frame_size(scene.image, settings.frame);
  const int limit = std::min({info.max_renderbuffer_size, info.max_viewport_width, info.max_viewport_height});
  if (static_cast<long long>(width) * view.ssaa > limit || static_cast<long long>(height) * view.ssaa > limit) {
    throw BackendError(fmt::format("image {}x{}{} exceeds this GL's limit of {} pixels per side ({})", width, height,
                                   view.ssaa > 1 ? fmt::format(" at --ssaa {}", view.ssaa) : "", limit, info.renderer),
                       view.ssaa > 1 ? "lower --ssaa, or render smaller" : "render smaller, or tile the image");
  }
  // Supersampled, the GL renders the frame ssaa times larger; the camera and its aspect are the same.
  view.width = width * view.ssaa;
  view.height = height * view.ssaa;
  for (LightType type : {LightType::point, LightType::directional, LightType::spot}) {
    const auto count = std::count_if(scene.lights.begin(), scene.lights.end(),
                                     [type](const Light& light) { return light.type == type; });
    if (count > max_lights_per_type) {
      throw InputError(scene.file, "/lights",
                       fmt::format("{} lights of one type; glint supports at most {}", count, max_lights_per_type));
    }
  }
  view.attachments = pass_attachments(settings.frame.passes);
  view.samples = settings.frame.msaa > 1 ? std::min(settings.frame.msaa, most_samples(info)) : 1;
  view.sampling.lod_bias = static_cast<float>(settings.frame.texture_lod_bias);
  view.sampling.filter = settings.frame.texture_filter;
  view.vertex_lighting = settings.frame.lighting == Lighting::vertex;
  view.skip_texture_levels = settings.frame.skip_unsampled_texture_levels;
  view.depth = info.clip_control ? DepthConvention::reversed_zero_to_one : DepthConvention::standard;
  const FrameCamera camera = frame_camera(scene, settings.camera, static_cast<double>(view.width) / view.height);
  view.unit = camera.unit;
  view.view = camera.view;
  view.projection = projection_matrix(camera.camera, camera.aspect, view.depth);
  return view;
}

std::size_t color_bytes(Precision precision) {
  return sample_bytes(precision, color_only);
}

int band_rows_for(int width, int height, int samples, Precision precision, std::size_t triangles,
                  std::size_t band_bytes, AttachmentSet attachments) {
  if (samples <= 1 || triangles > banding_triangle_limit) return height;
  const std::size_t row_bytes =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(samples) * (sample_bytes(precision, attachments) + 4);
  const std::size_t chosen =
      band_bytes ? band_bytes : cheapest_band_bytes(row_bytes * static_cast<std::size_t>(height), triangles);
  const auto rows_that_fit = static_cast<int>(std::max<std::size_t>(1, chosen / row_bytes));
  if (rows_that_fit >= height) return height;
  const int bands = (height + rows_that_fit - 1) / rows_that_fit;
  return (height + bands - 1) / bands;
}

BandLayout band_layout(PixelRect reached, const FrameView& view, const FrameSettings& frame, std::size_t triangles) {
  BandLayout layout;
  layout.area = PixelRect{0, 0, view.width, view.height};
  if (view.samples <= 1) {
    layout.band_rows = view.height;
    layout.bands = 1;
    return layout;
  }
  if (frame.multisample_only_where_drawn) {
    layout.area = reached;
  }
  if (layout.area.empty()) {
    layout.band_rows = 1;  // storage of one row; nothing is drawn
    return layout;
  }
  layout.band_rows = band_rows_for(layout.area.width(), layout.area.height(), view.samples, frame.precision, triangles,
                                   frame.multisample_band_bytes, multisampled_part(pass_attachments(frame.passes)));
  layout.bands = (layout.area.height() + layout.band_rows - 1) / layout.band_rows;
  return layout;
}

}  // namespace glint
