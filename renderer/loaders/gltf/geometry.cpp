#include "renderer/loaders/gltf/geometry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <utility>

#include "renderer/scene/camera.h"

namespace glint::gltf {
namespace {

constexpr int mode_points = 0, mode_lines = 1, mode_line_loop = 2, mode_line_strip = 3, mode_triangles = 4,
              mode_triangle_strip = 5, mode_triangle_fan = 6;

// `order` is taken, so that triangle lists and points (nearly every mesh) move into the mesh without a copy.
void expand_mode(int mode, std::vector<std::uint32_t> order, Mesh& mesh) {
  std::vector<std::uint32_t>& out = mesh.indices;
  const std::size_t n = order.size();
  switch (mode) {
    case mode_points:
      mesh.mode = PrimitiveMode::points;
      out = std::move(order);
      break;
    case mode_lines:
      mesh.mode = PrimitiveMode::lines;
      out.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n / 2 * 2));
      break;
    case mode_line_loop:
    case mode_line_strip:
      mesh.mode = PrimitiveMode::lines;
      for (std::size_t i = 0; i + 1 < n; ++i) out.insert(out.end(), {order[i], order[i + 1]});
      if (mode == mode_line_loop && n > 2) out.insert(out.end(), {order[n - 1], order[0]});
      break;
    case mode_triangle_strip:
      // Every other triangle swaps its first two vertices so that all keep the strip's winding.
      for (std::size_t i = 0; i + 2 < n; ++i) {
        if (i % 2 == 0) {
          out.insert(out.end(), {order[i], order[i + 1], order[i + 2]});
        } else {
          out.insert(out.end(), {order[i + 1], order[i], order[i + 2]});
        }
      }
      break;
    case mode_triangle_fan:
      for (std::size_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {order[0], order[i], order[i + 1]});
      break;
    default:
      order.resize(n / 3 * 3);
      out = std::move(order);
      break;
  }
}

// Primitives may index a few vertices of a large shared accessor; only those are kept (and uploaded).
void drop_unreferenced_vertices(Mesh& mesh) {
  if (mesh.indices.empty()) return;
  constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.vertices.size(), unused);
  std::size_t kept = 0;
  for (std::uint32_t index : mesh.indices) {
    if (remap[index] == unused) remap[index] = static_cast<std::uint32_t>(kept++);
  }
  if (kept == mesh.vertices.size()) return;
  std::vector<Vertex> vertices(kept);
  std::vector<glm::vec4> tangents(mesh.tangents.empty() ? 0 : kept);
  for (std::size_t i = 0; i < remap.size(); ++i) {
    if (remap[i] == unused) continue;
    vertices[remap[i]] = mesh.vertices[i];
    if (!tangents.empty()) tangents[remap[i]] = mesh.tangents[i];
  }
  for (std::uint32_t& index : mesh.indices) index = remap[index];
  mesh.vertices = std::move(vertices);
  mesh.tangents = std::move(tangents);
}

// glTF: "When normals are not specified, client implementations MUST calculate flat normals": every
// triangle gets its own three vertices with the face normal.
void make_flat_normals(Mesh& mesh) {
  std::vector<Vertex> flat;
  flat.reserve(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    Vertex corners[3] = {mesh.vertices[mesh.indices[t]], mesh.vertices[mesh.indices[t + 1]],
                         mesh.vertices[mesh.indices[t + 2]]};
    const glm::dvec3 a(corners[0].position), b(corners[1].position), c(corners[2].position);
    const glm::dvec3 face = glm::cross(b - a, c - a);
    const double length = glm::length(face);
    const glm::vec3 normal = length > 0 && std::isfinite(length) ? glm::vec3(face / length) : glm::vec3(0.0f);
    for (Vertex& corner : corners) {
      corner.normal = normal;
      flat.push_back(corner);
    }
  }
  mesh.vertices = std::move(flat);
  mesh.indices.clear();
}

}  // namespace

bool has_skin_attributes(const tinygltf::Primitive& primitive) {
  return primitive.attributes.count("JOINTS_0") && primitive.attributes.count("WEIGHTS_0");
}

