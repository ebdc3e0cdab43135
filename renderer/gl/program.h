#pragma once
#include <string>

#include "renderer/gl/objects.h"

namespace glint::gl {

// Compiles and links a vertex + fragment program; throws BackendError with the info log, naming `label`
// (the variant) so that a broken variant can be told from the others. Binds the uniform blocks to the
// BlockBinding points and the sampler `base_texture`, if present, to unit 0.
Program build_program(const Api& api, const std::string& vertex_source, const std::string& fragment_source,
                      const std::string& label);

}  // namespace glint::gl
