#pragma once
// A headless GL context from one of four back-ends (docs/dev/architecture.md, "gl"), tried in this order by
// `automatic`: EGL device platform, EGL surfaceless, EGL default display + pbuffer, OSMesa. None needs X11 or a
// display. The context object outlives every GL object made in it (the Renderer owns both, context first).
#include <memory>
#include <string>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/gl/gl_api.h"
#include "renderer/gl/gl_info.h"

namespace glint::gl {

using ContextInfo = GlInfo;

class Context {
 public:
  Context() = default;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  virtual ~Context() = default;

  const Api& api() const { return api_; }
  // Makes this context current on the calling thread: several Renderers may live in one process, and each
  // must be current while it renders or deletes its objects.
  virtual void make_current() = 0;
  const ContextInfo& info() const { return info_; }

 protected:
  // Called by each back-end once its context is current: loads the API and reads the limits. Throws
  // BackendError when the context is older than GL 3.3 or a required function is missing.
  void finish_setup(BackendKind backend, std::string device, const ProcLoader& loader);

 private:
  Api api_;
  ContextInfo info_;
};

// Creates and makes current a context of `kind` (automatic: the first that works). `device` picks the
// EGL device for egl-device. Throws BackendError naming why each tried back-end failed.
std::unique_ptr<Context> create_context(BackendKind kind, int device);

// Tries every back-end in turn (one context at a time) for `glint probe`.
std::vector<BackendProbe> probe_backends(int device);

// The back-end constructors, one per file; each throws BackendError on failure.
std::unique_ptr<Context> create_egl_context(BackendKind kind, int device);
std::unique_ptr<Context> create_osmesa_context();
int count_egl_devices();

}  // namespace glint::gl