std::optional<std::size_t> MeshBuilder::mesh_for(std::size_t node, std::size_t mesh_index, std::size_t primitive_index,
                                                 bool skinned, bool morphed) {
  const auto key = std::make_tuple(mesh_index, primitive_index, skinned || morphed ? static_cast<long>(node) : -1L);
  if (auto found = meshes_.find(key); found != meshes_.end()) return found->second;
  const tinygltf::Primitive& primitive = model_.meshes[mesh_index].primitives[primitive_index];
  const std::string path = fmt::format("/meshes/{}/primitives/{}", mesh_index, primitive_index);
  std::optional<std::size_t> result;
  const auto positions = attribute(primitive, "POSITION");
  if (!positions) {
    scene_.warnings.push_back(fmt::format("{}: {}: the primitive has no POSITION and is not drawn", scene_.file, path));
  } else {
    Mesh mesh = build_mesh(primitive, *positions, path, node, skinned);
    mesh.name = model_.meshes[mesh_index].name;
    result = scene_.meshes.size();
    scene_.meshes.push_back(std::move(mesh));
  }
  meshes_.emplace(key, result);
  return result;
}

std::optional<AccessorElements> MeshBuilder::attribute(const tinygltf::Primitive& primitive,
                                                       const char* semantic) const {
  auto found = primitive.attributes.find(semantic);
  if (found == primitive.attributes.end()) return std::nullopt;
  return reader_.elements(static_cast<std::size_t>(found->second));
}

bool MeshBuilder::has_active_morph_targets(const tinygltf::Primitive& primitive,
                                           const std::vector<double>& weights) const {
  for (std::size_t t = 0; t < primitive.targets.size() && t < weights.size(); ++t) {
    if (weights[t] != 0.0) return true;
  }
  return false;
}

Mesh MeshBuilder::build_mesh(const tinygltf::Primitive& primitive, const AccessorElements& positions,
                             const std::string& path, std::size_t node, bool skinned) {
  Mesh mesh;
  mesh.source_path = path;
  const std::size_t count = positions.count;
  const auto normals = attribute(primitive, "NORMAL");
  const std::vector<double>& weights = graph_.pose(node).weights;
  const bool deformed = has_active_morph_targets(primitive, weights) || (skinned && has_skin_attributes(primitive));
  mesh.vertices.resize(count);
  double element[16] = {};
  if (deformed) {
    // Morph targets and skins move the vertices in double, then round once.
    std::vector<glm::dvec3> position(count), normal(count, glm::dvec3(0.0));
    for (std::size_t i = 0; i < count; ++i) {
      positions.get(i, element);
      position[i] = {element[0], element[1], element[2]};
      if (normals) {
        normals->get(i, element);
        normal[i] = {element[0], element[1], element[2]};
      }
    }
    apply_morph_targets(primitive, weights, position, normal, normals.has_value());
    if (skinned && has_skin_attributes(primitive)) apply_skin(primitive, node, position, normal);
    for (std::size_t i = 0; i < count; ++i) {
      mesh.vertices[i].position = glm::vec3(position[i]);
      mesh.vertices[i].normal = glm::vec3(normal[i]);
    }
  } else {
    // Straight from the buffer into the vertices: a 1M-triangle mesh is read once, with no copy in between.
    for (std::size_t i = 0; i < count; ++i) {
      positions.get(i, element);
      mesh.vertices[i].position = glm::vec3(glm::dvec3(element[0], element[1], element[2]));
      if (normals) {
        normals->get(i, element);
        mesh.vertices[i].normal = glm::vec3(glm::dvec3(element[0], element[1], element[2]));
      } else {
        mesh.vertices[i].normal = glm::vec3(0.0f);  // as the deformed path leaves it: flat normals come later
      }
    }
  }
  // The file's tangents belong to its normals: kept where those are read as they are (glTF ignores tangents
  // without normals; a deformed mesh would need them deformed too, and derives them per pixel instead).
  if (const auto tangents = attribute(primitive, "TANGENT"); tangents && normals && !deformed) {
    mesh.tangents.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      tangents->get(i, element);
      mesh.tangents[i] = glm::vec4(glm::dvec4(element[0], element[1], element[2], element[3] < 0.0 ? -1.0 : 1.0));
    }
  }
  const auto uv0 = attribute(primitive, "TEXCOORD_0");
  const auto uv1 = attribute(primitive, "TEXCOORD_1");
  const auto colors = attribute(primitive, "COLOR_0");
  mesh.has_uv = uv0.has_value();
  mesh.has_uv1 = uv1.has_value();
  mesh.has_vertex_colors = colors.has_value();
  for (std::size_t i = 0; i < count; ++i) {
    Vertex& v = mesh.vertices[i];
    if (uv0) {
      uv0->get(i, element);
      v.uv = glm::vec2(element[0], element[1]);
    }
    if (uv1) {
      uv1->get(i, element);
      v.uv1 = glm::vec2(element[0], element[1]);
    }
    if (colors) {
      colors->get(i, element);
      v.color = glm::vec4(element[0], element[1], element[2], colors->components == 4 ? element[3] : 1.0);
    }
  }
  std::vector<std::uint32_t> order;
  if (primitive.indices >= 0) {
    const AccessorElements indices = reader_.elements(static_cast<std::size_t>(primitive.indices), true);
    order.resize(indices.count);
    for (std::size_t i = 0; i < indices.count; ++i) {
      indices.get(i, element);
      order[i] = static_cast<std::uint32_t>(element[0]);
    }
  } else {
    order.resize(count);
    for (std::size_t i = 0; i < count; ++i) order[i] = static_cast<std::uint32_t>(i);
  }
  expand_mode(primitive.mode < 0 ? mode_triangles : primitive.mode, std::move(order), mesh);
  drop_unreferenced_vertices(mesh);
  if (!normals && mesh.mode == PrimitiveMode::triangles) make_flat_normals(mesh);
  mesh.has_normals = normals.has_value() || mesh.mode == PrimitiveMode::triangles;
  return mesh;
}

