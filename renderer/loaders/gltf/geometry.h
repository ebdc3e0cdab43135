#pragma once
// glTF primitives -> Scene meshes: the vertex attributes (POSITION, NORMAL, TEXCOORD_0/1, COLOR_0), morph
// targets and skins applied on the CPU, the primitive modes reduced to points, lines and triangles (loops,
// strips and fans unrolled), unreferenced vertices dropped, flat normals where the file gives none.
// Private to the glTF loader.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "renderer/loaders/gltf/accessors.h"
#include "renderer/loaders/gltf/loaded_gltf.h"
#include "renderer/loaders/gltf/nodes.h"
#include "renderer/scene/scene.h"

namespace glint::gltf {

// Whether a primitive carries what skinning needs (JOINTS_0 and WEIGHTS_0).
bool has_skin_attributes(const tinygltf::Primitive& primitive);

// Builds meshes into `scene` (their warnings too), reading poses and joint transforms from `graph`.
class MeshBuilder {
 public:
  MeshBuilder(const tinygltf::Model& model, const AccessorReader& reader, NodeGraph& graph, Scene& scene)
      : model_(model), reader_(reader), graph_(graph), scene_(scene) {}

  // The Scene mesh of one primitive, built once per primitive (per node when skins or morph weights make
  // it node-specific); nullopt when the primitive cannot be drawn (no POSITION).
  std::optional<std::size_t> mesh_for(std::size_t node, std::size_t mesh_index, std::size_t primitive_index,
                                      bool skinned, bool morphed);

 private:
  std::optional<AccessorElements> attribute(const tinygltf::Primitive& primitive, const char* semantic) const;
  Mesh build_mesh(const tinygltf::Primitive& primitive, const AccessorElements& positions, const std::string& path,
                  std::size_t node, bool skinned);
  bool has_active_morph_targets(const tinygltf::Primitive& primitive, const std::vector<double>& weights) const;
  void apply_morph_targets(const tinygltf::Primitive& primitive, const std::vector<double>& weights,
                           std::vector<glm::dvec3>& position, std::vector<glm::dvec3>& normal, bool has_normals) const;
  void apply_skin(const tinygltf::Primitive& primitive, std::size_t node, std::vector<glm::dvec3>& position,
                  std::vector<glm::dvec3>& normal);

  const tinygltf::Model& model_;
  const AccessorReader& reader_;
  NodeGraph& graph_;
  Scene& scene_;
  std::map<std::tuple<std::size_t, std::size_t, long>, std::optional<std::size_t>> meshes_;
};

}  // namespace glint::gltf
