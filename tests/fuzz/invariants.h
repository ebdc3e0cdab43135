#pragma once
// What every fuzz target checks of a load that succeeded, beyond "no crash" (issue 15.1): every index of the Scene
// in range and every number finite. A violation aborts, which libFuzzer reports as a crash with the input kept.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/glm.hpp>
#include <optional>

#include "renderer/scene/scene.h"

namespace glint::fuzz {

[[noreturn]] inline void violated(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

template <int N, typename T>
void require_finite(const glm::vec<N, T>& v, const char* what) {
  for (int c = 0; c < N; ++c) {
    if (!std::isfinite(static_cast<double>(v[c]))) violated(what);
  }
}

inline void require_texture(const Scene& scene, const std::optional<std::size_t>& texture, const char* what) {
  if (texture && *texture >= scene.textures.size()) violated(what);
}

inline void require_binding(const Scene& scene, const std::optional<TextureBinding>& binding, const char* what) {
  if (binding) require_texture(scene, binding->texture, what);
}

inline void check_scene_invariants(const Scene& scene) {
  for (const Instance& instance : scene.instances) {
    if (instance.mesh >= scene.meshes.size()) violated("instance mesh index");
    if (instance.material >= scene.materials.size()) violated("instance material index");
    for (int c = 0; c < 4; ++c) require_finite(instance.world[c], "instance transform");
  }
  for (const Mesh& mesh : scene.meshes) {
    for (const std::uint32_t index : mesh.indices) {
      if (index >= mesh.vertices.size()) violated("mesh index beyond its vertices");
    }
    for (const Vertex& vertex : mesh.vertices) {
      require_finite(vertex.position, "vertex position");
      require_finite(vertex.normal, "vertex normal");
      require_finite(vertex.uv, "vertex uv");
      require_finite(vertex.uv1, "vertex uv1");
      require_finite(vertex.color, "vertex colour");
    }
    if (!mesh.tangents.empty() && mesh.tangents.size() != mesh.vertices.size()) violated("tangents per vertex");
    for (const glm::vec4& tangent : mesh.tangents) require_finite(tangent, "tangent");
  }
  for (const Material& material : scene.materials) {
    require_texture(scene, material.texture, "base colour texture index");
    require_binding(scene, material.emissive_texture, "emissive texture index");
    require_binding(scene, material.metallic_roughness_texture, "metallic-roughness texture index");
    require_binding(scene, material.occlusion_texture, "occlusion texture index");
    require_binding(scene, material.normal_texture, "normal texture index");
    require_finite(material.color, "material colour");
    require_finite(material.specular_color, "specular colour");
    require_finite(material.emissive, "emissive colour");
    if (!std::isfinite(material.shininess) || !std::isfinite(material.alpha)) violated("material numbers");
  }
  for (const Light& light : scene.lights) {
    require_finite(light.position, "light position");
    require_finite(light.direction, "light direction");
    require_finite(light.intensities, "light intensities");
  }
  require_finite(scene.camera.position, "camera position");
}

}  // namespace glint::fuzz
