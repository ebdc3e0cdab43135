#include "renderer/render/pass_readback.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/shading/pass_samples.h"

namespace glint {

void PassReadback::start_frame(const RenderSettings& settings, const FrameView& view, const PixelRect& area,
                               FramePasses& out) {
  writer_.reset();
  out_ = nullptr;
  attachments_ = view.attachments;
  ssaa_ = view.ssaa;
  if (!settings.frame.passes.empty()) {
    out.reuse_for(view.width / view.ssaa, view.height / view.ssaa, settings.frame.passes);
    out_ = &out;
    writer_.emplace(out, view.view, view.unit, settings.frame.normal_space,
                    settings.frame.depth_background.value_or(std::numeric_limits<double>::infinity()));
  }
  raw_.width = view.width;
  raw_.height = view.height;
  const std::size_t pixels = static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height);
  // The last frame's buffers are drawn over where they are the same size, neither allocated nor filled: a fresh one
  // costs its page faults, which were most of a frame with every pass (docs/passes.md, "Cost"). Only the rows outside
  // `area`, which no band reads back, are set to the background. Those no pass of this frame needs go.
  const auto outside_area = [&](auto& values, std::size_t per_pixel) {
    const std::size_t row_values = static_cast<std::size_t>(view.width) * per_pixel;
    const auto first = static_cast<std::size_t>(std::clamp(area.y0, 0, view.height));
    const auto last = static_cast<std::size_t>(std::clamp(area.y1, area.y0, view.height));
    std::fill(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(first * row_values), 0);
    std::fill(values.begin() + static_cast<std::ptrdiff_t>(last * row_values), values.end(), 0);
  };
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    const bool wanted = has_attachment(view.attachments, attachment);
    const auto per_pixel = static_cast<std::size_t>(components(i));
    if (attachment == Attachment::ids) {
      if (wanted) {
        raw_.ids.resize(pixels * per_pixel);
        outside_area(raw_.ids, per_pixel);
      } else {
        raw_.ids = {};
      }
    } else {
      std::vector<float>& floats = raw_.floats[static_cast<std::size_t>(i)];
      if (wanted) {
        floats.resize(pixels * per_pixel);
        outside_area(floats, per_pixel);
      } else {
        floats = {};
      }
    }
  }
}

// The pass attachments' GL rows [0, rows) of `resolved` into their GL rows [first_row, first_row + rows) of the
// readback, as the GL orders them (bottom first): assemble turns them the right way up as it reads them.
void PassReadback::read_rows(const gl::Api& api, const RenderTarget& render_target, int first_row, int rows) {
  const int width = render_target.width;
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    if (!has_attachment(render_target.attachments, attachment)) continue;
    api.ReadBuffer(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i));
    const std::size_t row_values = static_cast<std::size_t>(width) * static_cast<std::size_t>(components(i));
    const std::size_t offset = row_values * static_cast<std::size_t>(first_row);
    if (attachment == Attachment::ids) {
      api.ReadPixels(0, 0, width, rows, GL_RGBA_INTEGER, GL_UNSIGNED_INT, raw_.ids.data() + offset);
    } else {
      api.ReadPixels(0, 0, width, rows, attachment == Attachment::uv ? GL_RG : GL_RGBA, GL_FLOAT,
                     raw_.floats[static_cast<std::size_t>(i)].data() + offset);
    }
  }
  api.ReadBuffer(GL_COLOR_ATTACHMENT0);
  const GLenum error = api.GetError();
  if (error != GL_NO_ERROR) throw BackendError(fmt::format("GL error 0x{:x} while reading the passes", error));
}

void PassReadback::finish_frame() {
  if (out_) assemble_rows(0, out_->height);
}

void PassReadback::clear(const gl::Api& api, const RenderTarget& render_target, AttachmentSet which) {
  static constexpr GLfloat no_surface[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  static constexpr GLuint no_ids[4] = {0u, 0u, 0u, 0u};
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    if (!has_attachment(render_target.attachments & which, attachment)) continue;
    if (attachment == Attachment::ids) {
      api.ClearBufferuiv(GL_COLOR, i, no_ids);
    } else {
      api.ClearBufferfv(GL_COLOR, i, no_surface);
    }
  }
}

// Each unfiltered pass from one sub-pixel of every ssaa x ssaa block (the one whose centre is nearest the pixel's, as
// pass_sample_offset says), the albedo and coverage as the block's mean, as the colour is filtered (docs/passes.md,
// "Edges").
void PassReadback::assemble_rows(int first_y, int last_y) {
  const int s = ssaa_;
  const int width = out_->width, height = out_->height;
  const PassWriter& writer = *writer_;
  const auto& floats = raw_.floats;
  const auto at = [&](int attachment, std::size_t pixel) {
    return floats[static_cast<std::size_t>(attachment)].data() +
           pixel * static_cast<std::size_t>(components(attachment));
  };
  const AttachmentSet attachments = attachments_;
  const bool geometry = has_attachment(attachments, Attachment::geometry);
  const auto drawn_width = static_cast<std::size_t>(raw_.width);
  const auto row_of = [&](Attachment attachment, std::size_t first) {
    return has_attachment(attachments, attachment) ? at(static_cast<int>(attachment), first) : nullptr;
  };
  for (int y = first_y; y < last_y; ++y) {
    const std::size_t row_start = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    if (writer.wants_samples()) {
      // The sub-pixel s / 2 from the left and from the bottom: GL row (height - 1 - y) * s + s / 2 of the readback.
      const std::size_t first =
          static_cast<std::size_t>((height - 1 - y) * s + s / 2) * drawn_width + static_cast<std::size_t>(s / 2);
      PassRowSource source;
      source.geometry = geometry ? at(static_cast<int>(Attachment::geometry), first) : nullptr;
      source.normal = row_of(Attachment::normal, first);
      source.geometric_normal = row_of(Attachment::geometric_normal, first);
      source.uv = row_of(Attachment::uv, first);
      source.ids = has_attachment(attachments, Attachment::ids) ? raw_.ids.data() + first * 4 : nullptr;
      source.step = static_cast<std::size_t>(s);
      writer.write_row(row_start, static_cast<std::size_t>(width), source);
    }
    if (!writer.wants_albedo_or_coverage()) continue;
    for (int x = 0; x < width; ++x) {
      glm::dvec4 sum(0.0);
      for (int sy = 0; sy < s; ++sy) {
        for (int sx = 0; sx < s; ++sx) {
          const float* a = at(
              static_cast<int>(Attachment::albedo),
              static_cast<std::size_t>((height - 1 - y) * s + sy) * drawn_width + static_cast<std::size_t>(x * s + sx));
          sum += glm::dvec4(a[0], a[1], a[2], a[3]);
        }
      }
      writer.write_albedo_coverage(row_start + static_cast<std::size_t>(x), sum / static_cast<double>(s * s));
    }
  }
}

}  // namespace glint
