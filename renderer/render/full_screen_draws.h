#pragma once
// The frame's draws of one triangle over a band (shaders/resolve.vert): the MSAA resolve and the clear of the
// multisample colour and albedo as a draw (docs/dev/architecture.md, "MSAA resolve", "MSAA in bands"). Their
// programs are built on first use, one per key, and kept from frame to frame.
#include <cstdint>
#include <unordered_map>

#include "renderer/gl/objects.h"
#include "renderer/gl/program.h"
#include "renderer/gl/state.h"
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
  // The bound multisample storage's colour to `clear_color` and its albedo, where it has one, to zeros, over the
  // viewport the caller set, which covers the storage; the depth is left alone (shaders/clear.frag). Depth test off,
  // blending off, every colour mask on.
  void clear_multisampled(const RenderTarget& target, const float (&clear_color)[4]);

 private:
  void draw_triangle();

  const gl::Api& api_;
  gl::State& state_;
  std::unordered_map<std::uint64_t, gl::Program> resolve_programs_;  // by samples and attachments
  gl::Program clear_programs_[2];                                    // without the albedo, and with
  gl::VertexArray vertex_array_;  // empty: the triangle's corners come from gl_VertexID, a core profile needs one
};

// Whether the multisample storage of `precision` is cleared by FullScreenDraws::clear_multisampled: a colour texel
// wider than 8 bytes (rgba32f), which llvmpipe clears with a memcpy call per sample. rgba8 and rgba16f keep the GL's
// clear, which llvmpipe does with wide stores, and the sRGB encoding of rgba8 stays the clear's.
bool clears_by_drawing(Precision precision);

}  // namespace glint
