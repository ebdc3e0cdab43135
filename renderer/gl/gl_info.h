#pragma once
// What a GL context reports about itself, in plain types so that cli/ can print it without GL headers.
#include <string>

#include "renderer/base/settings.h"

namespace glint {

struct GlInfo {
  BackendKind backend = BackendKind::automatic;
  std::string device;  // EGL device or platform description
  std::string vendor, renderer, version, glsl_version;
  std::string mesa_version;  // empty when the driver is not Mesa
  int major = 0, minor = 0;
  bool clip_control = false;  // GL 4.5 or ARB_clip_control: reversed-Z with a [0,1] depth range
  int max_texture_size = 0;
  int max_renderbuffer_size = 0;
  int max_samples = 0;
  // Multisample colour textures, which glint's resolve reads (the colour's and the albedo pass's; every other pass is
  // single-sample). 0: not queried (no limit).
  int max_color_texture_samples = 0;
  int max_anisotropy = 0;  // GL_MAX_TEXTURE_MAX_ANISOTROPY; 0 without anisotropic filtering
  int max_viewport_width = 0, max_viewport_height = 0;
};

struct BackendProbe {
  BackendKind backend = BackendKind::automatic;
  bool works = false;
  std::string error;  // why it did not
  GlInfo info;
  int device_count = 0;  // egl-device: the number of EGL devices found
};

}  // namespace glint
