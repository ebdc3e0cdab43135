#pragma once
#include <string>

#include "renderer/gl/objects.h"
#include "renderer/gl/state.h"
#include "renderer/gl/texture_slots.h"

namespace glint::gl {

// The MSAA resolve's multisampled colour (shaders/resolve.frag) is read through the base texture's unit.
inline constexpr GLint texture_unit_resolve = 0;

// Compiles and links a vertex + fragment program; throws BackendError with the info log, naming `label`
// (the variant) so that a broken variant can be told from the others. Binds the uniform blocks to the
// BlockBinding points and the samplers of texture_slots.h (and the resolve's `multisampled_color`), where
// present, to their units.
Program build_program(const Api& api, State& state, const std::string& vertex_source,
                      const std::string& fragment_source, const std::string& label);

}  // namespace glint::gl
