#include "renderer/scene/scene_validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"
#include "renderer/base/render_options.h"

namespace glint {
namespace {

bool finite(double x) {
  return std::isfinite(x);
}
bool finite(const glm::dvec3& v) {
  return finite(v.x) && finite(v.y) && finite(v.z);
}
bool finite(const glm::dvec4& v) {
  return finite(v.x) && finite(v.y) && finite(v.z) && finite(v.w);
}
bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec2& v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

std::string show(const glm::dvec3& v) {
  return fmt::format("[{}, {}, {}]", v.x, v.y, v.z);
}

// Checks one element; every message names the element's source path plus the field, so the same checks
// point into a JSON scene ("/lights/0/attenuation") or a glTF file ("/materials/2/...").
class ElementChecker {
 public:
  ElementChecker(const std::string& file, const std::string& source_path) : file_(file), path_(source_path) {}

  [[noreturn]] void fail(std::string_view field, const std::string& message) const {
    std::string path = path_;
    if (!field.empty()) {
      path += '/';
      path += field;
    }
    throw InputError(file_, path, message);
  }

  void finite_number(std::string_view field, double value) const {
    if (!finite(value)) fail(field, fmt::format("must be a finite number, got {}", value));
  }
  void non_negative(std::string_view field, double value) const {
    finite_number(field, value);
    if (value < 0) fail(field, fmt::format("must be >= 0, got {}", value));
  }
  void finite_vector(std::string_view field, const glm::dvec3& v) const {
    if (!finite(v)) fail(field, fmt::format("must be finite numbers, got {}", show(v)));
  }
  void non_negative_rgb(std::string_view field, const glm::dvec3& v) const {
    finite_vector(field, v);
    if (v.x < 0 || v.y < 0 || v.z < 0)
      fail(field, fmt::format("components must be >= 0 (linear RGB), got {}", show(v)));
  }
  void non_zero_direction(std::string_view field, const glm::dvec3& v) const {
    finite_vector(field, v);
    // A direction is normalised by the renderer; the zero vector (or one whose length underflows) has none.
    const double length = glm::length(v);
    if (!(length > 0) || !std::isfinite(length)) fail(field, fmt::format("must be a non-zero vector, got {}", show(v)));
  }

