#include "renderer/gl/objects.h"

namespace glint::gl {

template <ObjectKind Kind>
Object<Kind>::Object(const Api& api, GLenum shader_type) : api_(&api) {
  if constexpr (Kind == ObjectKind::buffer) api.GenBuffers(1, &id_);
  if constexpr (Kind == ObjectKind::vertex_array) api.GenVertexArrays(1, &id_);
  if constexpr (Kind == ObjectKind::texture) api.GenTextures(1, &id_);
  if constexpr (Kind == ObjectKind::sampler) api.GenSamplers(1, &id_);
  if constexpr (Kind == ObjectKind::renderbuffer) api.GenRenderbuffers(1, &id_);
  if constexpr (Kind == ObjectKind::framebuffer) api.GenFramebuffers(1, &id_);
  if constexpr (Kind == ObjectKind::shader) id_ = api.CreateShader(shader_type);
  if constexpr (Kind == ObjectKind::program) id_ = api.CreateProgram();
  if constexpr (Kind == ObjectKind::query) api.GenQueries(1, &id_);
}

template <ObjectKind Kind>
void Object<Kind>::destroy() noexcept {
  if (id_ == 0) return;
  if constexpr (Kind == ObjectKind::buffer) api_->DeleteBuffers(1, &id_);
  if constexpr (Kind == ObjectKind::vertex_array) api_->DeleteVertexArrays(1, &id_);
  if constexpr (Kind == ObjectKind::texture) api_->DeleteTextures(1, &id_);
  if constexpr (Kind == ObjectKind::sampler) api_->DeleteSamplers(1, &id_);
  if constexpr (Kind == ObjectKind::renderbuffer) api_->DeleteRenderbuffers(1, &id_);
  if constexpr (Kind == ObjectKind::framebuffer) api_->DeleteFramebuffers(1, &id_);
  if constexpr (Kind == ObjectKind::shader) api_->DeleteShader(id_);
  if constexpr (Kind == ObjectKind::program) api_->DeleteProgram(id_);
  if constexpr (Kind == ObjectKind::query) api_->DeleteQueries(1, &id_);
  id_ = 0;
}

template class Object<ObjectKind::buffer>;
template class Object<ObjectKind::vertex_array>;
template class Object<ObjectKind::texture>;
template class Object<ObjectKind::sampler>;
template class Object<ObjectKind::renderbuffer>;
template class Object<ObjectKind::framebuffer>;
template class Object<ObjectKind::shader>;
template class Object<ObjectKind::program>;
template class Object<ObjectKind::query>;

}  // namespace glint::gl
