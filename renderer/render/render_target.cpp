#include "renderer/render/render_target.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "renderer/base/errors.h"
#include "renderer/gl/program.h"

namespace glint {

GLenum color_format(Precision precision) {
  switch (precision) {
    case Precision::rgba8:
      return GL_SRGB8_ALPHA8;
    case Precision::rgba16f:
      return GL_RGBA16F;
    case Precision::rgba32f:
      return GL_RGBA32F;
  }
  return GL_RGBA32F;
}

GLenum attachment_format(int index, Precision precision) {
  switch (static_cast<Attachment>(index)) {
    case Attachment::color:
      return color_format(precision);
    case Attachment::uv:
      return GL_RG32F;
    case Attachment::ids:
      return GL_RGBA32UI;
    default:
      return GL_RGBA32F;
  }
}

RenderTarget& RenderTargets::target_for(int width, int height, Precision precision, int samples, int band_rows,
                                        int storage_width, AttachmentSet attachments) {
  if (samples <= 1) {
    band_rows = height;
    storage_width = width;
  }
  attachments |= color_only;
  if (target_ && target_->width == width && target_->height == height && target_->precision == precision &&
      target_->requested_samples == samples && target_->band_rows == band_rows &&
      target_->storage_width == storage_width && target_->attachments == attachments) {
    return *target_;
  }
  target_.reset();  // frees the old storage before allocating the new
  auto made = std::make_unique<RenderTarget>();
  made->width = width;
  made->height = height;
  made->band_rows = band_rows;
  made->storage_width = storage_width;
  made->precision = precision;
  made->attachments = attachments;
  const auto storage = [this](gl::Renderbuffer& buffer, GLenum internal_format, int sample_count, int w, int h) {
    buffer = gl::Renderbuffer(api_);
    state_.bind_renderbuffer(buffer.id());
    if (sample_count > 1) {
      api_.RenderbufferStorageMultisample(GL_RENDERBUFFER, sample_count, internal_format, w, h);
    } else {
      api_.RenderbufferStorage(GL_RENDERBUFFER, internal_format, w, h);
    }
  };
  const auto check_complete = [this] {
    const GLenum status = api_.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw BackendError(fmt::format("framebuffer incomplete (status 0x{:x})", status));
    }
  };
  // Fragment output i goes to attachment i, where there is one (framebuffer state, set once).
  const auto draw_buffers = [this](AttachmentSet attached) {
    std::array<GLenum, attachment_count> buffers{};
    for (int i = 0; i < attachment_count; ++i) {
      buffers[static_cast<std::size_t>(i)] = has_attachment(attached, static_cast<Attachment>(i))
                                                 ? static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i)
                                                 : static_cast<GLenum>(GL_NONE);
    }
    int count = attachment_count;
    while (count > 1 && buffers[static_cast<std::size_t>(count - 1)] == GL_NONE) --count;
    api_.DrawBuffers(count, buffers.data());
  };
  const auto resolved_storage = [&](int rows, const gl::Renderbuffer* depth) {
    made->resolved = gl::Framebuffer(api_);
    for (int i = 0; i < attachment_count; ++i) {
      if (has_attachment(attachments, static_cast<Attachment>(i)))
        storage(made->resolved_color[static_cast<std::size_t>(i)], attachment_format(i, precision), 1, width, rows);
    }
    state_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, made->resolved.id());
    for (int i = 0; i < attachment_count; ++i) {
      if (!has_attachment(attachments, static_cast<Attachment>(i))) continue;
      api_.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i), GL_RENDERBUFFER,
                                   made->resolved_color[static_cast<std::size_t>(i)].id());
    }
    if (depth) api_.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth->id());
    draw_buffers(attachments);
    check_complete();
  };
  if (samples > 1) {
    // The samples are frame_view's, within what the colour's multisample textures allow (most_samples); the GL may
    // still give fewer, and the albedo's must get what the colour got.
    const AttachmentSet multisampled_attachments = multisampled_part(attachments);
    made->multisampled = gl::Framebuffer(api_);
    made->samples = samples;
    // The colour's texture first: the samples the GL gave it are the target's.
    const auto multisample_texture = [&](gl::Texture& texture, GLenum internal_format, const char* what) {
      texture = gl::Texture(api_);
      state_.bind_texture_2d_multisample(gl::texture_unit_resolve, texture.id());
      api_.TexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, internal_format, storage_width, made->band_rows,
                                 GL_TRUE);
      GLint allocated = samples;
      api_.GetTexLevelParameteriv(GL_TEXTURE_2D_MULTISAMPLE, 0, GL_TEXTURE_SAMPLES, &allocated);
      if (!what) {
        made->samples = std::max(1, static_cast<int>(allocated));
      } else if (allocated != made->samples) {
        throw BackendError(fmt::format("the GL allocated {} samples for the {} pass attachment and {} for the colour",
                                       allocated, what, made->samples));
      }
    };
    for (int i = 0; i < attachment_count; ++i) {
      if (!has_attachment(multisampled_attachments, static_cast<Attachment>(i))) continue;
      multisample_texture(made->multisampled_color[static_cast<std::size_t>(i)], attachment_format(i, precision),
                          i == 0 ? nullptr : "albedo");
    }
    storage(made->multisampled_depth, GL_DEPTH_COMPONENT32F, made->samples, storage_width, made->band_rows);
    state_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, made->multisampled.id());
    for (int i = 0; i < attachment_count; ++i) {
      if (!has_attachment(multisampled_attachments, static_cast<Attachment>(i))) continue;
      api_.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i),
                                GL_TEXTURE_2D_MULTISAMPLE, made->multisampled_color[static_cast<std::size_t>(i)].id(),
                                0);
    }
    api_.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                 made->multisampled_depth.id());
    draw_buffers(multisampled_attachments);
    check_complete();
    // The point-sampled passes' draw tests its own depth, one sample per pixel of the band.
    const bool point_draw = has_point_sampled(attachments);
    if (point_draw) storage(made->resolved_depth, GL_DEPTH_COMPONENT32F, 1, width, made->band_rows);
    resolved_storage(made->band_rows, point_draw ? &made->resolved_depth : nullptr);
  } else {
    storage(made->resolved_depth, GL_DEPTH_COMPONENT32F, 1, width, height);
    resolved_storage(height, &made->resolved_depth);
  }
  made->requested_samples = samples;
  target_ = std::move(made);
  return *target_;
}

}  // namespace glint
