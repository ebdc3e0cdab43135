#include "renderer/base/render_options.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>

#include "renderer/base/errors.h"
#include "renderer/base/option_checks.h"
#include "renderer/base/option_values.h"
#include "renderer/base/strict_json.h"

namespace glint {
namespace {

using nlohmann::json;
using strict_json::Reader;
using namespace option_checks;  // the table names every check
using namespace option_values;  // and every value kind

// ---------------------------------------------------------------------------------------------------------
// A row's operations, instantiated from the layer member, the settings member and the value kind.

template <typename T>
struct is_optional : std::false_type {};
template <typename T>
struct is_optional<std::optional<T>> : std::true_type {};

// The resolved value of a settings member, or null for an optional member left unset.
template <auto Part, auto Field, typename Value>
const Value* resolved_value(const RenderSettings& settings) {
  const auto& value = (settings.*Part).*Field;
  if constexpr (is_optional<std::remove_cvref_t<decltype(value)>>::value) {
    return value ? &static_cast<const Value&>(*value) : nullptr;
  } else {
    return &static_cast<const Value&>(value);
  }
}

template <auto Member, auto Part, auto Field, typename Kind, auto Check = nullptr>
OptionRow row(OptionRow row) {
  using Value = typename Kind::type;
  if (row.value_name.empty() && !row.flag) {
    if constexpr (requires { Kind::names(); }) {
      row.value_name = Kind::names();
    } else {
      row.value_name = Kind::value_name;
    }
  }
  row.encoding = std::is_same_v<decltype(Part), OutputSettings RenderSettings::*>;
  row.is_set = [](const RenderOptions& layer) { return (layer.*Member).has_value(); };
  row.take = [](RenderOptions& into, const RenderOptions& from) {
    if ((from.*Member).has_value()) into.*Member = from.*Member;
  };
  row.from_text = [](RenderOptions& layer, const std::string& flag, const std::vector<std::string>& values) {
    if (values.empty()) return;
    if constexpr (std::is_same_v<Kind, TextList>) {
      layer.*Member = values;
    } else if constexpr (requires { Kind::from_text(layer, flag, values); }) {
      Kind::from_text(layer, flag, values);
    } else if constexpr (requires { Kind::parse_all(flag, values); }) {
      layer.*Member = Kind::parse_all(flag, values);
    } else if constexpr (std::is_same_v<Kind, Integer>) {
      try {
        layer.*Member = Kind::parse(flag, values.back());
      } catch (const Integer::OutOfRange& beyond) {
        // "-W 99999999999" is out of the option's range, not "not an integer": the range check of the nearest int
        // says which range, without its ", got N".
        std::string range;
        if constexpr (!std::is_same_v<decltype(Check), std::nullptr_t>) {
          if (Problem problem = Check(beyond.nearest, layer)) range = problem->substr(0, problem->rfind(", got "));
        }
        throw UsageError(range.empty() ? fmt::format("{}: {} is out of range", flag, values.back())
                                       : fmt::format("{}: {} is out of range: {}", flag, values.back(), range));
      }
    } else {
      layer.*Member = Kind::parse(flag, values.back());
    }
  };
  row.from_json = [](RenderOptions& layer, const json& value, const std::string& file, const std::string& pointer) {
    layer.*Member = Kind::read(Reader(file), value, pointer);
  };
  row.problem = [](const RenderOptions& layer) -> Problem {
    if constexpr (!std::is_same_v<decltype(Check), std::nullptr_t>) {
      if ((layer.*Member).has_value()) return Check(*(layer.*Member), layer);
    }
    return std::nullopt;
  };
  row.resolve = [](const RenderOptions& layer, RenderSettings& settings) {
    auto& target = (settings.*Part).*Field;
    if constexpr (is_optional<std::remove_cvref_t<decltype(target)>>::value) {
      target = layer.*Member;
    } else {
      if ((layer.*Member).has_value()) target = *(layer.*Member);
    }
  };
  row.report = [](const RenderSettings& settings) -> std::optional<json> {
    if (const Value* value = resolved_value<Part, Field, Value>(settings)) return Kind::to_json(*value);
    return std::nullopt;
  };
  row.text = [](const RenderSettings& settings) -> std::string {
    const Value* value = resolved_value<Part, Field, Value>(settings);
    return value ? Kind::to_text(*value) : std::string();
  };
  return row;
}

using O = RenderOptions;
using S = RenderSettings;

// The table. Order: what --help lists, and the order of the settings summary in image metadata.
// GCC 12 warns about every member a designated initializer leaves to its default member initializer, which is
// the point of designated initializers here (fixed in GCC 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const std::vector<OptionRow>& table() {
  static const std::vector<OptionRow> rows{
      // What the scene file yields.
      row<&O::set, &S::load, &LoadOptions::set_overrides, TextList>(
          {.name = "set",
           .help = "override one JSON scene value, repeatable: PATH=VALUE, e.g. lights[0].attenuation=0.5",
           .scope = OptionScope::json,
           .before_load = true,
           .repeatable = true}),
      row<&O::scene, &S::load, &LoadOptions::scene_index, Integer, non_negative>(
          {.name = "scene",
           .help = "glTF: which of the file's scenes",
           .default_text = "the file's `scene`, else 0",
           .scope = OptionScope::gltf,
           .before_load = true}),
      row<&O::camera, &S::load, &LoadOptions::camera, Text>({.name = "camera",
                                                             .help = "glTF: camera by name or index; all: one image "
                                                                     "per camera (glint render only)",
                                                             .value_name = "NAME|INDEX|all",
                                                             .default_text = "its first camera, else auto-framed",
                                                             .scope = OptionScope::gltf,
                                                             .before_load = true}),
      // A scene's own files, the URIs of a JSON scene's glTF meshes, and for glint batch the manifest's files.
      row<&O::allow_external, &S::load, &LoadOptions::allow_external, Flag>(
          {.name = "allow_external",
           .help = "let the files a scene (or a batch manifest) names reach outside its folder (absolute paths, "
                   ".., symbolic links, file: URLs)",
           .before_load = true,
           .flag = true}),
      row<&O::light_falloff, &S::load, &LoadOptions::light_falloff, Choice<LightFalloff>>(
          {.name = "light_falloff",
           .deprecated = "attenuation",
           .help = "glTF point/spot light falloff: gltf (inverse square) or phong (the tutorial's 1/(1+k d^2), k "
                   "from range)",
           .scope = OptionScope::gltf,
           .before_load = true}),
      row<&O::time, &S::load, &LoadOptions::time, SecondsOrSequence, finite_seconds>({.name = "time",
                                                                                      .help =
                                                                                          "glTF: sample the animations "
                                                                                          "at T seconds; glint render: "
                                                                                          "START:END:STEP, a sequence",
                                                                                      .default_text = "no animation",
                                                                                      .scope = OptionScope::gltf,
                                                                                      .before_load = true}),
      row<&O::animation, &S::load, &LoadOptions::animation, Text, with_time>(
          {.name = "animation",
           .help = "glTF: which animation --time samples, by name or index",
           .value_name = "NAME|INDEX",
           .default_text = "all of them",
           .scope = OptionScope::gltf,
           .before_load = true}),
      row<&O::segments, &S::load, &LoadOptions::sphere_segments, Integer, sphere_segment_count>(
          {.name = "segments",
           .help = "JSON scenes: slices of every built-in sphere (its tessellation), replacing the file's; 3 to 4096",
           .default_text = "the file's, else 64",
           .scope = OptionScope::json,
           .before_load = true,
           .reported = true}),
      row<&O::max_texture_pixels, &S::load, &LoadOptions::max_texture_pixels, Integer, texture_pixel_budget>(
          {.name = "max_texture_pixels",
           .help = "refuse (exit 3), undecoded, any texture of more pixels than this; 1 to 1073741824",
           .default_text = "67108864 (8192 x 8192)",
           .before_load = true}),
      row<&O::max_vertices, &S::load, &LoadOptions::max_vertices, Integer, vertex_budget>(
          {.name = "max_vertices",
           .help = "refuse (exit 3), before allocating, any glTF accessor of more elements and any scene of more "
                   "instances than this; 1 to 2147483647",
           .default_text = "16777216 (2^24)",
           .before_load = true}),
      // The frame and the camera.
      row<&O::width, &S::frame, &FrameSettings::width, Integer, image_size>(
          {.name = "width",
           .short_name = 'W',
           .help = "image width in pixels; alone, "
                   "it keeps the aspect ratio",
           .default_text = "the scene's, else 800x600"}),
      row<&O::height, &S::frame, &FrameSettings::height, Integer, image_size>(
          {.name = "height",
           .short_name = 'H',
           .help = "image height in pixels; alone, "
                   "it keeps the aspect ratio",
           .default_text = "the scene's, else 800x600"}),
      row<&O::quality, &S::frame, &FrameSettings::quality, Choice<Quality>>(
          {.name = "quality",
           .help = "preset of the quality knobs below, chosen by measurement (docs/quality.md, \"Quality presets\"); "
                   "a knob given as well overrides it",
           .chooses_quality = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::auto_quality, &S::frame, &FrameSettings::auto_quality, Text, quality_target>(
          {.name = "auto_quality",
           .help = "choose the cheapest knobs whose error on a small trial render against the reference engine meets "
                   "EPS: psnr:DB or levels:N (knobs given as well are kept)",
           .value_name = "EPS",
           .chooses_quality = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::engine, &S::frame, &FrameSettings::engine, Choice<Engine>>(
          {.name = "engine",
           .help = "gl (the GL rasteriser) or reference (the exact CPU ray caster in double precision, slow)",
           .chooses_quality = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::reference_samples, &S::frame, &FrameSettings::reference_samples, Integer, reference_sample_count>(
          {.name = "reference_samples",
           .help = "--engine reference: S x S samples per pixel, at the centres of an S x S grid of sub-pixels "
                   "(1: the pixel centre); 1 to 64",
           .value_name = "S",
           .reference_engine_only = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::reference_jitter, &S::frame, &FrameSettings::reference_jitter, Flag>(
          {.name = "reference_jitter",
           .help = "--engine reference: each sample at a seeded random point of its sub-pixel (stratified)",
           .reference_engine_only = true,
           .flag = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::look_from, &S::camera, &CameraSettings::look_from, Vector3, finite_vector>(
          {.name = "look_from", .help = "camera position X,Y,Z (overrides the scene's)", .reported = true}),
      row<&O::look_at, &S::camera, &CameraSettings::look_at, Vector3, look_at_target>(
          {.name = "look_at", .help = "point the camera looks at X,Y,Z", .reported = true}),
      row<&O::up, &S::camera, &CameraSettings::up, Vector3, up_vector>(
          {.name = "up", .help = "camera up vector X,Y,Z", .default_text = "the scene's", .reported = true}),
      row<&O::fov, &S::camera, &CameraSettings::fov, Number, field_of_view>(
          {.name = "fov", .help = "vertical field of view in degrees", .value_name = "DEG", .reported = true}),
      row<&O::msaa, &S::frame, &FrameSettings::msaa, Integer, sample_count>(
          {.name = "msaa",
           .help = "MSAA samples per pixel: 1 (off), 2, 4, 8, 16; more than the GL has gives its most, with a warning",
           .gl_engine_only = true,
           .reported = true,
           .summarised = true}),
      row<&O::ssaa, &S::frame, &FrameSettings::ssaa, Integer, supersampling_factor>(
          {.name = "ssaa",
           .help = "supersampling: render K times larger in each axis and box-filter down in linear light; 1 (off) "
                   "to 16",
           .value_name = "K",
           .gl_engine_only = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::precision, &S::frame, &FrameSettings::precision, Choice<Precision>>(
          {.name = "precision",
           .help = "framebuffer: rgba32f, rgba16f, or rgba8 (GPU sRGB encoding, 8-bit outputs only)",
           .gl_engine_only = true,
           .reported = true,
           .summarised = true}),
      row<&O::lighting, &S::frame, &FrameSettings::lighting, Choice<Lighting>>(
          {.name = "lighting",
           .help = "where the lights are evaluated: fragment (per pixel) or vertex (per vertex, interpolated)",
           .gl_engine_only = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::texture_lod_bias, &S::frame, &FrameSettings::texture_lod_bias, Number, lod_bias_range>(
          {.name = "texture_lod_bias",
           .help = "added to the mip level of every minified texture lookup: < 0 sharper, > 0 blurrier",
           .value_name = "LEVELS",
           .reported = true,
           .summarised = true}),
      row<&O::texture_filter, &S::frame, &FrameSettings::texture_filter, Choice<TextureFilter>>(
          {.name = "texture_filter",
           .help = "every texture's filter: nearest, bilinear (no mipmaps), trilinear, anisotropic (trilinear with "
                   "16x anisotropy where the GL has it)",
           .default_text = "each texture's sampler",
           .reported = true,
           .summarised_unless_default = true}),
      // The outputs.
      row<&O::transfer, &S::output, &OutputSettings::transfer, Choice<Transfer>>(
          {.name = "transfer",
           .help = "PNG/JPEG encoding: srgb (exact curve) or gamma",
           .reported = true,
           .summarised = true}),
      row<&O::gamma, &S::output, &OutputSettings::gamma, Number, positive_gamma>(
          {.name = "gamma",
           .help = "G of --transfer gamma: pow(c, 1/G)",
           .value_name = "G",
           .reported = true,
           .summarised = true}),
      row<&O::bit_depth, &S::output, &OutputSettings::bit_depth, Integer, png_bit_depth>(
          {.name = "bit_depth", .help = "PNG bits per channel: 8 or 16", .reported = true, .summarised = true}),
      row<&O::png_level, &S::output, &OutputSettings::png_level, Integer, zlib_level>(
          {.name = "png_level",
           .help = "PNG compression, 0 (stored) to 9: 1 glint's run-length deflate (fastest; smallest on dithered "
                   "renders), 2-9 zlib's levels",
           .reported = true}),
      row<&O::dither, &S::output, &OutputSettings::dither, OnOff>(
          {.name = "dither",
           .help = "seeded dither before 8-bit quantisation (PNG, TIFF, JPEG): deterministic; off rounds to nearest",
           .reported = true,
           .summarised = true}),
      row<&O::exr_type, &S::output, &OutputSettings::exr_type, Choice<ExrType>>(
          {.name = "exr_type", .help = "EXR channels: half or float", .reported = true, .summarised = true}),
      row<&O::exposure, &S::output, &OutputSettings::exposure, Number, exposure_range>(
          {.name = "exposure",
           .help = "exposure in EV: linear values times 2^EV, -64 to 64",
           .value_name = "EV",
           .reported = true,
           .summarised = true}),
      row<&O::tone_map, &S::output, &OutputSettings::tone_map, Choice<ToneMap>>(
          {.name = "tone_map",
           .help = "PNG/TIFF/JPEG: the tone map before the transfer curve, after the exposure: none, reinhard "
                   "(c / (1 + c)), aces (Narkowicz's fit), khronos-neutral (Khronos PBR Neutral); EXR stays linear",
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::depth_range, &S::output, &OutputSettings::depth_range, Range, increasing_range>(
          {.name = "depth_range",
           .help = "a depth or distance pass as a 16-bit PNG ({pass} outputs): NEAR is 0, FAR (and beyond) 65535",
           .reported = true}),
      row<&O::background, &S::frame, &FrameSettings::background, Color, linear_color>(
          {.name = "background",
           .help = "background R,G,B[,A], linear",
           .default_text = "the scene's",
           .reported = true}),
      row<&O::transparent, &S::frame, &FrameSettings::transparent, Flag>(
          {.name = "transparent",
           .help = "transparent background (alpha 0; adds an alpha channel)",
           .flag = true,
           .reported = true}),
      // The ground-truth passes (docs/passes.md).
      row<&O::passes, &S::frame, &FrameSettings::passes, ChoiceList<PassKind>, distinct_passes>(
          {.name = "pass",
           .help = "a ground-truth pass written beside the colour, repeatable or comma-separated (docs/passes.md)",
           .repeatable = true,
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::normal_space, &S::frame, &FrameSettings::normal_space, Choice<NormalSpace>>(
          {.name = "normal_space",
           .help = "the space of the normal and geometric-normal passes",
           .reported = true,
           .summarised_unless_default = true}),
      row<&O::depth_background, &S::frame, &FrameSettings::depth_background, Number, not_a_number>(
          {.name = "depth_background",
           .help = "the depth and distance passes' value where no surface is",
           .value_name = "V",
           .default_text = "inf",
           .reported = true}),
      // The back-end.
      row<&O::backend, &S::backend, &BackendSettings::kind, Choice<BackendKind>>(
          {.name = "backend",
           .help = "GL back-end: auto, egl-device, egl-surfaceless, egl-pbuffer, osmesa",
           .reported = true}),
      row<&O::device, &S::backend, &BackendSettings::device, Integer, device_index>(
          {.name = "device",
           .help = "EGL device index: only that device is tried (with auto too), so one that does not exist is an "
                   "error",
           .default_text = "auto tries device 0, then the other back-ends",
           .reported = true}),
      row<&O::threads, &S::backend, &BackendSettings::threads, Integer, thread_count>(
          {.name = "threads",
           .help = "threads for the reference engine, PNG encoding and texture decoding (never changes the output); "
                   "1 to 1024",
           .default_text = "the CPUs glint may run on: its affinity mask and cgroup CPU quota",
           .reported = true}),
  };
  return rows;
}
#pragma GCC diagnostic pop

std::string_view scope_words(OptionScope scope) {
  return scope == OptionScope::json ? "JSON scenes" : "glTF files";
}

std::string_view kind_words(SceneKind kind) {
  switch (kind) {
    case SceneKind::builtin:
      return "the built-in JSON scene";
    case SceneKind::json:
      return "a JSON scene";
    case SceneKind::gltf:
      return "a glTF file";
  }
  return "";
}

bool applies(OptionScope scope, SceneKind kind) {
  switch (scope) {
    case OptionScope::any:
      return true;
    case OptionScope::json:
      return kind != SceneKind::gltf;
    case OptionScope::gltf:
      return kind == SceneKind::gltf;
  }
  return true;
}

}  // namespace

void RenderOptions::merge(const RenderOptions& over) {
  for (const OptionRow& option : table()) option.take(*this, over);
  if (over.time_sequence) {
    time_sequence = over.time_sequence;
    time.reset();
  } else if (over.time) {
    time_sequence.reset();
  }
}

std::span<const OptionRow> render_option_table() {
  return table();
}

const OptionRow* find_render_option(std::string_view name) {
  for (const OptionRow& option : table()) {
    if (option.name == name) return &option;
  }
  return nullptr;
}

std::string option_flag(std::string_view name) {
  std::string flag = "--";
  for (char c : name) flag += c == '_' ? '-' : c;
  return flag;
}

std::string option_default_text(const OptionRow& option) {
  if (!option.default_text.empty()) return std::string(option.default_text);
  if (option.flag || option.repeatable) return {};
  return option.text(RenderSettings{});
}

void set_option_from_text(const OptionRow& option, RenderOptions& layer, const std::string& flag,
                          const std::vector<std::string>& values) {
  option.from_text(layer, flag, values);
}

RenderOptions parse_render_block(const json& block, const std::string& file, const std::string& pointer,
                                 bool allow_before_load) {
  std::vector<std::string_view> allowed, elsewhere;
  for (const OptionRow& option : table()) {
    (allow_before_load || !option.before_load ? allowed : elsewhere).push_back(option.name);
  }
  const Reader reader(file);
  reader.check_keys(block, pointer, allowed, "a render block", elsewhere);
  RenderOptions options;
  for (const auto& [key, value] : block.items()) {
    find_render_option(key)->from_json(options, value, file, strict_json::child(pointer, key));
  }
  if (auto problem = find_option_problem(options)) {
    reader.fail(strict_json::child(pointer, problem->option), problem->message);
  }
  return options;
}

std::optional<OptionProblem> find_option_problem(const RenderOptions& options) {
  for (const OptionRow& option : table()) {
    if (auto message = option.problem(options)) return OptionProblem{std::string(option.name), std::move(*message)};
  }
  return std::nullopt;
}

RenderSettings preset_settings(Quality quality) {
  RenderSettings settings;
  FrameSettings& frame = settings.frame;
  frame.quality = quality;
  switch (quality) {
    case Quality::draft:
      frame.msaa = 1;
      frame.texture_lod_bias = -0.5;
      break;
    case Quality::preview:
      frame.texture_lod_bias = -0.5;
      break;
    case Quality::final:
      break;
    case Quality::reference:
      frame.engine = Engine::reference;
      break;
  }
  return settings;
}

RenderSettings resolve_settings(const RenderOptions& options) {
  if (auto problem = find_option_problem(options)) {
    throw UsageError(option_flag(problem->option) + ": " + problem->message);
  }
  RenderSettings settings = preset_settings(options.quality.value_or(Quality::final));
  for (const OptionRow& option : table()) option.resolve(options, settings);
  return settings;
}

void check_options_apply(const RenderOptions& options, SceneKind kind, const std::string& scene_name) {
  for (const OptionRow& option : table()) {
    if (!option.is_set(options) || applies(option.scope, kind)) continue;
    throw UsageError(fmt::format("{} applies to {} only ({} is {})", option_flag(option.name),
                                 scope_words(option.scope), scene_name, kind_words(kind)),
                     option.scope == OptionScope::json ? "for a glTF file use --look-from, --camera, --scene" : "");
  }
}

json settings_json(const RenderSettings& settings) {
  json out = json::object();
  for (const OptionRow& option : table()) {
    if (!option.reported) continue;
    if (auto value = option.report(settings)) out[std::string(option.name)] = std::move(*value);
  }
  return out;
}

std::string settings_summary(const RenderSettings& settings) {
  static const RenderSettings defaults;
  std::string summary;
  const bool reference = settings.frame.engine == Engine::reference;
  for (const OptionRow& option : table()) {
    // Only what made the pixels (issue 29: the reference engine's images said msaa=4).
    if ((reference && option.gl_engine_only) || (!reference && option.reference_engine_only)) continue;
    if (option.name == "gamma" && settings.output.transfer != Transfer::gamma) continue;  // the sRGB curve has none
    const bool shown =
        option.summarised || (option.summarised_unless_default && option.text(settings) != option.text(defaults));
    if (shown) summary += fmt::format("{}{}={}", summary.empty() ? "" : " ", option.name, option.text(settings));
  }
  return summary;
}

}  // namespace glint
