#pragma once
// The engine-neutral Scene model (SPEC 2.1). Every loader (JSON now, glTF later) produces one; the renderer
// never sees a JSON or glTF object. Transforms and light/camera values are double precision: the renderer
// composes model-view in double and only then rounds to float (NUMERICS.md, "Scale and position").
// Every element remembers the source path it came from so the validator and the renderer can name it.
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "settings.h"

namespace glint {

struct Vertex {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec2 uv{0.0f};
};
static_assert(sizeof(Vertex) == 32, "Vertex is uploaded as one interleaved buffer");

enum class PrimitiveMode { triangles, lines, points };

struct Mesh {
  std::string name;
  std::string source_path;  // e.g. "/meshes/cube"
  PrimitiveMode mode = PrimitiveMode::triangles;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // empty: draw the vertices in order
};

// A texture is only described here; pixels are decoded by the renderer when a rendered material uses it.
struct Texture {
  std::string name;
  std::string source_path;           // "/textures/crate"
  bool builtin_crate = false;        // "builtin:crate": the procedural wooden crate
  std::filesystem::path file;        // resolved against the scene's folder when not built in
};

struct Material {
  std::string name;
  std::string source_path;
  std::optional<std::size_t> texture;   // index into Scene::textures
  glm::dvec3 color{1.0};                // linear RGB; multiplies the texture
  double shininess = 0.0;               // >= 0
  glm::dvec3 specular_color{0.0};       // linear RGB
  glm::dvec3 emissive{0.0};             // linear RGB
};

enum class LightType { point, directional, spot };

struct Light {
  LightType type = LightType::point;
  std::string source_path;             // "/lights/0"
  glm::dvec3 position{0.0};            // point, spot
  glm::dvec3 direction{0.0, 0.0, -1.0};  // directional: the way the light travels; spot: cone axis
  glm::dvec3 intensities{1.0};
  double attenuation = 0.0;            // k of 1/(1 + k d^2); point and spot only
  double ambient_coefficient = 0.0;
  double cone_angle_deg = 45.0;        // spot: half-angle of the cone
};

enum class Projection { perspective, orthographic };

struct Camera {
  glm::dvec3 position{0.0};
  // Orientation: yaw/pitch as in the tutorial's camera (view = Rx(pitch) Ry(yaw) T(-position)), unless
  // look_at is set.
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  std::optional<glm::dvec3> look_at;
  glm::dvec3 up{0.0, 1.0, 0.0};
  Projection projection = Projection::perspective;
  double fov_y_deg = 50.0;     // perspective
  double ortho_height = 2.0;   // orthographic: world units covered vertically
  double near_plane = 0.5;
  double far_plane = 100.0;
  std::string source_path = "/camera";  // where the validator's messages point
};

struct Instance {
  std::string source_path;  // "/instances/3"
  std::size_t mesh = 0;     // index into Scene::meshes
  std::size_t material = 0; // index into Scene::materials
  glm::dmat4 world{1.0};
};

struct ImageSpec {
  int width = 800;
  int height = 600;
  glm::dvec4 background{0.0, 0.0, 0.0, 1.0};  // linear RGBA
  std::string source_path = "/image";  // where the validator's messages point
};

struct Scene {
  std::string file;  // what error messages call the scene ("builtin:crates" for the default)
  ImageSpec image;
  Camera camera;
  std::vector<Texture> textures;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Light> lights;
  std::vector<Instance> instances;
  RenderOptions render_defaults;  // the scene's optional "render" block
};

}  // namespace glint
