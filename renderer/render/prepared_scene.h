#pragma once
// What a validated Scene needs before its first frame, computed once per scene rather than per instance per
// frame: each drawn mesh's and each sampled texture's content key (the key of the renderer's upload caches, so
// two scenes or frames with the same content share one upload whatever their names) and each instance's shader
// key. A batch prepares each job's scene once; a turntable renders one prepared scene many times.
#include <cstdint>
#include <memory>
#include <vector>

#include "renderer/gl/shader_features.h"
#include "renderer/scene/scene.h"

namespace glint {

class TexturesDecodedAhead;

struct PreparedScene {
  const Scene* scene = nullptr;             // must outlive the PreparedScene
  std::vector<std::uint64_t> mesh_keys;     // per Scene::meshes; 0 for a mesh no instance draws
  std::vector<std::uint64_t> texture_keys;  // per Scene::textures; 0 for a texture no draw samples
  std::vector<ShaderKey> shader_keys;       // per Scene::instances
  // Set by decode_textures_ahead (render/texture_levels.h): the renderer takes each texture's levels from here
  // rather than decoding them itself.
  std::shared_ptr<TexturesDecodedAhead> decoded_ahead;
};

// Hashes the drawn meshes' vertices and the sampled textures' bytes (a texture file is read here, through the
// image layer's file reading, never by GL code). Throws InputError naming the texture for a file that cannot be
// read.
PreparedScene prepare_scene(const Scene& scene);

}  // namespace glint
