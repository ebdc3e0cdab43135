#pragma once
// What the frame benchmarks share: the built-in crates scene, validated once, and one renderer (one GL context) for
// the whole process, as a batch holds it.
#include "renderer/loaders/json_scene.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_validate.h"

namespace glint::bench {

inline const Scene& crates() {
  static const Scene scene = [] {
    Scene made = builtin_crates_scene({});
    validate_scene(made);
    return made;
  }();
  return scene;
}

inline Renderer& renderer() {
  static Renderer shared(BackendKind::automatic, 0);
  return shared;
}

}  // namespace glint::bench
