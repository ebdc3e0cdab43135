#include "renderer/gl/context.h"

#include <fmt/format.h>

#include <cstring>
#include <regex>

#include "renderer/base/errors.h"

namespace glint::gl {
namespace {

std::string gl_string(const Api& api, GLenum name) {
  const GLubyte* text = api.GetString(name);
  return text ? reinterpret_cast<const char*>(text) : "";
}

int gl_integer(const Api& api, GLenum name) {
  GLint value = 0;
  api.GetIntegerv(name, &value);
  return value;
}

bool has_extension(const Api& api, const char* wanted) {
  const int count = gl_integer(api, GL_NUM_EXTENSIONS);
  for (int i = 0; i < count; ++i) {
    const GLubyte* name = api.GetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
    if (name && std::strcmp(reinterpret_cast<const char*>(name), wanted) == 0) return true;
  }
  return false;
}

}  // namespace

void Context::finish_setup(BackendKind backend, std::string device, const ProcLoader& loader) {
  if (std::string_view missing = load_api(api_, loader); !missing.empty()) {
    throw BackendError(fmt::format("{}: GL function {} is missing", to_string(backend), missing));
  }
  info_.backend = backend;
  info_.device = std::move(device);
  info_.vendor = gl_string(api_, GL_VENDOR);
  info_.renderer = gl_string(api_, GL_RENDERER);
  info_.version = gl_string(api_, GL_VERSION);
  info_.glsl_version = gl_string(api_, GL_SHADING_LANGUAGE_VERSION);
  info_.major = gl_integer(api_, GL_MAJOR_VERSION);
  info_.minor = gl_integer(api_, GL_MINOR_VERSION);
  if (info_.major * 10 + info_.minor < 33) {
    throw BackendError(
        fmt::format("{}: OpenGL {} is older than the 3.3 core glint needs", to_string(backend), info_.version));
  }
  std::smatch mesa;
  if (std::regex_search(info_.version, mesa, std::regex("Mesa ([0-9][0-9.]*[0-9a-z-]*)"))) {
    info_.mesa_version = mesa[1];
  }
  info_.clip_control = api_.ClipControl != nullptr &&
                       (info_.major * 10 + info_.minor >= 45 || has_extension(api_, "GL_ARB_clip_control"));
  info_.max_texture_size = gl_integer(api_, GL_MAX_TEXTURE_SIZE);
  info_.max_renderbuffer_size = gl_integer(api_, GL_MAX_RENDERBUFFER_SIZE);
  info_.max_samples = gl_integer(api_, GL_MAX_SAMPLES);
  info_.max_color_texture_samples = gl_integer(api_, GL_MAX_COLOR_TEXTURE_SAMPLES);
  if (info_.major * 10 + info_.minor >= 46 || has_extension(api_, "GL_EXT_texture_filter_anisotropic") ||
      has_extension(api_, "GL_ARB_texture_filter_anisotropic")) {
    info_.max_anisotropy = gl_integer(api_, GL_MAX_TEXTURE_MAX_ANISOTROPY);
  }
  GLint viewport[2] = {0, 0};
  api_.GetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  info_.max_viewport_width = viewport[0];
  info_.max_viewport_height = viewport[1];
  // What probing optional state left behind. Bounded: a lost context reports GL_CONTEXT_LOST for ever.
  for (int left = 64; left > 0; --left) {
    const GLenum error = api_.GetError();
    if (error == GL_NO_ERROR) break;
    if (error == GL_CONTEXT_LOST) throw ContextLostError("the GL context was lost as it started (GL_CONTEXT_LOST)");
  }
}

std::unique_ptr<Context> create_context(BackendKind kind, int device) {
  switch (kind) {
    case BackendKind::egl_device:
    case BackendKind::egl_surfaceless:
    case BackendKind::egl_pbuffer:
      return create_egl_context(kind, device);
    case BackendKind::osmesa:
      return create_osmesa_context();
    case BackendKind::automatic:
      break;
  }
  std::string reasons;
  for (BackendKind candidate :
       {BackendKind::egl_device, BackendKind::egl_surfaceless, BackendKind::egl_pbuffer, BackendKind::osmesa}) {
    try {
      return create_context(candidate, device);
    } catch (const BackendError& failure) {
      reasons += (reasons.empty() ? "" : "; ") + failure.message();
    }
  }
  throw BackendError("no usable GL back-end: " + reasons,
                     "install Mesa's EGL (libegl-mesa0) or OSMesa (libosmesa6); `glint probe` lists what works");
}

std::vector<BackendProbe> probe_backends(int device) {
  std::vector<BackendProbe> probes;
  for (BackendKind kind :
       {BackendKind::egl_device, BackendKind::egl_surfaceless, BackendKind::egl_pbuffer, BackendKind::osmesa}) {
    BackendProbe probe;
    probe.backend = kind;
    if (kind == BackendKind::egl_device) probe.device_count = count_egl_devices();
    try {
      auto context = create_context(kind, device);
      probe.works = true;
      probe.info = context->info();
    } catch (const BackendError& failure) {
      probe.error = failure.message();
    }
    probes.push_back(std::move(probe));
  }
  return probes;
}

}  // namespace glint::gl
