#include "renderer/shading/camera_record.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <limits>
#include <vector>

#include "renderer/shading/pass_samples.h"
#include "renderer/shading/view_space.h"

namespace glint {
namespace {

// Row-major, as every loader (numpy, OpenCV) reads a nested list.
nlohmann::json rows(const glm::dmat4& m) {
  nlohmann::json out = nlohmann::json::array();
  // + 0.0 writes a negative zero as 0.
  for (int r = 0; r < 4; ++r) out.push_back({m[0][r] + 0.0, m[1][r] + 0.0, m[2][r] + 0.0, m[3][r] + 0.0});
  return out;
}

struct InstancePixels {
  std::size_t pixels = 0;
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
};

}  // namespace

nlohmann::json instance_record(const Scene& scene, std::size_t instance) {
  const InstanceIds ids = instance_ids(scene, instance);
  const Instance& placed = scene.instances.at(instance);
  return {{"id", ids.instance},
          {"name", placed.name},
          {"path", placed.source_path},
          {"mesh", scene.meshes.at(placed.mesh).name},
          {"material", scene.materials.at(placed.material).name},
          {"material_id", ids.material},
          {"mesh_id", ids.mesh}};
}

nlohmann::json camera_record(const Scene& scene, const RenderSettings& settings, const FramePasses& passes) {
  const auto [width, height] = frame_size(scene.image, settings.frame);
  const FrameCamera frame = frame_camera(scene, settings.camera, static_cast<double>(width) / height);
  const Camera& camera = frame.camera;
  const double unit = frame.unit;
  // View space is world space turned, moved and scaled by 1 / unit: the scale taken out, the rest in scene units.
  glm::dmat4 opengl = frame.view;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) opengl[c][r] *= unit;
  // OpenCV's camera looks down +z with y down: the OpenGL camera turned half a turn about its x axis.
  glm::dmat4 opencv = opengl;
  for (int c = 0; c < 4; ++c) {
    opencv[c][1] = -opencv[c][1];
    opencv[c][2] = -opencv[c][2];
  }
  // Pixel coordinates as OpenCV's: the centre of the top-left pixel is (0, 0), x right, y down.
  const double cx = width / 2.0 - 0.5, cy = height / 2.0 - 0.5;
  nlohmann::json intrinsics = {
      {"principal_point", {cx, cy}},
      {"near", camera.near_plane * unit},
      {"far", camera.far_plane * unit},
      {"pixel_convention", "OpenCV: the centre of the top-left pixel is (0, 0), x right, y down"}};
  if (camera.projection == Projection::perspective) {
    const double tan_half = std::tan(glm::radians(camera.fov_y_deg) / 2.0);
    const double focal = height / 2.0 / tan_half;  // square pixels: the same focal length in x
    intrinsics["projection"] = "perspective";
    intrinsics["K"] = {{focal, 0.0, cx}, {0.0, focal, cy}, {0.0, 0.0, 1.0}};
    intrinsics["fov_y_deg"] = camera.fov_y_deg;
    intrinsics["fov_x_deg"] = glm::degrees(2.0 * std::atan(tan_half * frame.aspect));
  } else {
    // u = cx + s X, v = cy + s Y of the OpenCV camera's coordinates, s pixels per scene unit.
    const double scale = height / (camera.ortho_height * unit);
    intrinsics["projection"] = "orthographic";
    intrinsics["K"] = {{scale, 0.0, cx}, {0.0, scale, cy}, {0.0, 0.0, 1.0}};
    intrinsics["ortho_height"] = camera.ortho_height * unit;
  }
  const glm::dvec3 eye = glm::dvec3(glm::inverse(frame.view)[3]);
  nlohmann::json record = {
      {"image", {{"width", width}, {"height", height}}},
      {"intrinsics", intrinsics},
      {"extrinsics",
       {{"camera_position", {eye.x, eye.y, eye.z}},
        {"opencv", {{"world_to_camera", rows(opencv)}, {"convention", "x right, y down, z forward (OpenCV, COLMAP)"}}},
        {"opengl",
         {{"world_to_camera", rows(opengl)},
          {"convention", "x right, y up, z backward: the camera looks down -z (OpenGL, glTF, Blender)"}}}}}};

  nlohmann::json instances = nlohmann::json::array();
  const PassLayer* ids = passes.find(PassKind::instance_id);
  std::vector<InstancePixels> seen(ids ? scene.instances.size() + 1 : 0);
  if (ids) {
    for (int y = 0; y < passes.height; ++y) {
      for (int x = 0; x < passes.width; ++x) {
        const std::uint32_t id = ids->ids[static_cast<std::size_t>(y) * static_cast<std::size_t>(passes.width) +
                                          static_cast<std::size_t>(x)];
        if (id == 0 || id >= seen.size()) continue;
        InstancePixels& at = seen[id];
        ++at.pixels;
        at.x0 = std::min(at.x0, x);
        at.y0 = std::min(at.y0, y);
        at.x1 = std::max(at.x1, x);
        at.y1 = std::max(at.y1, y);
      }
    }
  }
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    nlohmann::json entry = instance_record(scene, i);
    if (ids) {
      const InstancePixels& at = seen[i + 1];
      entry["pixels"] = at.pixels;
      // COCO's [x, y, width, height] of the pixels it covers; null where it covers none.
      entry["box_xywh"] =
          at.pixels ? nlohmann::json{at.x0, at.y0, at.x1 - at.x0 + 1, at.y1 - at.y0 + 1} : nlohmann::json(nullptr);
    }
    instances.push_back(std::move(entry));
  }
  record["instances"] = std::move(instances);
  return record;
}

}  // namespace glint
