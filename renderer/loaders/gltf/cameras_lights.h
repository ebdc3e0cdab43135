#pragma once
// The view and the lights of a rendered glTF scene: the camera a node places (--camera picks one), else a
// view framed automatically around what is drawn; the KHR_lights_punctual lights the scene's nodes place
// (falloff: see gltf_scene.h), else a headlight. Private to the glTF loader.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "renderer/loaders/gltf/gltf_scene.h"
#include "renderer/loaders/gltf/loaded_gltf.h"
#include "renderer/loaders/gltf/nodes.h"
#include "renderer/scene/scene.h"

namespace glint::gltf {

// Sets scene.camera (and the image width, when the camera gives an aspect ratio) from the camera node for
// `requested` (a camera's index or name, or a node's name), else the lowest camera index a node of `nodes`
// uses, else by framing the scene's instances. A `requested` camera that is not there is a UsageError.
void place_camera(const LoadedGltf& loaded, const std::vector<std::size_t>& nodes, NodeGraph& graph,
                  const std::optional<std::string>& requested, Scene& scene);

// The KHR_lights_punctual light node `node` places, if any (the document checker made the index valid).
std::optional<std::size_t> node_light(const LoadedGltf& loaded, std::size_t node);

// Adds the lights of `nodes`, or a headlight at the camera when they have none: call after place_camera.
void place_lights(const LoadedGltf& loaded, const std::vector<std::size_t>& nodes, NodeGraph& graph,
                  LightFalloff falloff, Scene& scene);

}  // namespace glint::gltf