void MeshBuilder::apply_morph_targets(const tinygltf::Primitive& primitive, const std::vector<double>& weights,
                                      std::vector<glm::dvec3>& position, std::vector<glm::dvec3>& normal,
                                      bool has_normals) const {
  for (std::size_t t = 0; t < primitive.targets.size() && t < weights.size(); ++t) {
    if (weights[t] == 0.0) continue;
    for (const auto& [semantic, accessor] : primitive.targets[t]) {
      std::vector<glm::dvec3>* target = semantic == "POSITION"                  ? &position
                                        : (semantic == "NORMAL" && has_normals) ? &normal
                                                                                : nullptr;
      if (!target) continue;
      const AccessorData delta = reader_.read(static_cast<std::size_t>(accessor));
      for (std::size_t i = 0; i < std::min(delta.count, target->size()); ++i) {
        (*target)[i] += weights[t] * glm::dvec3(delta.at(i, 0), delta.at(i, 1), delta.at(i, 2));
      }
    }
  }
}

void MeshBuilder::apply_skin(const tinygltf::Primitive& primitive, std::size_t node, std::vector<glm::dvec3>& position,
                             std::vector<glm::dvec3>& normal) {
  const tinygltf::Skin& skin = model_.skins.at(static_cast<std::size_t>(model_.nodes[node].skin));
  std::vector<glm::dmat4> joints(skin.joints.size(), glm::dmat4(1.0));
  std::optional<AccessorData> inverse_bind;
  if (skin.inverseBindMatrices >= 0) inverse_bind = reader_.read(static_cast<std::size_t>(skin.inverseBindMatrices));
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    glm::dmat4 inverse(1.0);
    if (inverse_bind && j < inverse_bind->count && inverse_bind->components == 16) {
      inverse = glm::make_mat4(&inverse_bind->values[j * 16]);
    }
    joints[j] = graph_.world(static_cast<std::size_t>(skin.joints[j])) * inverse;
  }
  const AccessorData joint_indices = reader_.read(static_cast<std::size_t>(primitive.attributes.at("JOINTS_0")));
  const AccessorData weights = reader_.read(static_cast<std::size_t>(primitive.attributes.at("WEIGHTS_0")));
  for (std::size_t i = 0; i < position.size(); ++i) {
    glm::dmat4 blended(0.0);
    for (std::size_t k = 0; k < 4; ++k) {
      const auto joint = static_cast<std::size_t>(joint_indices.at(i, k));
      if (joint < joints.size()) blended += weights.at(i, k) * joints[joint];
    }
    position[i] = glm::dvec3(blended * glm::dvec4(position[i], 1.0));
    normal[i] = normal_matrix(glm::dmat3(blended)) * normal[i];
  }
}

}  // namespace glint::gltf
