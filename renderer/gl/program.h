#pragma once
#include <string>

#include "renderer/gl/objects.h"
#include "renderer/gl/state.h"

namespace glint::gl {

// The texture unit of each sampler uniform in shaders/phong.frag.
inline constexpr GLint texture_unit_base = 0;
inline constexpr GLint texture_unit_emissive = 1;
inline constexpr GLint texture_unit_metallic_roughness = 2;
inline constexpr GLint texture_unit_occlusion = 3;
inline constexpr GLint texture_unit_normal = 4;

// Compiles and links a vertex + fragment program; throws BackendError with the info log, naming `label`
// (the variant) so that a broken variant can be told from the others. Binds the uniform blocks to the
// BlockBinding points and the samplers (`base_texture`, `emissive_texture`, `metallic_roughness_texture`,
// `occlusion_texture`, `normal_texture`), where present, to their units.
Program build_program(const Api& api, State& state, const std::string& vertex_source,
                      const std::string& fragment_source, const std::string& label);

}  // namespace glint::gl
