#include "renderer/gl/state.h"

#include "renderer/errors.h"

namespace glint::gl {

void State::invalidate() {
  capabilities_.clear();
  depth_func_ = front_face_ = 0;
  viewport_ = {-1, -1};
  program_ = vertex_array_ = draw_framebuffer_ = read_framebuffer_ = renderbuffer_ = unknown;
  buffers_.clear();
  textures_.fill(unknown);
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

void State::front_face(GLenum winding) {
  if (front_face_ == winding) return;
  api_.FrontFace(winding);
  front_face_ = winding;
}

void State::viewport(int width, int height) {
  if (viewport_[0] == width && viewport_[1] == height) return;
  api_.Viewport(0, 0, width, height);
  viewport_ = {width, height};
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

void State::bind_framebuffer(GLenum target, GLuint framebuffer) {
  GLINT_CHECK(target == GL_DRAW_FRAMEBUFFER || target == GL_READ_FRAMEBUFFER);
  GLuint& bound = target == GL_DRAW_FRAMEBUFFER ? draw_framebuffer_ : read_framebuffer_;
  if (bound == framebuffer) return;
  api_.BindFramebuffer(target, framebuffer);
  bound = framebuffer;
}

void State::bind_texture_2d(GLuint unit, GLuint texture) {
  GLINT_CHECK(unit < textures_.size());
  if (textures_[unit] == texture) return;
  if (active_unit_ != unit) {
    api_.ActiveTexture(GL_TEXTURE0 + unit);
    active_unit_ = unit;
  }
  api_.BindTexture(GL_TEXTURE_2D, texture);
  textures_[unit] = texture;
}

void State::bind_renderbuffer(GLuint renderbuffer) {
  if (renderbuffer_ == renderbuffer) return;
  api_.BindRenderbuffer(GL_RENDERBUFFER, renderbuffer);
  renderbuffer_ = renderbuffer;
}

}  // namespace glint::gl
