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

RenderTarget& RenderTargets::target_for(int width, int height, Precision precision, int samples, int band_rows,
                                        int storage_width) {
  if (samples <= 1) {
    band_rows = height;
    storage_width = width;
  }
  if (target_ && target_->width == width && target_->height == height && target_->precision == precision &&
      target_->requested_samples == samples && target_->band_rows == band_rows &&
      target_->storage_width == storage_width) {
    return *target_;
  }
  target_.reset();  // frees the old storage before allocating the new
  auto made = std::make_unique<RenderTarget>();
  made->width = width;
  made->height = height;
  made->band_rows = band_rows;
  made->storage_width = storage_width;
  made->precision = precision;
  const GLenum format = color_format(precision);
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
  const auto attach = [this, &check_complete](gl::Framebuffer& framebuffer, const gl::Renderbuffer& color,
                                              const gl::Renderbuffer* depth) {
    framebuffer = gl::Framebuffer(api_);
    state_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, framebuffer.id());
    api_.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color.id());
    if (depth) api_.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth->id());
    check_complete();
  };
  if (samples > 1) {
    made->multisampled_color = gl::Texture(api_);
    state_.bind_texture_2d_multisample(gl::texture_unit_resolve, made->multisampled_color.id());
    api_.TexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, format, storage_width, made->band_rows, GL_TRUE);
    GLint allocated = samples;
    api_.GetTexLevelParameteriv(GL_TEXTURE_2D_MULTISAMPLE, 0, GL_TEXTURE_SAMPLES, &allocated);
    made->samples = std::max(1, static_cast<int>(allocated));
    storage(made->multisampled_depth, GL_DEPTH_COMPONENT32F, made->samples, storage_width, made->band_rows);
    made->multisampled = gl::Framebuffer(api_);
    state_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, made->multisampled.id());
    api_.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE,
                              made->multisampled_color.id(), 0);
    api_.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                 made->multisampled_depth.id());
    check_complete();
    storage(made->resolved_color, format, 1, width, made->band_rows);
    attach(made->resolved, made->resolved_color, nullptr);
  } else {
    storage(made->resolved_color, format, 1, width, height);
    storage(made->resolved_depth, GL_DEPTH_COMPONENT32F, 1, width, height);
    attach(made->resolved, made->resolved_color, &made->resolved_depth);
  }
  made->requested_samples = samples;
  target_ = std::move(made);
  return *target_;
}

}  // namespace glint
