#pragma once
// The engine-neutral Scene model (docs/dev/architecture.md, "scene"). Every loader (JSON and glTF) produces one; the
// renderer never sees a JSON or glTF object. Transforms and light/camera values are double precision: the renderer
// composes model-view in double and only then rounds to float (docs/dev/numerics.md, "Scale and position"). Every
// element remembers the source path it came from so the validator and the renderer can name it.
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/render_options.h"
#include "renderer/base/settings.h"

namespace glint {

struct Vertex {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec2 uv{0.0f};     // TEXCOORD_0
  glm::vec2 uv1{0.0f};    // TEXCOORD_1 (glTF)
  glm::vec4 color{1.0f};  // COLOR_0, linear RGBA (glTF); 1 where the mesh has none
};
static_assert(sizeof(Vertex) == 56, "Vertex is uploaded as one interleaved buffer");

// glTF's seven modes reduce to what GL draws: strips, loops and fans are expanded by the loader.
enum class PrimitiveMode { triangles, lines, points };

struct Mesh {
  std::string name;
  std::string source_path;  // e.g. "/meshes/cube", "/meshes/0/primitives/1"
  PrimitiveMode mode = PrimitiveMode::triangles;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // empty: draw the vertices in order
  bool has_vertex_colors = false;      // COLOR_0 present: the colour multiplies the material's
  bool has_uv = true;                  // TEXCOORD_0 present (built-in meshes always have it)
  bool has_uv1 = false;
  // NORMAL present. Triangles without it get flat normals from the loader; points and lines without it are
  // drawn unlit, base colour plus emissive (glTF 2.0, "Point and Line Materials").
  bool has_normals = true;
  // glTF's TANGENT, one per vertex (xyz the tangent, w the bitangent's handedness: B = w (N x T)); empty where the
  // file gives none (or the mesh is deformed on the CPU), and a normal map then derives the frame per pixel.
  std::vector<glm::vec4> tangents;
  // The vertices a draw visits: the indices, or the vertices in order.
  std::size_t corner_count() const { return indices.empty() ? vertices.size() : indices.size(); }
};

enum class Wrap { repeat, clamp_to_edge, mirrored_repeat };
enum class Filter { nearest, linear };

// How a texture is sampled. JSON scenes get the defaults (trilinear, repeat); glTF samplers set them.
struct Sampler {
  Wrap wrap_s = Wrap::repeat;
  Wrap wrap_t = Wrap::repeat;
  Filter mag = Filter::linear;
  Filter min = Filter::linear;
  bool mipmaps = true;  // a mipmapped min filter: the chain is built only then
  Filter mip_filter = Filter::linear;
  double max_anisotropy = 1.0;  // above 1: anisotropic filtering up to this ratio, where the GL has it
  bool operator==(const Sampler&) const = default;
};

// A texture is only described here; pixels are decoded by the renderer when a rendered material uses it.
struct Texture {
  std::string name;
  std::string source_path;     // "/textures/crate", "/images/2"
  bool builtin_crate = false;  // "builtin:crate": the procedural wooden crate
  std::filesystem::path file;  // resolved against the scene's folder when not built in or embedded
  // Encoded image bytes held in memory: a glTF data: URI or bufferView image (`file` is then empty and `mime_type`
  // names the format), or the bytes of `file` as the loader read them, once, beneath the scene's folder
  // (docs/robustness.md, "Bad and hostile files"; the renderer never opens `file` again). Decoded only when a rendered
  // material uses the texture.
  std::vector<unsigned char> encoded;
  std::string mime_type;
  Sampler sampler;
  // JSON scenes follow the tutorial (docs/dev/shading.md, "The tutorial": UV (0,0) is the picture's bottom-left
  // corner); glTF puts (0,0) at the top-left, so its images are uploaded without the vertical flip.
  bool uv_origin_bottom_left = true;
  // Colour (base colour, emissive: sRGB-encoded, decoded by the GPU) or data (metallic-roughness, occlusion:
  // the codes are the values). The glTF loader makes one Texture per use, so an image used both ways is two.
  bool srgb = true;
};

// A material's use of a texture: which one, which UV set, and KHR_texture_transform's matrix.
struct TextureBinding {
  std::size_t texture = 0;  // index into Scene::textures
  int uv_set = 0;           // 0: TEXCOORD_0, 1: TEXCOORD_1
  glm::dmat3 uv_transform{1.0};
};

enum class AlphaMode { opaque, mask, blend };

struct Material {
  std::string name;
  std::string source_path;
  std::optional<std::size_t> texture;  // index into Scene::textures (the base colour texture)
  int texture_uv_set = 0;
  glm::dmat3 texture_uv_transform{1.0};
  glm::dvec3 color{1.0};           // linear RGB; multiplies the texture
  double alpha = 1.0;              // multiplies the texture's alpha
  double shininess = 0.0;          // >= 0
  glm::dvec3 specular_color{0.0};  // linear RGB
  glm::dvec3 emissive{0.0};        // linear RGB (glTF: emissiveFactor x KHR_materials_emissive_strength)
  std::optional<TextureBinding> emissive_texture;  // multiplies `emissive`
  // glTF's metallic-roughness texture (B: metallic, G: roughness, linear), times these factors, maps to shininess
  // and specular colour per pixel by the same formulas as the constant factors (docs/dev/shading.md, "From PBR to
  // Phong").
  std::optional<TextureBinding> metallic_roughness_texture;
  double metallic_factor = 1.0;
  double roughness_factor = 1.0;
  // glTF's occlusion texture (R, linear): the ambient term is scaled by 1 + strength x (R - 1).
  std::optional<TextureBinding> occlusion_texture;
  double occlusion_strength = 1.0;
  // glTF's normal texture (RGB, linear): the tangent-space normal 2 x rgb - 1, its x and y times `normal_scale`,
  // replaces the interpolated normal (docs/dev/shading.md, "Normal maps").
  std::optional<TextureBinding> normal_texture;
  double normal_scale = 1.0;
  AlphaMode alpha_mode = AlphaMode::opaque;
  double alpha_cutoff = 0.5;  // AlphaMode::mask
  // JSON scenes draw both sides, as the tutorial does; glTF materials cull back faces unless doubleSided.
  bool double_sided = true;
  // glTF lights a double-sided material's back faces with the normal flipped; the tutorial (JSON) lights them
  // with the normal as given, so a back face away from the light shows its ambient term only. The glTF loader
  // sets this; JSON keeps false (the flip would change a JSON render wherever a back face is seen, even a
  // silhouette sample under MSAA).
  bool flip_back_face_normals = false;
  std::optional<double> ambient_coefficient;  // extras.glint.phong: replaces each light's for this material
};

enum class LightType { point, directional, spot };

struct Light {
  LightType type = LightType::point;
  std::string source_path;               // "/lights/0"
  glm::dvec3 position{0.0};              // point, spot
  glm::dvec3 direction{0.0, 0.0, -1.0};  // directional: the way the light travels; spot: cone axis
  glm::dvec3 intensities{1.0};
  double attenuation = 0.0;  // k of 1/(1 + k d^2); point and spot only
  double ambient_coefficient = 0.0;
  double cone_angle_deg = 45.0;  // spot: half-angle of the cone
  // spot: where the smooth falloff begins. Unset: the tutorial's hard edge (JSON scenes that give no inner angle);
  // set: glTF's falloff (KHR_lights_punctual), full inside it, fading to nothing at cone_angle_deg.
  std::optional<double> inner_cone_angle_deg;
  // A headlight rides with the camera: `position` is ignored and the light sits at the eye, wherever
  // --look-from puts it (glTF scenes without lights get one).
  bool headlight = false;
  // Multiplies the ambient term only. A glTF light's inverse-square falloff is expressed as the tutorial's
  // 1/(1 + k d^2) with its intensities multiplied by k (see gltf_scene.h); ambient must not see that factor.
  double ambient_scale = 1.0;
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
  double fov_y_deg = 50.0;    // perspective
  double ortho_height = 2.0;  // orthographic: world units covered vertically
  double near_plane = 0.5;
  double far_plane = 100.0;
  std::string source_path = "/camera";  // where the validator's messages point
  // glTF cameras are nodes: camera-to-world in double. When set it replaces position/yaw/pitch/look_at
  // (unless the command line overrides the camera); position is kept equal to its translation.
  std::optional<glm::dmat4> camera_to_world;
  // Where glint chose the clip planes itself rather than the file: from the bounding sphere of what is drawn and
  // the eye, so that effective_camera derives them again for an eye the command line moves (camera.h).
  enum class DerivedClip { none, near_and_far, far };  // far: glTF's infinite projection, znear the file's
  DerivedClip derived_clip = DerivedClip::none;
  glm::dvec3 bounds_center{0.0};  // the bounding sphere, when derived_clip is not none
  double bounds_radius = 0.0;
};

struct Instance {
  std::string name;          // glTF: the name of the node that places it; else empty (the ID passes' records)
  std::string source_path;   // "/instances/3"
  std::size_t mesh = 0;      // index into Scene::meshes
  std::size_t material = 0;  // index into Scene::materials
  glm::dmat4 world{1.0};
};

struct ImageSpec {
  int width = 800;
  int height = 600;
  glm::dvec4 background{0.0, 0.0, 0.0, 1.0};  // linear RGBA
  std::string source_path = "/image";         // where the validator's messages point
};

// The size a frame of `image` is drawn at: `frame`'s width and height where given (-W, -H), else the scene's.
inline glm::ivec2 frame_size(const ImageSpec& image, const FrameSettings& frame) {
  return {frame.width.value_or(image.width), frame.height.value_or(image.height)};
}

// One thing a file holds, listed by `glint info` whether it is rendered or not (glTF: its scenes, cameras,
// animations and lights).
struct FileItem {
  std::size_t index = 0;
  std::string name;
  std::string type;                // camera: perspective|orthographic; light: point|spot|directional
  std::vector<std::string> nodes;  // scene: its root nodes; camera, light: the rendered scene's nodes placing it
  double duration = 0.0;           // animation: seconds
  std::size_t channels = 0;        // animation
  bool used = false;               // scene: rendered; camera: rendered from; animation: applied; light: placed
};

struct FileContents {
  std::vector<FileItem> scenes, cameras, animations, lights;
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
  // What a loader wants the user to know without failing: "TEXCOORD_0 missing, texture ignored", ...
  // Each is one line naming the file and path; the CLI prints them as "glint: warning: ...".
  std::vector<std::string> warnings;
  // What the loader read and what it skipped, for `glint info` ("images: 4 in the file, 1 used, ...").
  std::vector<std::string> load_report;
  FileContents contents;  // glTF: everything the file holds; empty for JSON scenes
  // Textures of more pixels are refused undecoded (--max-texture-pixels; docs/robustness.md, "Bad and hostile files").
  long long max_texture_pixels = default_max_texture_pixels;
};

}  // namespace glint
