#pragma once
// C++ mirrors of the std140 uniform blocks in shaders/common.glsl. Only vec4/mat4 members and arrays of vec4
// (std140 stride 16) are used, so the std140 layout equals the natural C++ layout; the static_asserts pin it.
#include <cstddef>
#include <glm/glm.hpp>

namespace glint {

struct FrameBlock {
  glm::mat4 projection{1.0f};
};
static_assert(sizeof(FrameBlock) == 64);

// A 3x3 texture-coordinate transform (KHR_texture_transform) as std140 stores a mat3: three columns, each
// padded to a vec4.
struct UvTransform {
  glm::vec4 columns[3] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
};

// A material's constants (shaders/common.glsl, MaterialBlock): one per material a frame draws.
struct MaterialBlock {
  glm::vec4 base_color{1.0f};
  glm::vec4 specular{0.0f};  // rgb colour, a shininess
  glm::vec4 emissive{0.0f};
  UvTransform base_uv_transform;
  UvTransform emissive_uv_transform;
  glm::vec4 material_params{0.5f, -1.0f, 0.0f, 0.0f};  // x alpha cutoff, y ambient coefficient (< 0: the light's)
  UvTransform metallic_roughness_uv_transform;
  UvTransform occlusion_uv_transform;
  // x metallic factor, y roughness factor, z occlusion strength, w the least alpha of the roughness mapping
  glm::vec4 pbr_params{1.0f, 1.0f, 1.0f, 0.0f};
  UvTransform normal_uv_transform;
  // x the normal texture's scale; y the side of +v its green channel points to: -1 for glTF's UVs (origin at the
  // image's top-left, green up the image), +1 for a texture whose UV origin is its bottom-left corner
  glm::vec4 normal_params{1.0f, -1.0f, 0.0f, 0.0f};
};
static_assert(sizeof(MaterialBlock) == 336);
static_assert(offsetof(MaterialBlock, pbr_params) == 256);
static_assert(offsetof(MaterialBlock, base_uv_transform) == 48);
static_assert(offsetof(MaterialBlock, material_params) == 144);

// An instance's transforms, the per-instance vertex attributes of shaders/phong.vert (locations 6 to 12, a divisor
// of 1): the camera-relative model-view matrix, composed in double and rounded once, and the normal matrix.
struct InstanceTransform {
  glm::mat4 model_view{1.0f};
  glm::mat3 normal_matrix{1.0f};
};
static_assert(sizeof(InstanceTransform) == 100);
static_assert(offsetof(InstanceTransform, normal_matrix) == 64);

struct LightUniform {
  glm::vec4 position{0.0f};
  glm::vec4 direction{0.0f};
  glm::vec4 intensities{0.0f};
  glm::vec4 params{0.0f};  // x attenuation, y ambient coefficient, z ambient scale
};
static_assert(sizeof(LightUniform) == 64);

// Uniform block binding points, set once per program after linking (GLSL 3.30 has no layout(binding)).
enum class BlockBinding : unsigned { frame = 0, material = 1, lights = 2 };

}  // namespace glint
