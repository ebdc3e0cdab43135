#pragma once
// The range checks of render_options.cpp's option table: each returns the message for a value the renderer cannot
// use, or nothing. Internal to the option table (renderer/base/render_options.cpp), apart so that neither file
// outgrows what a reader takes in.
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/render_option_layer.h"

namespace glint::option_checks {

using Problem = std::optional<std::string>;

Problem image_size(const int& value, const RenderOptions&);

Problem finite_vector(const glm::dvec3& v, const RenderOptions&);

Problem look_at_target(const glm::dvec3& v, const RenderOptions& layer);

Problem up_vector(const glm::dvec3& v, const RenderOptions& layer);

Problem field_of_view(const double& fov, const RenderOptions&);

Problem sample_count(const int& samples, const RenderOptions&);

// The built-in sphere's range (scene/builtin_meshes.h: 3 ... 4096), which base cannot include.
Problem sphere_segment_count(const int& segments, const RenderOptions&);

Problem texture_pixel_budget(const int& pixels, const RenderOptions&);

Problem vertex_budget(const int& vertices, const RenderOptions&);

Problem quality_target(const std::string& text, const RenderOptions&);

Problem reference_sample_count(const int& samples, const RenderOptions&);

Problem supersampling_factor(const int& factor, const RenderOptions&);

// A finite value within [-limit, limit], in `unit`.
Problem within_plus_minus(double value, int limit, std::string_view unit);

// GL clamps the bias to its GL_MAX_TEXTURE_LOD_BIAS (15.0 in Mesa, 2.0 at the least): beyond +-15 it means nothing.
Problem lod_bias_range(const double& value, const RenderOptions&);

Problem positive_gamma(const double& gamma, const RenderOptions&);

Problem png_bit_depth(const int& bits, const RenderOptions&);

Problem zlib_level(const int& value, const RenderOptions&);

// 2^EV must stay a float with room to spare: beyond +-64 EV every pixel would overflow or vanish.
Problem exposure_range(const double& value, const RenderOptions&);

Problem finite_seconds(const double& value, const RenderOptions&);

// Only egl-device (and auto, which tries it first) chooses among devices: elsewhere --device would be ignored.
Problem device_index(const int& value, const RenderOptions& options);

Problem with_time(const std::string&, const RenderOptions& options);

Problem linear_color(const glm::dvec4& c, const RenderOptions&);

Problem thread_count(const int& value, const RenderOptions&);

Problem distinct_passes(const std::vector<PassKind>& passes, const RenderOptions&);

Problem increasing_range(const glm::dvec2& range, const RenderOptions&);

Problem not_a_number(const double& value, const RenderOptions&);

Problem non_negative(const int& value, const RenderOptions&);

}  // namespace glint::option_checks
