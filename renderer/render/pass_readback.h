#pragma once
// A frame's ground-truth pass attachments (docs/dev/architecture.md, "Passes") as the renderer reads them back: held at
// the drawn size while the bands are read, then turned into the passes asked for at the image's size, in scene units
// and world space (shading/pass_samples.h).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/gl/gl_api.h"
#include "renderer/image/pass_layers.h"
#include "renderer/render/attachments.h"
#include "renderer/render/covered_pixels.h"
#include "renderer/render/frame_plan.h"
#include "renderer/render/render_target.h"
#include "renderer/shading/pass_samples.h"

namespace glint {

class PassReadback {
 public:
  // Room for `view`'s pass attachments, the GL rows outside `area` (which no band reads back) zeros, their
  // background; `out` made ready for the passes `settings` ask for at the image's size (its buffers reused where
  // they fit), filled by finish_frame. Nothing where no pass is asked for.
  void start_frame(const RenderSettings& settings, const FrameView& view, const PixelRect& area, FramePasses& out);
  // The pass attachments of the bound draw framebuffer that are in `which` to their background: nothing (zeros).
  static void clear(const gl::Api& api, const RenderTarget& render_target, AttachmentSet which);
  // The pass attachments' GL rows [0, rows) of `render_target.resolved` (bound for reading) into their rows
  // [first_row, first_row + rows), counted from the bottom as the GL counts them.
  void read_rows(const gl::Api& api, const RenderTarget& render_target, int first_row, int rows);
  // The passes from what was read, into start_frame's `out`.
  void finish_frame();

 private:
  // The passes' image rows [first_y, last_y), top row first, from what was read: each unfiltered pass from one
  // sub-pixel of every ssaa x ssaa block, the albedo and coverage as the block's mean.
  void assemble_rows(int first_y, int last_y);

  // Four floats a pixel (two for the UV), four uint32 for the IDs, bottom row first as the GL reads them; empty
  // where not allocated.
  struct Raw {
    int width = 0, height = 0;
    std::array<std::vector<float>, attachment_count> floats;
    std::vector<std::uint32_t> ids;
  };
  static int components(int attachment) { return static_cast<Attachment>(attachment) == Attachment::uv ? 2 : 4; }
  Raw raw_;
  // The frame being read: its passes, their writer, its attachments and supersampling.
  FramePasses* out_ = nullptr;
  std::optional<PassWriter> writer_;
  AttachmentSet attachments_ = color_only;
  int ssaa_ = 1;
};

}  // namespace glint
