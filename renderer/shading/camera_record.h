#pragma once
// What a dataset loader needs to know of the camera that made a frame (docs/passes.md, "Camera JSON"): the image
// size, the intrinsics (K in pixels, the field of view, near and far, the principal point), the world-to-camera
// transform in both the OpenCV and the OpenGL convention, each labelled, and for each instance its IDs, visible pixel
// count and tight box from the frame's instance ID pass. Pure: from the scene, the settings and the passes.
#include <nlohmann/json.hpp>

#include "renderer/base/settings.h"
#include "renderer/image/pass_layers.h"
#include "renderer/scene/scene.h"

namespace glint {

// An instance as the camera record and an ID pass's `glint:ids` mapping name it: its IDs (shading/pass_samples.h),
// its glTF node's name, where the scene file defines it, its mesh's and material's names.
nlohmann::json instance_record(const Scene& scene, std::size_t instance);

// `passes` must hold the instance ID pass for the instances' pixels and boxes; without it they are left out.
nlohmann::json camera_record(const Scene& scene, const RenderSettings& settings, const FramePasses& passes);

}  // namespace glint
