#pragma once
// The glTF 2.0 loader (docs/gltf.md, "glTF 2.0 scenes"): .gltf (external or data: resources) and .glb into the same
// Scene the JSON loader makes. tinygltf parses; everything it does not check is checked here first, in the order and
// with the paths of the Khronos glTF-Validator: structure and references on the JSON, then every accessor's bytes
// (ranges, alignment, strides, overflow, NaN/Inf, declared min/max), then the primitives' data (index ranges, primitive
// restart, unit normals), then the node graph (loops, several parents). A file the validator reports with errors fails
// here with exit 3 and one line "FILE: /glTF/path: message".
//
// Only what the chosen scene renders is built: meshes of its nodes, their materials, the textures those
// use. Images are identified (format and size read from their headers) but decoded only by the renderer,
// and only when a rendered material samples them.
//
// Lights (KHR_lights_punctual). glTF point and spot lights fall off with the inverse square of the distance
// and have an optional `range`; the tutorial's model has 1/(1 + k d^2) (docs/dev/shading.md, "glTF lights"). With
// --light-falloff gltf (the default) a light of intensity I is given k = 1/r0^2 and intensities I k, so that
//     I k / (1 + k d^2) = I / (r0^2 + d^2),
// the inverse-square law softened within r0 = 1 mm of the light (at 1 cm it is 1% below I/d^2, beyond 10 cm
// 0.01%). `range` is ignored, as the specification allows (it is a culling hint). With --light-falloff phong
// the light is the tutorial's: intensities I, k = 1/range^2 when a range is given (half brightness at the
// range), else 0. Directional lights have no falloff either way.
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/file_source.h"
#include "renderer/base/settings.h"
#include "renderer/scene/phong_mapping.h"
#include "renderer/scene/scene.h"

namespace glint {

inline constexpr double gltf_light_core_radius = 1e-3;  // r0 above, in scene units (glTF: metres)

// Loads, checks and converts a whole glTF file into a Scene (camera, lights, image size, instances). With
// no camera the scene is framed automatically; with no light it gets a headlight. Not yet validated by
// validate_scene (load_scene does that). `set_overrides` do not apply to glTF files and are ignored here
// (load_scene refuses them).
// Every file is read from `files`.
Scene load_gltf_scene(const std::filesystem::path& file, const LoadOptions& options, const FileSource& files);

// One placed primitive of a glTF file, for JSON scenes that use a glTF file as a mesh: the indices refer to
// the Scene the part was appended to; `world` is the node's world transform in the glTF file.
struct GltfPart {
  std::string node;  // the name of the node that places it, or empty
  std::size_t mesh = 0;
  std::size_t material = 0;
  glm::dmat4 world{1.0};
};

// Appends the meshes, materials and textures of `file`'s default scene to `scene` (their source paths name
// `display_file`), and returns the placed parts. Cameras and lights of the glTF file are ignored.
// `max_vertices` is --max-vertices (renderer/base/settings.h).
std::vector<GltfPart> append_gltf_model(Scene& scene, const std::filesystem::path& file, bool allow_external,
                                        const FileSource& files, int max_vertices = default_max_vertices);

// The PBR -> Phong mapping (shininess_from_roughness, specular_from_pbr) is renderer/scene/phong_mapping.h's.

// KHR_texture_transform's matrix: T(offset) R(rotation) S(scale), applied to (u, v, 1).
glm::dmat3 texture_transform_matrix(const glm::dvec2& offset, double rotation, const glm::dvec2& scale);

}  // namespace glint
