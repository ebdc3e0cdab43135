#include "renderer/loaders/gltf/nodes.h"

#include <fmt/format.h>

#include <algorithm>
#include <glm/gtc/type_ptr.hpp>
#include <utility>

#include "renderer/base/errors.h"

namespace glint::gltf {
namespace {

glm::dmat4 local_matrix(const NodePose& pose) {
  if (pose.matrix) return *pose.matrix;
  glm::dmat4 m = glm::mat4_cast(pose.rotation);
  m[0] *= pose.scale.x;
  m[1] *= pose.scale.y;
  m[2] *= pose.scale.z;
  m[3] = glm::dvec4(pose.translation, 1.0);
  return m;
}

}  // namespace

std::vector<NodePose> node_poses(const tinygltf::Model& model) {
  std::vector<NodePose> poses(model.nodes.size());
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const tinygltf::Node& node = model.nodes[i];
    NodePose& pose = poses[i];
    if (node.matrix.size() == 16) pose.matrix = glm::make_mat4(node.matrix.data());
    if (node.translation.size() == 3) pose.translation = glm::make_vec3(node.translation.data());
    if (node.rotation.size() == 4) {
      pose.rotation =
          glm::normalize(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
    }
    if (node.scale.size() == 3) pose.scale = glm::make_vec3(node.scale.data());
    pose.weights = node.weights;
    if (pose.weights.empty() && node.mesh >= 0)
      pose.weights = model.meshes[static_cast<std::size_t>(node.mesh)].weights;
  }
  return poses;
}

std::size_t chosen_animation(const LoadedGltf& loaded, const std::string& requested) {
  const auto& animations = loaded.model.animations;
  if (const auto found = find_by_index_or_name(animations, requested)) return *found;
  throw UsageError(fmt::format("--animation {}: {} has no such animation ({} animation(s))", requested, loaded.file,
                               animations.size()),
                   "name an animation by its index or its name; `glint info` lists them");
}

double animation_duration(const tinygltf::Model& model, const AccessorReader& reader, std::size_t animation) {
  double duration = 0.0;
  for (const tinygltf::AnimationSampler& sampler : model.animations[animation].samplers) {
    if (sampler.input < 0) continue;
    const AccessorData input = reader.read(static_cast<std::size_t>(sampler.input));
    for (double key : input.values) duration = std::max(duration, key);
  }
  return duration;
}

void apply_animations(const tinygltf::Model& model, const AccessorReader& reader, double time, const std::string& file,
                      std::vector<NodePose>& poses, std::optional<std::size_t> only) {
  for (std::size_t a = 0; a < model.animations.size(); ++a) {
    if (only && a != *only) continue;
    const tinygltf::Animation& animation = model.animations[a];
    for (std::size_t c = 0; c < animation.channels.size(); ++c) {
      const tinygltf::AnimationChannel& channel = animation.channels[c];
      if (channel.target_node < 0) continue;
      const tinygltf::AnimationSampler& sampler = animation.samplers.at(static_cast<std::size_t>(channel.sampler));
      const AccessorData input = reader.read(static_cast<std::size_t>(sampler.input));
      const AccessorData output = reader.read(static_cast<std::size_t>(sampler.output));
      const std::string at = fmt::format("/animations/{}/samplers/{}", a, channel.sampler);
      const bool cubic = sampler.interpolation == "CUBICSPLINE";
      const std::size_t keys = input.count;
      if (keys == 0 || input.components != 1)
        throw InputError(file, at + "/input", "must be a non-empty SCALAR accessor");
      const std::size_t per_key = (output.count * output.components) / (keys * (cubic ? 3 : 1));
      if (per_key == 0 || per_key * keys * (cubic ? 3 : 1) != output.count * output.components) {
        throw InputError(file, at + "/output", "the number of output values does not match the input keys");
      }
      std::size_t k = 0;
      while (k + 1 < keys && input.values[k + 1] <= time) ++k;
      double t = 0.0;
      std::size_t next = k;
      if (time > input.values[0] && k + 1 < keys) {
        next = k + 1;
        const double span = input.values[next] - input.values[k];
        t = span > 0 ? std::clamp((time - input.values[k]) / span, 0.0, 1.0) : 0.0;
      }
      if (sampler.interpolation == "STEP") {
        t = 0.0;
        next = k;
      }
      const auto value = [&](std::size_t key, std::size_t component, int part) {  // part: 0 in, 1 value, 2 out
        const std::size_t base = cubic ? (key * 3 + static_cast<std::size_t>(part)) * per_key : key * per_key;
        return output.values[base + component];
      };
      const double span = next != k ? input.values[next] - input.values[k] : 0.0;
      std::vector<double> result(per_key);
      for (std::size_t i = 0; i < per_key; ++i) {
        if (cubic) {
          const double t2 = t * t, t3 = t2 * t;
          result[i] = (2 * t3 - 3 * t2 + 1) * value(k, i, 1) + (t3 - 2 * t2 + t) * span * value(k, i, 2) +
                      (-2 * t3 + 3 * t2) * value(next, i, 1) + (t3 - t2) * span * value(next, i, 0);
        } else {
          result[i] = value(k, i, 1) * (1 - t) + value(next, i, 1) * t;
        }
      }
      NodePose& pose = poses.at(static_cast<std::size_t>(channel.target_node));
      const std::string& path = channel.target_path;
      if (path == "rotation" && per_key == 4) {
        glm::dquat q;
        if (!cubic && sampler.interpolation != "STEP") {
          const glm::dquat a_q(value(k, 3, 1), value(k, 0, 1), value(k, 1, 1), value(k, 2, 1));
          const glm::dquat b_q(value(next, 3, 1), value(next, 0, 1), value(next, 1, 1), value(next, 2, 1));
          q = glm::slerp(glm::normalize(a_q), glm::normalize(b_q), t);
        } else {
          q = glm::dquat(result[3], result[0], result[1], result[2]);
        }
        pose.rotation = glm::normalize(q);
        pose.matrix.reset();
      } else if (path == "translation" && per_key == 3) {
        pose.translation = glm::dvec3(result[0], result[1], result[2]);
        pose.matrix.reset();
      } else if (path == "scale" && per_key == 3) {
        pose.scale = glm::dvec3(result[0], result[1], result[2]);
        pose.matrix.reset();
      } else if (path == "weights") {
        pose.weights = result;
      }
    }
  }
}

std::optional<std::size_t> chosen_scene(const LoadedGltf& loaded, std::optional<int> requested) {
  const std::size_t scenes = loaded.model.scenes.size();
  if (requested) {
    if (*requested < 0 || static_cast<std::size_t>(*requested) >= scenes) {
      throw UsageError(fmt::format("--scene {}: {} has {} scene(s)", *requested, loaded.file, scenes));
    }
    return static_cast<std::size_t>(*requested);
  }
  if (loaded.model.defaultScene >= 0) return static_cast<std::size_t>(loaded.model.defaultScene);
  if (scenes > 0) return 0;
  return std::nullopt;
}

NodeGraph::NodeGraph(const tinygltf::Model& model, std::vector<NodePose> poses)
    : model_(model),
      poses_(std::move(poses)),
      world_(model.nodes.size()),
      world_known_(model.nodes.size(), false),
      parents_(model.nodes.size()) {
  // The document checker has ensured each node has at most one parent and the graph has no loop.
  for (std::size_t p = 0; p < model.nodes.size(); ++p) {
    for (int child : model.nodes[p].children) parents_[static_cast<std::size_t>(child)] = p;
  }
}

const glm::dmat4& NodeGraph::world(std::size_t node) {
  // Up to the nearest node whose world is known (or past the root), then down again: no recursion, so a chain of a
  // million nodes costs a million steps and no stack (docs/robustness.md, "Bad and hostile files").
  std::vector<std::size_t>& path = unknown_ancestors_;
  path.clear();
  for (std::optional<std::size_t> at = node; at && !world_known_[*at]; at = parents_[*at]) path.push_back(*at);
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const std::optional<std::size_t> parent = parents_[*it];
    world_[*it] = (parent ? world_[*parent] : glm::dmat4(1.0)) * local_matrix(poses_[*it]);
    world_known_[*it] = true;
  }
  return world_[node];
}

std::vector<std::size_t> NodeGraph::scene_nodes(std::optional<std::size_t> scene_index) const {
  std::vector<int> roots;
  if (scene_index) {
    roots = model_.scenes.at(*scene_index).nodes;
  } else {
    // No scene at all: every root node, as viewers do.
    for (std::size_t i = 0; i < model_.nodes.size(); ++i) {
      if (!parents_[i]) roots.push_back(static_cast<int>(i));
    }
  }
  std::vector<std::size_t> order;
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const auto node = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    order.push_back(node);
    const auto& children = model_.nodes[node].children;
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  return order;
}

}  // namespace glint::gltf
