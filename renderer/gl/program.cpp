#include "renderer/gl/program.h"

#include <fmt/format.h>

#include <vector>

#include "renderer/base/errors.h"
#include "renderer/gl/uniform_blocks.h"

namespace glint::gl {
namespace {

std::string shader_log(const Api& api, GLuint shader) {
  GLint length = 0;
  api.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
  api.GetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
  return log.data();
}

Shader compile(const Api& api, GLenum stage, const std::string& source, const std::string& label) {
  Shader shader(api, stage);
  const char* text = source.c_str();
  api.ShaderSource(shader.id(), 1, &text, nullptr);
  api.CompileShader(shader.id());
  GLint ok = GL_FALSE;
  api.GetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    // Source strings in the log: 1 = common.glsl, 2 = phong.vert, 3 = phong.frag (see shader_features.cpp).
    throw BackendError(fmt::format("{} shader of variant [{}] failed to compile: {}",
                                   stage == GL_VERTEX_SHADER ? "vertex" : "fragment", label,
                                   shader_log(api, shader.id())));
  }
  return shader;
}

}  // namespace

Program build_program(const Api& api, State& state, const std::string& vertex_source,
                      const std::string& fragment_source, const std::string& label) {
  Shader vertex = compile(api, GL_VERTEX_SHADER, vertex_source, label);
  Shader fragment = compile(api, GL_FRAGMENT_SHADER, fragment_source, label);
  Program program(api);
  api.AttachShader(program.id(), vertex.id());
  api.AttachShader(program.id(), fragment.id());
  api.LinkProgram(program.id());
  GLint ok = GL_FALSE;
  api.GetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    api.GetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
    api.GetProgramInfoLog(program.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw BackendError(fmt::format("program of variant [{}] failed to link: {}", label, log.data()));
  }
  const std::pair<const char*, BlockBinding> blocks[] = {{"FrameBlock", BlockBinding::frame},
                                                         {"MaterialBlock", BlockBinding::material},
                                                         {"LightBlock", BlockBinding::lights}};
  for (const auto& [name, binding] : blocks) {
    const GLuint index = api.GetUniformBlockIndex(program.id(), name);
    if (index != GL_INVALID_INDEX) api.UniformBlockBinding(program.id(), index, static_cast<GLuint>(binding));
  }
  // The only plain uniforms, the texture units: set once here (GL 3.3 has no glProgramUniform), so the program is
  // bound through the state cache, which the next draw's use_program then finds current or changes.
  state.use_program(program.id());
  const auto bind_sampler = [&](const char* name, GLint unit) {
    const GLint sampler = api.GetUniformLocation(program.id(), name);
    if (sampler >= 0) api.Uniform1i(sampler, unit);
  };
  for (const TextureSlot slot : texture_slots)
    bind_sampler(texture_slot_samplers[slot_index(slot)], texture_unit(slot));
  bind_sampler("multisampled_color", texture_unit_resolve);
  return program;
}

}  // namespace glint::gl
