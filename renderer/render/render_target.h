#pragma once
// The off-screen framebuffer a Renderer draws a frame into, made for the frame's size, precision, samples and band
// layout and kept while the next frame wants the same (docs/dev/architecture.md, "MSAA in bands").
#include <array>
#include <cstdint>
#include <memory>

#include "renderer/base/settings.h"
#include "renderer/gl/objects.h"
#include "renderer/gl/state.h"
#include "renderer/render/attachments.h"

namespace glint {

// The internal format of attachment `index` (the colour's at `precision`; every pass float32 or uint32).
GLenum attachment_format(int index, Precision precision);

// The off-screen framebuffer of one size, precision and sample count. With MSAA, `multisampled` is drawn
// into band by band, each band resolved into `resolved`, which holds one band too, and read back from there;
// without it `resolved` is the whole frame, drawn into directly, and no MSAA storage exists at all. With MSAA the
// point-sampled passes (attachments.h) are in `resolved` only, drawn there by their own single-sample draw, which
// has its own depth, `resolved_depth`.
struct RenderTarget {
  int width = 0, height = 0;
  int requested_samples = 1;  // the cache key
  int samples = 1;            // what the GL allocated (GL_TEXTURE_SAMPLES)
  int band_rows = 0;          // rows of the multisample storage: the frame is drawn in bands of this height
  int storage_width = 0;      // columns of the multisample storage: those of the pixels the geometry reaches
  Precision precision = Precision::rgba32f;
  AttachmentSet attachments = color_only;  // in `resolved`; `multisampled` holds multisampled_part(attachments)
  gl::Framebuffer multisampled, resolved;
  // Textures, so that glint's own resolve program reads their samples; by attachment index, none where not allocated.
  std::array<gl::Texture, attachment_count> multisampled_color;
  std::array<gl::Renderbuffer, attachment_count> resolved_color;
  gl::Renderbuffer multisampled_depth, resolved_depth;
};

// The framebuffer colour format of a precision: rgba8 is sRGB-encoded by the GL as it blends (docs/dev/numerics.md).
GLenum color_format(Precision precision);

class RenderTargets {
 public:
  // `api` and `state` are the renderer's, and outlive the targets.
  RenderTargets(const gl::Api& api, gl::State& state) : api_(api), state_(state) {}
  RenderTargets(const RenderTargets&) = delete;
  RenderTargets& operator=(const RenderTargets&) = delete;

  // The target for a frame of `width` x `height` at `precision` with `samples` MSAA samples, drawn in bands of
  // `band_rows` rows over `storage_width` columns (both the whole frame without MSAA), with `attachments`: the one kept
  // where it is that, else a new one in its place (the old storage freed first).
  RenderTarget& target_for(int width, int height, Precision precision, int samples, int band_rows, int storage_width,
                           AttachmentSet attachments = color_only);

 private:
  const gl::Api& api_;
  gl::State& state_;
  std::unique_ptr<RenderTarget> target_;
};

}  // namespace glint
