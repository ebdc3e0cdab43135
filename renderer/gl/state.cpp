#include "renderer/gl/state.h"

#include "renderer/base/errors.h"

namespace glint::gl {

void State::invalidate() {
  capabilities_.clear();
  depth_func_ = front_face_ = 0;
  depth_mask_ = -1;
  color_masks_.fill(-1);
  blend_func_.fill(unknown);
  viewport_ = {-1, -1, -1, -1};
  program_ = vertex_array_ = draw_framebuffer_ = read_framebuffer_ = renderbuffer_ = unknown;
  buffers_.clear();
  textures_.fill(unknown);
  multisample_textures_.fill(unknown);
  samplers_.fill(unknown);
  active_unit_ = unknown;
}

void State::enable(GLenum capability, bool on) {
  auto known = capabilities_.find(capability);
  if (known != capabilities_.end() && known->second == on) return;
  if (on) {
    api_.Enable(capability);
  } else {
    api_.Disable(capability);
  }
  capabilities_[capability] = on;
}

void State::depth_func(GLenum function) {
  if (depth_func_ == function) return;
  api_.DepthFunc(function);
  depth_func_ = function;
}

void State::depth_mask(bool write) {
  if (depth_mask_ == static_cast<int>(write)) return;
  api_.DepthMask(write ? GL_TRUE : GL_FALSE);
  depth_mask_ = static_cast<int>(write);
}

void State::color_mask(GLuint draw_buffer, bool write) {
  int& known = color_masks_.at(draw_buffer);
  if (known == static_cast<int>(write)) return;
  const GLboolean on = write ? GL_TRUE : GL_FALSE;
  api_.ColorMaski(draw_buffer, on, on, on, on);
  known = static_cast<int>(write);
}

void State::blend_func_separate(GLenum source_rgb, GLenum destination_rgb, GLenum source_alpha,
                                GLenum destination_alpha) {
  const std::array<GLenum, 4> wanted{source_rgb, destination_rgb, source_alpha, destination_alpha};
  if (blend_func_ == wanted) return;
  api_.BlendFuncSeparate(source_rgb, destination_rgb, source_alpha, destination_alpha);
  blend_func_ = wanted;
}

void State::front_face(GLenum winding) {
  if (front_face_ == winding) return;
  api_.FrontFace(winding);
  front_face_ = winding;
}

void State::viewport(int x, int y, int width, int height) {
  const std::array<int, 4> wanted{x, y, width, height};
  if (viewport_ == wanted) return;
  api_.Viewport(x, y, width, height);
  viewport_ = wanted;
}

void State::use_program(GLuint program) {
  if (program_ == program) return;
  api_.UseProgram(program);
  program_ = program;
}

void State::bind_vertex_array(GLuint vertex_array) {
  if (vertex_array_ == vertex_array) return;
  api_.BindVertexArray(vertex_array);
  vertex_array_ = vertex_array;
}

void State::bind_buffer(GLenum target, GLuint buffer) {
  GLINT_CHECK(target != GL_ELEMENT_ARRAY_BUFFER);
  auto known = buffers_.find(target);
  if (known != buffers_.end() && known->second == buffer) return;
  api_.BindBuffer(target, buffer);
  buffers_[target] = buffer;
}

void State::bind_buffer_range(GLenum target, GLuint index, GLuint buffer, GLintptr offset, GLsizeiptr size) {
  // Indexed bindings change from draw to draw (the object block's offset), so they are not cached; but the call
  // also binds `buffer` to the generic `target`, which the cache must know.
  api_.BindBufferRange(target, index, buffer, offset, size);
  buffers_[target] = buffer;
}

void State::bind_element_buffer(GLuint buffer) {
  GLINT_CHECK(vertex_array_ != unknown && vertex_array_ != 0);
  api_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer);
}

void State::bind_framebuffer(GLenum target, GLuint framebuffer) {
  GLINT_CHECK(target == GL_DRAW_FRAMEBUFFER || target == GL_READ_FRAMEBUFFER);
  GLuint& bound = target == GL_DRAW_FRAMEBUFFER ? draw_framebuffer_ : read_framebuffer_;
  if (bound == framebuffer) return;
  api_.BindFramebuffer(target, framebuffer);
  bound = framebuffer;
}

// A unit has one binding per target (GL_TEXTURE_2D, GL_TEXTURE_2D_MULTISAMPLE), each cached in its own array.
void State::bind_texture(GLenum target, std::array<GLuint, 8>& bound, GLuint unit, GLuint texture) {
  GLINT_CHECK(unit < bound.size());
  if (bound[unit] == texture) return;
  if (active_unit_ != unit) {
    api_.ActiveTexture(GL_TEXTURE0 + unit);
    active_unit_ = unit;
  }
  api_.BindTexture(target, texture);
  bound[unit] = texture;
}

void State::bind_texture_2d(GLuint unit, GLuint texture) {
  bind_texture(GL_TEXTURE_2D, textures_, unit, texture);
}

void State::bind_texture_2d_multisample(GLuint unit, GLuint texture) {
  bind_texture(GL_TEXTURE_2D_MULTISAMPLE, multisample_textures_, unit, texture);
}

void State::bind_sampler(GLuint unit, GLuint sampler) {
  GLINT_CHECK(unit < samplers_.size());
  if (samplers_[unit] == sampler) return;
  api_.BindSampler(unit, sampler);  // takes the unit itself, not GL_TEXTURE0 + unit, and ignores the active one
  samplers_[unit] = sampler;
}

void State::bind_renderbuffer(GLuint renderbuffer) {
  if (renderbuffer_ == renderbuffer) return;
  api_.BindRenderbuffer(GL_RENDERBUFFER, renderbuffer);
  renderbuffer_ = renderbuffer;
}

}  // namespace glint::gl
