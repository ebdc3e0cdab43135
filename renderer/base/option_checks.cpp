#include "renderer/base/option_checks.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace glint::option_checks {

Problem image_size(const int& value, const RenderOptions&) {
  if (value < 1 || value > max_image_size) {
    return fmt::format("must be between 1 and {} pixels, got {}", max_image_size, value);
  }
  return std::nullopt;
}

Problem finite_vector(const glm::dvec3& v, const RenderOptions&) {
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) return "must be three finite numbers";
  return std::nullopt;
}

Problem look_at_target(const glm::dvec3& v, const RenderOptions& layer) {
  if (auto problem = finite_vector(v, layer)) return problem;
  if (layer.look_from && *layer.look_from == v) {
    return "must differ from look_from (the view direction would be undefined)";
  }
  return std::nullopt;
}

Problem up_vector(const glm::dvec3& v, const RenderOptions& layer) {
  if (auto problem = finite_vector(v, layer)) return problem;
  if (v == glm::dvec3(0.0)) return "must not be the zero vector";
  return std::nullopt;
}

Problem field_of_view(const double& fov, const RenderOptions&) {
  if (!(std::isfinite(fov) && fov > 0 && fov < 180)) {
    return fmt::format("must be greater than 0 and less than 180 degrees, got {}", fov);
  }
  return std::nullopt;
}

Problem sample_count(const int& samples, const RenderOptions&) {
  constexpr std::array<int, 5> allowed{1, 2, 4, 8, 16};  // clamped to the GL maximum by the renderer
  if (std::find(allowed.begin(), allowed.end(), samples) == allowed.end()) {
    return fmt::format("must be one of 1, 2, 4, 8, 16, got {}", samples);
  }
  return std::nullopt;
}

// The built-in sphere's range (scene/builtin_meshes.h: 3 ... 4096), which base cannot include.
Problem sphere_segment_count(const int& segments, const RenderOptions&) {
  if (segments < 3 || segments > 4096) return fmt::format("must be between 3 and 4096, got {}", segments);
  return std::nullopt;
}

Problem texture_pixel_budget(const int& pixels, const RenderOptions&) {
  if (pixels < 1 || pixels > largest_max_texture_pixels)
    return fmt::format("must be between 1 and {}, got {}", largest_max_texture_pixels, pixels);
  return std::nullopt;
}

Problem vertex_budget(const int& vertices, const RenderOptions&) {
  if (vertices < 1) return fmt::format("must be between 1 and {}, got {}", largest_max_vertices, vertices);
  return std::nullopt;
}

Problem quality_target(const std::string& text, const RenderOptions&) {
  if (!parse_quality_target(text)) {
    return fmt::format("expected psnr:DB (above 0) or levels:N (0 or more), got '{}'", text);
  }
  return std::nullopt;
}

Problem reference_sample_count(const int& samples, const RenderOptions&) {
  if (samples < 1 || samples > 64) return fmt::format("must be between 1 and 64, got {}", samples);
  return std::nullopt;
}

Problem supersampling_factor(const int& factor, const RenderOptions&) {
  if (factor < 1 || factor > 16) return fmt::format("must be between 1 and 16, got {}", factor);
  return std::nullopt;
}

// A finite value within [-limit, limit], in `unit`.
Problem within_plus_minus(double value, int limit, std::string_view unit) {
  if (!(std::isfinite(value) && std::abs(value) <= limit)) {
    return fmt::format("must be between -{} and {} {}, got {}", limit, limit, unit, value);
  }
  return std::nullopt;
}

// GL clamps the bias to its GL_MAX_TEXTURE_LOD_BIAS (15.0 in Mesa, 2.0 at the least): beyond +-15 it means nothing.
Problem lod_bias_range(const double& value, const RenderOptions&) {
  return within_plus_minus(value, 15, "mip levels");
}

Problem positive_gamma(const double& gamma, const RenderOptions&) {
  if (!(std::isfinite(gamma) && gamma > 0)) return fmt::format("must be a finite number greater than 0, got {}", gamma);
  return std::nullopt;
}

Problem png_bit_depth(const int& bits, const RenderOptions&) {
  if (bits != 8 && bits != 16) return fmt::format("must be 8 or 16, got {}", bits);
  return std::nullopt;
}

Problem zlib_level(const int& value, const RenderOptions&) {
  if (value < 0 || value > 9) return fmt::format("must be a zlib level from 0 to 9, got {}", value);
  return std::nullopt;
}

// 2^EV must stay a float with room to spare: beyond +-64 EV every pixel would overflow or vanish.
Problem exposure_range(const double& value, const RenderOptions&) {
  return within_plus_minus(value, 64, "EV");
}

Problem finite_seconds(const double& value, const RenderOptions&) {
  if (!std::isfinite(value)) return "must be a finite number of seconds";
  return std::nullopt;
}

// Only egl-device (and auto, which tries it first) chooses among devices: elsewhere --device would be ignored.
Problem device_index(const int& value, const RenderOptions& options) {
  if (value < 0) return fmt::format("must be >= 0, got {}", value);
  const BackendKind backend = options.backend.value_or(BackendKind::automatic);
  if (backend != BackendKind::automatic && backend != BackendKind::egl_device) {
    return fmt::format("chooses an EGL device, and --backend {} has none (use --backend egl-device or auto)",
                       to_string(backend));
  }
  return std::nullopt;
}

Problem with_time(const std::string&, const RenderOptions& options) {
  if (!options.time) return "chooses which animation --time samples: give --time too";
  return std::nullopt;
}

Problem linear_color(const glm::dvec4& c, const RenderOptions&) {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(c[i])) return "components must be finite numbers";
  }
  if (c.x < 0 || c.y < 0 || c.z < 0) return "colour components must be >= 0 (linear RGB)";
  if (c.w < 0 || c.w > 1) return fmt::format("alpha must be between 0 and 1, got {}", c.w);
  if (std::max({c.x, c.y, c.z}) > static_cast<double>(std::numeric_limits<float>::max())) {
    return fmt::format("colour components must be at most {:g}, the largest float",
                       static_cast<double>(std::numeric_limits<float>::max()));
  }
  return std::nullopt;
}

Problem thread_count(const int& value, const RenderOptions&) {
  if (value < 1 || value > 1024) return fmt::format("must be between 1 and 1024, got {}", value);
  return std::nullopt;
}

Problem distinct_passes(const std::vector<PassKind>& passes, const RenderOptions&) {
  for (std::size_t i = 0; i < passes.size(); ++i) {
    if (std::find(passes.begin(), passes.begin() + static_cast<std::ptrdiff_t>(i), passes[i]) !=
        passes.begin() + static_cast<std::ptrdiff_t>(i))
      return fmt::format("{} is asked for twice", to_string(passes[i]));
  }
  return std::nullopt;
}

Problem increasing_range(const glm::dvec2& range, const RenderOptions&) {
  if (!(std::isfinite(range.x) && std::isfinite(range.y) && range.x < range.y))
    return fmt::format("must be two finite numbers NEAR < FAR, got {},{}", range.x, range.y);
  return std::nullopt;
}

Problem not_a_number(const double& value, const RenderOptions&) {
  if (std::isnan(value)) return "must be a number (or inf), not NaN";
  return std::nullopt;
}

Problem non_negative(const int& value, const RenderOptions&) {
  if (value < 0) return fmt::format("must be >= 0, got {}", value);
  return std::nullopt;
}

}  // namespace glint::option_checks
