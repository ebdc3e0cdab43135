#include "renderer/shading/view_space.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace glint {

FrameCamera frame_camera(const Scene& scene, const CameraSettings& settings, double aspect) {
  const Camera camera = effective_camera(scene.camera, settings);
  FrameCamera frame;
  // Camera-relative view space in double, in units of view_space_unit (a power of two): see camera.h.
  frame.unit = view_space_unit(camera);
  frame.view = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0 / frame.unit)) * view_matrix(camera);
  frame.camera = in_view_units(camera, frame.unit);
  frame.aspect = aspect;
  return frame;
}

std::vector<ViewSpaceLight> view_space_lights(const Scene& scene, const glm::dmat4& view, double unit) {
  std::vector<ViewSpaceLight> lights;
  // The view matrix holds the 1/unit rescale as well (a power of two: undoing it is exact).
  const glm::dmat3 rotation = glm::dmat3(view) * unit;
  for (LightType type : {LightType::point, LightType::directional, LightType::spot}) {
    for (const Light& light : scene.lights) {
      if (light.type != type) continue;
      ViewSpaceLight placed;
      placed.type = type;
      // Positions move to view space in double, so far-away scenes lose nothing before any rounding. A headlight
      // is at the eye, the origin of view space, wherever the camera has been moved to.
      placed.position = light.headlight ? glm::dvec3(0.0) : glm::dvec3(view * glm::dvec4(light.position, 1.0));
      placed.intensities = light.intensities;
      // k d^2 is dimensionless: with d measured in view units, k scales by their square.
      placed.attenuation = light.attenuation * unit * unit;
      placed.ambient_coefficient = light.ambient_coefficient;
      placed.ambient_scale = light.ambient_scale;
      if (type == LightType::directional) {
        placed.direction = glm::normalize(rotation * -light.direction);
      } else if (type == LightType::spot) {
        placed.direction = glm::normalize(rotation * light.direction);
        placed.cos_cone = std::cos(glm::radians(light.cone_angle_deg));
        if (light.inner_cone_angle_deg) {
          placed.cone_falloff_scale =
              1.0 / std::max(0.001, std::cos(glm::radians(*light.inner_cone_angle_deg)) - placed.cos_cone);
        }
      }
      lights.push_back(placed);
    }
  }
  return lights;
}

}  // namespace glint