 private:
  const std::string& file_;
  std::string path_;
};

void validate_image(const Scene& scene) {
  const ElementChecker check(scene.file, scene.image.source_path);
  for (auto [field, value] :
       {std::pair<std::string_view, int>{"width", scene.image.width}, {"height", scene.image.height}}) {
    if (value < 1 || value > max_image_size) {
      check.fail(field, fmt::format("must be between 1 and {} pixels, got {}", max_image_size, value));
    }
  }
  const glm::dvec4& background = scene.image.background;
  if (!finite(background)) check.fail("background", "components must be finite numbers");
  if (background.x < 0 || background.y < 0 || background.z < 0) {
    check.fail("background", "colour components must be >= 0 (linear RGB)");
  }
  if (background.w < 0 || background.w > 1) {
    check.fail("background", fmt::format("alpha must be between 0 and 1, got {}", background.w));
  }
  // The clear colour is a float: beyond the float range it has no value (docs/robustness.md, "Numerical robustness").
  constexpr double largest_float = std::numeric_limits<float>::max();
  if (std::max({background.x, background.y, background.z}) > largest_float) {
    check.fail("background", fmt::format("colour components must be at most {:g}, the largest float", largest_float));
  }
}

}  // namespace

void validate_camera(const Camera& camera, const std::string& file) {
  const ElementChecker check(file, camera.source_path);
  check.finite_vector("position", camera.position);
  check.finite_number("yaw_deg", camera.yaw_deg);
  check.finite_number("pitch_deg", camera.pitch_deg);
  check.non_zero_direction("up", camera.up);
  if (camera.look_at) {
    check.finite_vector("look_at", *camera.look_at);
    const glm::dvec3 view = *camera.look_at - camera.position;
    const double distance = glm::length(view);
    if (!(distance > 0) || !std::isfinite(distance)) {
      check.fail("look_at", "must differ from position (the view direction would be undefined)");
    }
    // lookAt builds its basis from cross(view, up); parallel vectors leave the roll undefined.
    const double sine = glm::length(glm::cross(view / distance, glm::normalize(camera.up)));
    if (!(sine > 1e-6)) check.fail("up", fmt::format("{} is parallel to the view direction", show(camera.up)));
  }
  if (camera.projection == Projection::perspective) {
    check.finite_number("fov_y_deg", camera.fov_y_deg);
    if (!(camera.fov_y_deg > 0 && camera.fov_y_deg < 180)) {
      check.fail("fov_y_deg",
                 fmt::format("must be greater than 0 and less than 180 degrees, got {}", camera.fov_y_deg));
    }
  } else {
    check.finite_number("height", camera.ortho_height);
    if (!(camera.ortho_height > 0)) check.fail("height", fmt::format("must be > 0, got {}", camera.ortho_height));
  }
  check.finite_number("near", camera.near_plane);
  if (!(camera.near_plane > 0)) check.fail("near", fmt::format("must be > 0, got {}", camera.near_plane));
  check.finite_number("far", camera.far_plane);
  if (!(camera.far_plane > camera.near_plane)) {
    check.fail("far", fmt::format("must be greater than near ({}), got {}", camera.near_plane, camera.far_plane));
  }
}

namespace {

void validate_textures(const Scene& scene) {
  for (const Texture& texture : scene.textures) {
    const ElementChecker check(scene.file, texture.source_path);
    if (!texture.builtin_crate && texture.file.empty() && texture.encoded.empty()) {
      check.fail("file", "must name an image file or builtin:crate");
    }
    // Opened (not decoded: that waits until a draw samples it) so that a missing file is reported with the
    // system's reason before any work, and with the --set that named it where one did. A texture whose bytes the
    // scene holds was read by the loader (from an in-memory folder: renderer/base/file_source.h).
    if (!texture.builtin_crate && !texture.file.empty() && texture.encoded.empty()) {
      if (const std::optional<std::string> why = not_a_readable_regular_file(texture.file))
        check.fail("file", fmt::format("cannot open {}: {}", shortened_for_message(texture.file.string()), *why));
    }
  }
}

void validate_materials(const Scene& scene) {
  for (const Material& material : scene.materials) {
    const ElementChecker check(scene.file, material.source_path);
    if (material.texture && *material.texture >= scene.textures.size()) {
      check.fail("texture", fmt::format("texture index {} is out of range (the scene has {} textures)",
                                        *material.texture, scene.textures.size()));
    }
    check.non_negative_rgb("color", material.color);
    check.non_negative("shininess", material.shininess);
    check.non_negative_rgb("specular_color", material.specular_color);
    check.non_negative_rgb("emissive", material.emissive);
    const auto uv_set = [&check](std::string_view field, int set) {
      if (set != 0 && set != 1)
        check.fail(field, fmt::format("UV set {} is not drawn (glint reads TEXCOORD_0 and _1)", set));
    };
    uv_set("texture_uv_set", material.texture_uv_set);
    if (const auto& emissive = material.emissive_texture) {
      if (emissive->texture >= scene.textures.size()) {
        check.fail("emissiveTexture", fmt::format("texture index {} is out of range (the scene has {} textures)",
                                                  emissive->texture, scene.textures.size()));
      }
      uv_set("emissiveTexture/texCoord", emissive->uv_set);
    }
    check.non_negative("alpha", material.alpha);
    if (material.alpha > 1) check.fail("alpha", fmt::format("must be between 0 and 1, got {}", material.alpha));
    check.non_negative("alphaCutoff", material.alpha_cutoff);
    if (material.ambient_coefficient) check.non_negative("ambient_coefficient", *material.ambient_coefficient);
  }
}

void validate_mesh(const std::string& file, const Mesh& mesh) {
  const ElementChecker check(file, mesh.source_path);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vertex& vertex = mesh.vertices[i];
    if (!finite(vertex.position)) check.fail(fmt::format("vertices/{}/position", i), "must be finite numbers");
    if (!finite(vertex.normal)) check.fail(fmt::format("vertices/{}/normal", i), "must be finite numbers");
    if (!finite(vertex.uv)) check.fail(fmt::format("vertices/{}/uv", i), "must be finite numbers");
    if (!finite(vertex.uv1)) check.fail(fmt::format("vertices/{}/uv1", i), "must be finite numbers");
    if (!finite(glm::vec3(vertex.color)) || !std::isfinite(vertex.color.w)) {
      check.fail(fmt::format("vertices/{}/color", i), "must be finite numbers");
    }
  }
  for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= mesh.vertices.size()) {
      check.fail(fmt::format("indices/{}", i), fmt::format("vertex index {} is out of range (the mesh has {} vertices)",
                                                           mesh.indices[i], mesh.vertices.size()));
    }
  }
  const std::size_t element_count = mesh.corner_count();
  const std::string_view counted = mesh.indices.empty() ? "vertices" : "indices";
  if (mesh.mode == PrimitiveMode::triangles && element_count % 3 != 0) {
    check.fail(counted, fmt::format("a triangle mesh needs a multiple of 3 {}, got {}", counted, element_count));
  }
  if (mesh.mode == PrimitiveMode::lines && element_count % 2 != 0) {
    check.fail(counted, fmt::format("a line mesh needs a multiple of 2 {}, got {}", counted, element_count));
  }
}

