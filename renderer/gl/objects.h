#pragma once
// Move-only owners of GL object names, one type per object kind. Each remembers the Api of the context that
// made it; the Context outlives every object (the Renderer declares it first), so the deleters always run
// with the right context current.
#include <utility>

#include "renderer/gl/gl_api.h"

namespace glint::gl {

enum class ObjectKind { buffer, vertex_array, texture, sampler, renderbuffer, framebuffer, shader, program, query };

template <ObjectKind Kind>
class Object {
 public:
  Object() = default;
  // Shaders take their stage (GL_VERTEX_SHADER, ...); every other kind ignores `shader_type`.
  explicit Object(const Api& api, GLenum shader_type = 0);
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& other) noexcept : api_(other.api_), id_(std::exchange(other.id_, 0)) {}
  Object& operator=(Object&& other) noexcept {
    if (this != &other) {
      destroy();
      api_ = other.api_;
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  ~Object() { destroy(); }

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  void destroy() noexcept;
  const Api* api_ = nullptr;
  GLuint id_ = 0;
};

using Buffer = Object<ObjectKind::buffer>;
using VertexArray = Object<ObjectKind::vertex_array>;
using Texture = Object<ObjectKind::texture>;
using Sampler = Object<ObjectKind::sampler>;
using Renderbuffer = Object<ObjectKind::renderbuffer>;
using Framebuffer = Object<ObjectKind::framebuffer>;
using Shader = Object<ObjectKind::shader>;
using Program = Object<ObjectKind::program>;
using Query = Object<ObjectKind::query>;

}  // namespace glint::gl
