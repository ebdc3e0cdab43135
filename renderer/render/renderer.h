#pragma once
// The Renderer: one GL context that renders any number of frames, keeping compiled programs, uploaded
// meshes and textures in caches keyed by content (batch rendering and turntables build on this).
// Data flow: validated Scene + RenderSettings -> GPU resources -> frame -> linear float Image.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/gl/gl_info.h"
#include "renderer/gl/shader_features.h"
#include "renderer/image/image.h"
#include "renderer/image/pass_layers.h"
#include "renderer/render/frame_stats.h"
#include "renderer/render/prepared_scene.h"
#include "renderer/scene/scene.h"

namespace glint {

class Renderer {
 public:
  // Creates the GL context; throws BackendError (exit 4) when no back-end works.
  Renderer(BackendKind backend, int device);
  // An explicit device is that EGL device or nothing (BackendSettings::device).
  explicit Renderer(const BackendSettings& backend)
      : Renderer(backend.device && backend.kind == BackendKind::automatic ? BackendKind::egl_device : backend.kind,
                 backend.device.value_or(0)) {}
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const GlInfo& gl_info() const;

  // Renders one frame of a validated scene. With Precision::rgba8 the GPU encodes to sRGB and the returned
  // Image holds the exact decoding of those 8-bit values. Throws BackendError for sizes beyond the GL limits
  // and InputError for textures that cannot be decoded.
  Image render(const PreparedScene& prepared, const RenderSettings& settings, FrameStats* stats = nullptr);
  // The same, telling `rows_final` each time more of the frame's rows are final, top row first, so that an encoder
  // can work on them while later rows are drawn (docs/dev/architecture.md, "Encoding while drawing"). It is called on
  // this thread with the frame being drawn, whose buffer (frame.rgba.data()) the returned Image keeps, and the
  // number of its rows from the top that will not change again; the last call has them all. Not called with
  // supersampling, whose rows are final only once the whole frame is filtered down. When the render throws, it is
  // called with frame_abandoned before the frame's buffer is freed: stop reading it before returning.
  using RowsFinal = std::function<void(const Image& frame, int final_rows)>;
  static constexpr int frame_abandoned = -1;
  Image render(const PreparedScene& prepared, const RenderSettings& settings, FrameStats* stats,
               const RowsFinal& rows_final);
  // The same for a scene rendered once: prepares it first.
  Image render(const Scene& scene, const RenderSettings& settings, FrameStats* stats = nullptr);

  // The ground-truth passes (docs/passes.md) of the last frame rendered, settings.frame.passes of them at the image's
  // size, moved out: empty when none were asked for, or once taken.
  FramePasses take_passes();

  // Gives back a frame the caller is done with (nothing may read its buffer any more): the next render of the same
  // size draws into that buffer instead of allocating and zeroing a new one, ~8 MB at 800x600 (a batch's frame
  // loop; docs/dev/architecture.md, "Frame loop"). One is kept. Not thread-safe, as render is not.
  void recycle(Image&& finished);
  // The same for a frame's passes (take_passes): the next frame's are drawn into their buffers.
  void recycle(FramePasses&& finished);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
