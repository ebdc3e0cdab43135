#include "renderer/loaders/gltf/cameras_lights.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "renderer/base/errors.h"
#include "renderer/base/settings.h"
#include "renderer/scene/camera.h"

namespace glint::gltf {
namespace {

using nlohmann::json;

// No camera: look at the bounding sphere of what is drawn down -Z (glTF's "front"), with the tutorial's
// 50 degree vertical field of view (docs/dev/shading.md, "No camera, no light"), from the distance at which the sphere
// fits both fields of view.
void frame_automatically(Scene& scene) {
  const Bounds bounds = world_bounds(scene);
  Camera& camera = scene.camera;
  camera = Camera{};
  camera.fov_y_deg = 50.0;
  camera.source_path = "/cameras";
  glm::dvec3 center(0.0);
  double radius = 1.0;
  if (!bounds.empty()) {
    center = (bounds.low + bounds.high) * 0.5;
    radius = glm::length(bounds.high - bounds.low) * 0.5;
    if (!(radius > 0)) radius = std::max(1e-6, glm::length(center) * 1e-6);
  }
  const double aspect = static_cast<double>(scene.image.width) / scene.image.height;
  const double half_y = glm::radians(camera.fov_y_deg) / 2;
  const double half_x = std::atan(std::tan(half_y) * aspect);
  const double distance = radius / std::sin(std::min(half_x, half_y));
  camera.position = center + glm::dvec3(0, 0, distance);
  camera.look_at = center;
  const ClipPlanes planes = clip_planes_around(camera.position, center, radius);
  camera.near_plane = planes.near_plane;
  camera.far_plane = planes.far_plane;
  camera.derived_clip = Camera::DerivedClip::near_and_far;
  camera.bounds_center = center;
  camera.bounds_radius = radius;
}

glm::dmat4 without_scale(const glm::dmat4& m) {
  glm::dmat4 r = m;
  for (int c = 0; c < 3; ++c) {
    const double length = glm::length(glm::dvec3(r[c]));
    if (length > 0) r[c] /= length;
  }
  return r;
}

// The camera node for --camera (name or index into `cameras`) or the lowest camera index a node uses.
std::optional<std::size_t> camera_node(const LoadedGltf& loaded, const std::vector<std::size_t>& nodes,
                                       const std::optional<std::string>& requested) {
  const auto& model = loaded.model;
  std::optional<std::size_t> wanted;
  if (requested) {
    const std::string& text = *requested;
    wanted = find_by_index_or_name(model.cameras, text);
    const bool numeric = names_an_index(text);
    for (std::size_t node : nodes) {
      if (!wanted && !numeric && model.nodes[node].name == text && model.nodes[node].camera >= 0) {
        wanted = static_cast<std::size_t>(model.nodes[node].camera);
      }
    }
    if (!wanted) {
      throw UsageError(
          fmt::format("--camera {}: {} has no such camera ({} camera(s))", text, loaded.file, model.cameras.size()),
          "name a camera by its index or its name; `glint info` lists them");
    }
  }
  std::optional<std::size_t> best;
  for (std::size_t node : nodes) {
    const int camera = model.nodes[node].camera;
    if (camera < 0) continue;
    const auto index = static_cast<std::size_t>(camera);
    if (wanted ? index == *wanted : (!best || index < static_cast<std::size_t>(model.nodes[*best].camera))) {
      if (wanted) return node;
      best = node;
    }
  }
  if (wanted) {
    throw UsageError(
        fmt::format("--camera {}: camera {} is not placed by any node of the rendered scene", *requested, *wanted));
  }
  return best;
}

void apply_camera(const tinygltf::Camera& source, const glm::dmat4& world, std::size_t index, Scene& scene) {
  Camera& camera = scene.camera;
  camera = Camera{};
  camera.source_path = fmt::format("/cameras/{}", index);
  camera.camera_to_world = without_scale(world);
  camera.position = glm::dvec3(world[3]);
  std::optional<double> aspect;
  if (source.type == "orthographic") {
    camera.projection = Projection::orthographic;
    camera.ortho_height = 2.0 * std::abs(source.orthographic.ymag);
    camera.near_plane = source.orthographic.znear;
    camera.far_plane = source.orthographic.zfar;
    aspect = std::abs(source.orthographic.xmag / source.orthographic.ymag);
  } else {
    camera.fov_y_deg = glm::degrees(source.perspective.yfov);
    camera.near_plane = source.perspective.znear;
    if (source.perspective.zfar > 0) {
      camera.far_plane = source.perspective.zfar;
    } else {
      // Infinite projection in glTF: put the far plane well beyond everything drawn.
      const Bounds bounds = world_bounds(scene);
      double reach = camera.near_plane * 1e4;
      if (!bounds.empty()) {
        for (int corner = 0; corner < 8; ++corner) {
          const glm::dvec3 p((corner & 1) ? bounds.high.x : bounds.low.x, (corner & 2) ? bounds.high.y : bounds.low.y,
                             (corner & 4) ? bounds.high.z : bounds.low.z);
          reach = std::max(reach, 2.0 * glm::length(p - camera.position));
        }
      }
      camera.far_plane = reach;
      if (!bounds.empty()) {
        camera.derived_clip = Camera::DerivedClip::far;
        camera.bounds_center = (bounds.low + bounds.high) * 0.5;
        camera.bounds_radius = glm::length(bounds.high - bounds.low) * 0.5;
      }
    }
    if (source.perspective.aspectRatio > 0) aspect = source.perspective.aspectRatio;
  }
  if (aspect)
    scene.image.width = std::clamp(static_cast<int>(std::lround(scene.image.height * *aspect)), 1, max_image_size);
}

void add_lights(const LoadedGltf& loaded, const std::vector<std::size_t>& nodes, NodeGraph& graph, LightFalloff falloff,
                Scene& scene) {
  const json& doc = loaded.doc;
  if (!doc.contains("extensions") || !doc["extensions"].contains("KHR_lights_punctual")) return;
  const json& lights = doc["extensions"]["KHR_lights_punctual"]["lights"];
  for (std::size_t node : nodes) {
    const std::optional<std::size_t> placed = node_light(loaded, node);
    if (!placed) continue;
    const std::size_t index = *placed;
    const json& source = lights[index];
    const glm::dmat4& world = graph.world(node);
    Light light;
    light.source_path = fmt::format("/extensions/KHR_lights_punctual/lights/{}", index);
    const std::string type = source["type"].get<std::string>();
    light.type = type == "directional" ? LightType::directional : type == "spot" ? LightType::spot : LightType::point;
    glm::dvec3 color(1.0);
    if (source.contains("color"))
      color = {source["color"][0].get<double>(), source["color"][1].get<double>(), source["color"][2].get<double>()};
    light.intensities = color * source.value("intensity", 1.0);
    light.position = glm::dvec3(world[3]);
    const glm::dvec3 axis = glm::dvec3(world * glm::dvec4(0, 0, -1, 0));
    light.direction = glm::length(axis) > 0 ? glm::normalize(axis) : glm::dvec3(0, 0, -1);
    if (light.type == LightType::spot) {
      const json& spot = source.contains("spot") ? source["spot"] : json::object();
      light.cone_angle_deg = glm::degrees(spot.value("outerConeAngle", glm::pi<double>() / 4));
      light.inner_cone_angle_deg = glm::degrees(spot.value("innerConeAngle", 0.0));
    }
    if (light.type != LightType::directional) {
      if (falloff == LightFalloff::gltf) {
        const double k = 1.0 / (gltf_light_core_radius * gltf_light_core_radius);
        light.attenuation = k;
        light.intensities *= k;
        light.ambient_scale = 1.0 / k;
      } else if (source.contains("range")) {
        const double range = source["range"].get<double>();
        light.attenuation = 1.0 / (range * range);
      }
    }
    scene.lights.push_back(light);
  }
}

}  // namespace

void place_camera(const LoadedGltf& loaded, const std::vector<std::size_t>& nodes, NodeGraph& graph,
                  const std::optional<std::string>& requested, Scene& scene) {
  if (const auto node = camera_node(loaded, nodes, requested)) {
    const auto index = static_cast<std::size_t>(loaded.model.nodes[*node].camera);
    apply_camera(loaded.model.cameras[index], graph.world(*node), index, scene);
  } else {
    frame_automatically(scene);
  }
}

std::optional<std::size_t> node_light(const LoadedGltf& loaded, std::size_t node) {
  const json& node_json = loaded.doc["nodes"][node];
  if (!node_json.contains("extensions") || !node_json["extensions"].contains("KHR_lights_punctual"))
    return std::nullopt;
  return node_json["extensions"]["KHR_lights_punctual"]["light"].get<std::size_t>();
}

void place_lights(const LoadedGltf& loaded, const std::vector<std::size_t>& nodes, NodeGraph& graph,
                  LightFalloff falloff, Scene& scene) {
  add_lights(loaded, nodes, graph, falloff, scene);
  if (scene.lights.empty()) {
    Light headlight;
    headlight.source_path = "/extensions/KHR_lights_punctual";
    headlight.headlight = true;
    headlight.position = scene.camera.position;
    headlight.ambient_coefficient = 0.005;  // the tutorial's
    scene.lights.push_back(headlight);
  }
}

}  // namespace glint::gltf
