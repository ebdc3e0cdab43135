#pragma once
// A frame's ground-truth pass attachments (docs/dev/architecture.md, "Passes") as the renderer reads them back: held at
// the drawn size while the bands are read, then turned into the passes asked for at the image's size, in scene units
// and world space (shading/pass_samples.h).
#include <array>
#include <cstdint>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/gl/gl_api.h"
#include "renderer/image/pass_layers.h"
#include "renderer/render/attachments.h"
#include "renderer/render/frame_plan.h"
#include "renderer/render/render_target.h"

namespace glint {

class PassReadback {
 public:
  // Room for `view`'s pass attachments, all zeros (their background, which rows outside the drawn area keep); none
  // where the view has none.
  void start_frame(const FrameView& view);
  // Every pass attachment of the bound draw framebuffer to its background: nothing (zeros).
  static void clear(const gl::Api& api, const RenderTarget& render_target);
  // The pass attachments' GL rows [0, rows) of `render_target.resolved` (bound for reading) into their rows
  // [first_row, first_row + rows), counted from the bottom.
  void read_rows(const gl::Api& api, const RenderTarget& render_target, int first_row, int rows);
  // The passes `settings` ask for, from what was read, into `out` (whose buffers are reused where they fit).
  void assemble(const RenderSettings& settings, const FrameView& view, FramePasses& out) const;

 private:
  // Four floats a pixel (two for the UV), four uint32 for the IDs, top row first; empty where not allocated.
  struct Raw {
    int width = 0, height = 0;
    std::array<std::vector<float>, attachment_count> floats;
    std::vector<std::uint32_t> ids;
  };
  static int components(int attachment) { return static_cast<Attachment>(attachment) == Attachment::uv ? 2 : 4; }
  Raw raw_;
};

}  // namespace glint
