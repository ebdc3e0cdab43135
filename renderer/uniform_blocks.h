#pragma once
// C++ mirrors of the std140 uniform blocks in shaders/common.glsl. Only vec4/mat4 members are used, so the
// std140 layout equals the natural C++ layout; the static_asserts pin it.
#include <cstddef>
#include <glm/glm.hpp>

namespace glint {

struct FrameBlock {
  glm::mat4 projection{1.0f};
};
static_assert(sizeof(FrameBlock) == 64);

struct ObjectBlock {
  glm::mat4 model_view{1.0f};
  glm::mat4 normal_matrix{1.0f};
  glm::vec4 base_color{1.0f};
  glm::vec4 specular{0.0f};   // rgb colour, a shininess
  glm::vec4 emissive{0.0f};
};
static_assert(sizeof(ObjectBlock) == 176);
static_assert(offsetof(ObjectBlock, base_color) == 128);

struct LightUniform {
  glm::vec4 position{0.0f};
  glm::vec4 direction{0.0f};
  glm::vec4 intensities{0.0f};
  glm::vec4 params{0.0f};  // x attenuation, y ambient coefficient
};
static_assert(sizeof(LightUniform) == 64);

// Uniform block binding points, set once per program after linking (GLSL 3.30 has no layout(binding)).
enum class BlockBinding : unsigned { frame = 0, object = 1, lights = 2 };

}  // namespace glint
