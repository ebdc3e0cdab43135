#pragma once
// The node graph of a glTF file: each node's pose (translation, rotation, scale or a matrix; morph weights),
// the animations sampled into those poses at --time, the world transforms, the scene to render and its
// nodes. Animation lives here because all it changes is poses. Private to the glTF loader.
#include <cstddef>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/loaders/gltf/accessors.h"
#include "renderer/loaders/gltf/loaded_gltf.h"

namespace glint::gltf {

struct NodePose {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
  std::optional<glm::dmat4> matrix;
  std::vector<double> weights;
};

// Every node's pose as the file declares it; a node without morph weights takes its mesh's.
std::vector<NodePose> node_poses(const tinygltf::Model& model);

// Samples every channel of the animations at `time` (clamped to each sampler's key range) into the poses: all of
// them, or only animation `only` (--animation).
void apply_animations(const tinygltf::Model& model, const AccessorReader& reader, double time, const std::string& file,
                      std::vector<NodePose>& poses, std::optional<std::size_t> only = std::nullopt);

// The animation --animation names (its index, or its name), a UsageError naming the file when there is none.
std::size_t chosen_animation(const LoadedGltf& loaded, const std::string& requested);

// An animation's length: the largest key time of its samplers' inputs (the accessors' max where given).
double animation_duration(const tinygltf::Model& model, const AccessorReader& reader, std::size_t animation);

// The scene to render: `requested` (--scene, a UsageError when out of range), else the file's `scene`, else
// the first; nullopt when the file has none.
std::optional<std::size_t> chosen_scene(const LoadedGltf& loaded, std::optional<int> requested);

// The nodes' parents and world transforms (each computed once, on first use) for fixed poses.
class NodeGraph {
 public:
  NodeGraph(const tinygltf::Model& model, std::vector<NodePose> poses);

  const NodePose& pose(std::size_t node) const { return poses_[node]; }
  const glm::dmat4& world(std::size_t node);

  // The nodes of the scene in depth-first order.
  std::vector<std::size_t> scene_nodes(std::optional<std::size_t> scene_index) const;

 private:
  const tinygltf::Model& model_;
  std::vector<NodePose> poses_;
  std::vector<glm::dmat4> world_;
  std::vector<bool> world_known_;
  std::vector<std::size_t> unknown_ancestors_;  // world()'s path up, kept to spare an allocation a call
  std::vector<std::optional<std::size_t>> parents_;
};

}  // namespace glint::gltf
