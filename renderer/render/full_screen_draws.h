#pragma once
// The frame's draws of one triangle over a band (shaders/resolve.vert): the MSAA resolve and the clear of the
// multisample colour and albedo as a draw (docs/dev/architecture.md, "MSAA resolve", "MSAA in bands"). Their
// programs are built on first use, one per key, and kept from frame to frame.
#include <cstdint>
#include <unordered_map>

#include "renderer/gl/objects.h"
#include "renderer/gl/program.h"
#include "renderer/gl/state.h"
#include "renderer/render/attachments.h"
#include "renderer/render/render_target.h"

namespace glint {

class FullScreenDraws {
 public:
  // `api` and `state` are the renderer's, and outlive this.
  FullScreenDraws(const gl::Api& api, gl::State& state) : api_(api), state_(state) {}
  FullScreenDraws(const FullScreenDraws&) = delete;
  FullScreenDraws& operator=(const FullScreenDraws&) = delete;

  // Columns [first_column, first_column + columns) of rows [0, rows) of `target.resolved`, each pixel the mean of
  // its samples in the storage's columns [0, columns), the albedo's too, and zeros in the point-sampled passes
  // (shaders/resolve.frag). Depth test off; the caller has turned blending off and every colour mask on.
  void resolve(const RenderTarget& target, int rows, int first_column, int columns);
  // The bound framebuffer's attachments `attachments` (colour attachment indices, attachments.h) over the viewport
  // the caller set, which covers it: the colour to `clear_color`, every pass to zeros; the depth and every other
  // attachment left alone (shaders/clear.frag), the colour masks all on afterwards. Depth test off, blending off.
  void clear(AttachmentSet attachments, const float (&clear_color)[4]);

 private:
  void draw_triangle();

  const gl::Api& api_;
  gl::State& state_;
  std::unordered_map<std::uint64_t, gl::Program> resolve_programs_;  // by samples and attachments
  std::unordered_map<AttachmentSet, gl::Program> clear_programs_;    // by the attachments written
  gl::VertexArray vertex_array_;  // empty: the triangle's corners come from gl_VertexID, a core profile needs one
};

// Which of a band's attachments `attachments` FullScreenDraws::clear writes: those whose texels are wider than 8
// bytes, which llvmpipe clears with a memcpy call per sample (every pass but the UV; the colour at rgba32f). rgba8
// and rgba16f colour and the UV keep the GL's clear, which llvmpipe does with wide stores, and the sRGB encoding of
// rgba8 stays the clear's.
AttachmentSet cleared_by_drawing(AttachmentSet attachments, Precision precision);

}  // namespace glint