void validate_light(const std::string& file, const Light& light) {
  const ElementChecker check(file, light.source_path);
  if (light.type != LightType::directional) check.finite_vector("position", light.position);
  if (light.type == LightType::directional) check.non_zero_direction("direction", light.direction);
  if (light.type == LightType::spot) check.non_zero_direction("cone_direction", light.direction);
  check.non_negative_rgb("intensities", light.intensities);
  if (light.type != LightType::directional) check.non_negative("attenuation", light.attenuation);
  check.non_negative("ambient_coefficient", light.ambient_coefficient);
  check.non_negative("ambient_scale", light.ambient_scale);
  if (light.type == LightType::spot) {
    check.finite_number("cone_angle_deg", light.cone_angle_deg);
    if (!(light.cone_angle_deg > 0 && light.cone_angle_deg <= 90)) {
      check.fail("cone_angle_deg", fmt::format("must be greater than 0 and at most 90 degrees (a half-angle), got {}",
                                               light.cone_angle_deg));
    }
    if (light.inner_cone_angle_deg) {
      check.finite_number("inner_cone_angle_deg", *light.inner_cone_angle_deg);
      if (!(*light.inner_cone_angle_deg >= 0 && *light.inner_cone_angle_deg < light.cone_angle_deg)) {
        check.fail("inner_cone_angle_deg", fmt::format("must be at least 0 and less than cone_angle_deg ({}), got {}",
                                                       light.cone_angle_deg, *light.inner_cone_angle_deg));
      }
    }
  }
}

void validate_instance(const Scene& scene, const Instance& instance) {
  const ElementChecker check(scene.file, instance.source_path);
  if (instance.mesh >= scene.meshes.size()) {
    check.fail("mesh", fmt::format("mesh index {} is out of range (the scene has {} meshes)", instance.mesh,
                                   scene.meshes.size()));
  }
  if (instance.material >= scene.materials.size()) {
    check.fail("material", fmt::format("material index {} is out of range (the scene has {} materials)",
                                       instance.material, scene.materials.size()));
  }
  for (int column = 0; column < 4; ++column) {
    if (!finite(instance.world[column])) check.fail("", "its world transform has non-finite elements");
  }
  // The renderer's normal matrix and lighting assume an affine transform.
  const glm::dmat4& m = instance.world;
  if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1) {
    check.fail("", "its world transform is not affine (the last row must be 0, 0, 0, 1)");
  }
}

}  // namespace

namespace {

std::size_t flush(double& value) {
  if (value == 0.0 || !(std::abs(value) < static_cast<double>(std::numeric_limits<float>::min()))) return 0;
  value = 0.0;
  return 1;
}

std::size_t flush(glm::dvec3& v) {
  return flush(v.x) + flush(v.y) + flush(v.z);
}

}  // namespace

std::size_t flush_denormals(Scene& scene) {
  std::size_t flushed = 0;
  for (Material& material : scene.materials) {
    flushed += flush(material.color) + flush(material.specular_color) + flush(material.emissive) +
               flush(material.shininess) + flush(material.alpha);
    if (material.ambient_coefficient) flushed += flush(*material.ambient_coefficient);
  }
  for (Light& light : scene.lights) flushed += flush(light.intensities) + flush(light.ambient_coefficient);
  return flushed;
}

void validate_scene(const Scene& scene) {
  validate_image(scene);
  validate_camera(scene.camera, scene.file);
  validate_textures(scene);
  validate_materials(scene);
  for (const Mesh& mesh : scene.meshes) validate_mesh(scene.file, mesh);
  for (const Light& light : scene.lights) validate_light(scene.file, light);
  for (const Instance& instance : scene.instances) validate_instance(scene, instance);
  if (auto problem = find_option_problem(scene.render_defaults)) {
    throw InputError(scene.file, "/render/" + problem->option, problem->message);
  }
}

}  // namespace glint
