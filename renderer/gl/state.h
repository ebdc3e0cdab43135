#pragma once
// The one place GL state changes (docs/dev/coding-style.md, "GL objects and state": every glEnable/glBind* goes through
// here). Like Filament's OpenGLState it issues a call only when the value differs from what it last set; invalidate()
// forgets everything, which the renderer does at the start of each frame (objects may have been deleted since).
#include <array>
#include <map>

#include "renderer/gl/gl_api.h"

namespace glint::gl {

class State {
 public:
  explicit State(const Api& api) : api_(api) {}

  void invalidate();
  void enable(GLenum capability, bool on);
  void depth_func(GLenum function);
  void depth_mask(bool write);  // also decides whether a depth clear writes
  // Whether draw buffer `draw_buffer` (0 to 7) is written, all four channels alike; also decides whether its clear
  // writes.
  void color_mask(GLuint draw_buffer, bool write);
  void blend_func_separate(GLenum source_rgb, GLenum destination_rgb, GLenum source_alpha, GLenum destination_alpha);
  void front_face(GLenum winding);
  void viewport(int width, int height) { viewport(0, 0, width, height); }
  void viewport(int x, int y, int width, int height);
  void use_program(GLuint program);
  void bind_vertex_array(GLuint vertex_array);
  void bind_buffer(GLenum target, GLuint buffer);  // not GL_ELEMENT_ARRAY_BUFFER: that belongs to the VAO
  // glBindBufferRange: binds `buffer` to the indexed point and, as GL does, to the generic `target` too.
  void bind_buffer_range(GLenum target, GLuint index, GLuint buffer, GLintptr offset, GLsizeiptr size);
  // The element buffer is vertex array state: bound into the vertex array bound now (never 0).
  void bind_element_buffer(GLuint buffer);
  void bind_framebuffer(GLenum target, GLuint framebuffer);  // GL_DRAW_FRAMEBUFFER / GL_READ_FRAMEBUFFER
  void bind_texture_2d(GLuint unit, GLuint texture);
  void bind_texture_2d_multisample(GLuint unit, GLuint texture);
  void bind_sampler(GLuint unit, GLuint sampler);  // overrides the bound texture's own sampling parameters
  void bind_renderbuffer(GLuint renderbuffer);

 private:
  void bind_texture(GLenum target, std::array<GLuint, 8>& bound, GLuint unit, GLuint texture);
  static constexpr GLuint unknown = 0xffffffffu;
  const Api& api_;
  std::map<GLenum, bool> capabilities_;
  GLenum depth_func_ = 0, front_face_ = 0;
  int depth_mask_ = -1;  // -1: unknown
  std::array<int, 8> color_masks_{-1, -1, -1, -1, -1, -1, -1, -1};
  // Not zeros for "unknown": GL_ZERO is 0, a valid factor.
  std::array<GLenum, 4> blend_func_{unknown, unknown, unknown, unknown};
  std::array<int, 4> viewport_{-1, -1, -1, -1};
  GLuint program_ = unknown, vertex_array_ = unknown, draw_framebuffer_ = unknown, read_framebuffer_ = unknown;
  GLuint renderbuffer_ = unknown;
  std::map<GLenum, GLuint> buffers_;
  std::array<GLuint, 8> textures_{}, multisample_textures_{};
  std::array<GLuint, 8> samplers_{};
  GLuint active_unit_ = unknown;
};

}  // namespace glint::gl
