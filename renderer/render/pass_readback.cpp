#include "renderer/render/pass_readback.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/shading/pass_samples.h"

namespace glint {

void PassReadback::start_frame(const FrameView& view) {
  raw_.width = view.width;
  raw_.height = view.height;
  const std::size_t pixels = static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height);
  // The last frame's buffers are filled again where they are the same size: a fresh one costs its page faults, which
  // were most of a frame with every pass (docs/passes.md, "Cost"). Those no pass of this frame needs go.
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    const bool wanted = has_attachment(view.attachments, attachment);
    if (attachment == Attachment::ids) {
      if (wanted) {
        raw_.ids.assign(pixels * 4, 0u);
      } else {
        raw_.ids = {};
      }
    } else {
      std::vector<float>& floats = raw_.floats[static_cast<std::size_t>(i)];
      if (wanted) {
        floats.assign(pixels * static_cast<std::size_t>(components(i)), 0.0f);
      } else {
        floats = {};
      }
    }
  }
}

// The pass attachments' GL rows [0, rows) of `resolved` into their rows [first_row, first_row + rows) of the readback,
// turned the right way up as read_rows turns the colour's.
void PassReadback::read_rows(const gl::Api& api, const RenderTarget& render_target, int first_row, int rows) {
  const int width = render_target.width;
  const int top_row = raw_.height - first_row - rows;
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    if (!has_attachment(render_target.attachments, attachment)) continue;
    api.ReadBuffer(static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i));
    const auto per_pixel = static_cast<std::size_t>(components(i));
    const std::size_t row_values = static_cast<std::size_t>(width) * per_pixel;
    const auto flip = [&](auto* destination) {
      for (int top = 0, bottom = rows - 1; top < bottom; ++top, --bottom) {
        std::swap_ranges(destination + row_values * static_cast<std::size_t>(top),
                         destination + row_values * static_cast<std::size_t>(top + 1),
                         destination + row_values * static_cast<std::size_t>(bottom));
      }
    };
    if (attachment == Attachment::ids) {
      std::uint32_t* destination = raw_.ids.data() + row_values * static_cast<std::size_t>(top_row);
      api.ReadPixels(0, 0, width, rows, GL_RGBA_INTEGER, GL_UNSIGNED_INT, destination);
      flip(destination);
    } else {
      float* destination =
          raw_.floats[static_cast<std::size_t>(i)].data() + row_values * static_cast<std::size_t>(top_row);
      api.ReadPixels(0, 0, width, rows, attachment == Attachment::uv ? GL_RG : GL_RGBA, GL_FLOAT, destination);
      flip(destination);
    }
  }
  api.ReadBuffer(GL_COLOR_ATTACHMENT0);
  const GLenum error = api.GetError();
  if (error != GL_NO_ERROR) throw BackendError(fmt::format("GL error 0x{:x} while reading the passes", error));
}

// Every pass attachment of the bound draw framebuffer to its background: nothing (zeros).
void PassReadback::clear(const gl::Api& api, const RenderTarget& render_target) {
  static constexpr GLfloat no_surface[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  static constexpr GLuint no_ids[4] = {0u, 0u, 0u, 0u};
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    if (!has_attachment(render_target.attachments, attachment)) continue;
    if (attachment == Attachment::ids) {
      api.ClearBufferuiv(GL_COLOR, i, no_ids);
    } else {
      api.ClearBufferfv(GL_COLOR, i, no_surface);
    }
  }
}

// The passes asked for at the image's size from the readback at the drawn size: each unfiltered pass from one
// sub-pixel of every ssaa x ssaa block (the one whose centre is nearest the pixel's, as pass_sample_offset says), the
// albedo and coverage as the block's mean, as the colour is filtered (docs/passes.md, "Edges").
void PassReadback::assemble(const RenderSettings& settings, const FrameView& view, FramePasses& out) const {
  const int s = view.ssaa;
  const int width = view.width / s, height = view.height / s;
  out.reset(width, height, settings.frame.passes,
            settings.frame.depth_background.value_or(std::numeric_limits<double>::infinity()));
  PassWriter writer(out, view.view, view.unit, settings.frame.normal_space);
  const auto& floats = raw_.floats;
  const auto at = [&](int attachment, std::size_t pixel) {
    return floats[static_cast<std::size_t>(attachment)].data() +
           pixel * static_cast<std::size_t>(components(attachment));
  };
  const bool geometry = has_attachment(view.attachments, Attachment::geometry);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t pixel =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      if (writer.wants_samples()) {
        // The sub-pixel s / 2 from the left and from the bottom (GL's rows), s - 1 - s / 2 from the top.
        const std::size_t drawn =
            static_cast<std::size_t>(y * s + (s - 1 - s / 2)) * static_cast<std::size_t>(view.width) +
            static_cast<std::size_t>(x * s + s / 2);
        PassSample sample;
        if (geometry) {
          const float* g = at(static_cast<int>(Attachment::geometry), drawn);
          sample.covered = g[3] > 0.5f;
          sample.view_position = glm::dvec3(g[0], g[1], g[2]);
        } else {
          sample.covered = true;  // every other pass's background is the zeros the GL cleared it to
        }
        if (has_attachment(view.attachments, Attachment::normal)) {
          const float* n = at(static_cast<int>(Attachment::normal), drawn);
          sample.normal = glm::dvec3(n[0], n[1], n[2]);
        }
        if (has_attachment(view.attachments, Attachment::geometric_normal)) {
          const float* n = at(static_cast<int>(Attachment::geometric_normal), drawn);
          sample.geometric_normal = glm::dvec3(n[0], n[1], n[2]);
        }
        if (has_attachment(view.attachments, Attachment::uv)) {
          const float* uv = at(static_cast<int>(Attachment::uv), drawn);
          sample.uv = glm::dvec2(uv[0], uv[1]);
        }
        if (has_attachment(view.attachments, Attachment::ids)) {
          const std::uint32_t* ids = raw_.ids.data() + drawn * 4;
          sample.instance_id = ids[0];
          sample.material_id = ids[1];
          sample.mesh_id = ids[2];
        }
        writer.write(pixel, sample);
      }
      if (writer.wants_albedo_or_coverage()) {
        glm::dvec4 sum(0.0);
        for (int sy = 0; sy < s; ++sy) {
          for (int sx = 0; sx < s; ++sx) {
            const float* a = at(static_cast<int>(Attachment::albedo),
                                static_cast<std::size_t>(y * s + sy) * static_cast<std::size_t>(view.width) +
                                    static_cast<std::size_t>(x * s + sx));
            sum += glm::dvec4(a[0], a[1], a[2], a[3]);
          }
        }
        writer.write_albedo_coverage(pixel, sum / static_cast<double>(s * s));
      }
    }
  }
}

}  // namespace glint
