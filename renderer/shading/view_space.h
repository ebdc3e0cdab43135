#pragma once
// The frame's camera and lights in view space, as both engines take them: the GL engine rounds these doubles to
// floats for its uniform blocks (render/renderer.cpp), the reference engine shades with them as they are
// (reference/reference_renderer.h). One definition, so that the two engines evaluate the same equations on the same
// inputs (docs/dev/shading.md, "The Phong model"; docs/dev/numerics.md, "Scale and position").
#include <glm/glm.hpp>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/scene.h"

namespace glint {

struct FrameCamera {
  Camera camera;         // the effective camera (command line applied), near, far and ortho height in view units
  double unit = 1.0;     // view_space_unit(camera): the length view space is measured in
  glm::dmat4 view{1.0};  // world -> view space, in units of `unit`
  double aspect = 1.0;   // width / height of the image
};

// The scene's camera with `settings` applied, in view units, for an image of `aspect`.
FrameCamera frame_camera(const Scene& scene, const CameraSettings& settings, double aspect);

struct ViewSpaceLight {
  LightType type = LightType::point;
  glm::dvec3 position{0.0};   // point, spot: in view space (a headlight sits at the origin, the eye)
  glm::dvec3 direction{0.0};  // directional: the unit vector from a surface towards it; spot: the unit cone axis
  double cos_cone = 1.0;      // spot: cos(cone half-angle)
  // spot: glTF's falloff saturate((cos - cos_cone) x cone_falloff_scale)^2, with the scale 1 / max(0.001,
  // cos(inner) - cos(outer)) as KHR_lights_punctual writes it; 0 for the tutorial's hard edge.
  double cone_falloff_scale = 0.0;
  glm::dvec3 intensities{0.0};
  double attenuation = 0.0;  // k of 1/(1 + k d^2) for d in view units
  double ambient_coefficient = 0.0;
  double ambient_scale = 1.0;
};

// Every light, in the order of the GL's light block: points, then directionals, then spots, each in scene order.
std::vector<ViewSpaceLight> view_space_lights(const Scene& scene, const glm::dmat4& view, double unit);

}  // namespace glint
