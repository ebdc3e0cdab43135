#pragma once
// The render options table: one row per option (its name, the RenderOptions member it fills, the settings
// member it resolves to, how its value is parsed and checked, its default, its help text and which scenes it
// applies to). Everything else is derived from the rows: the command line's bindings and --help defaults
// (cli/option_parsing.cpp), a scene's or a batch job's render block, merging of layers, validation, the
// --json "settings" object and the settings summary written into image metadata. Adding an option is one row
// (render_options.cpp) plus its use. docs/dev/architecture.md, "The render options table".
//
// Names are the long option names with '-' written '_': "bit_depth" is --bit-depth on the command line and
// "bit_depth" in a render block or batch job.
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/render_option_layer.h"
#include "renderer/base/settings.h"

namespace glint {

// Which scenes an option means something for. An option set for a scene it does not apply to is an error.
enum class OptionScope { any, json, gltf };
enum class SceneKind { builtin, json, gltf };

struct OptionRow {
  std::string_view name;        // "bit_depth"
  char short_name = 0;          // 'W' for -W, or 0
  std::string_view deprecated;  // an old name still accepted with a warning ("attenuation"), or empty
  std::string_view help;
  std::string_view value_name;    // how --help shows the value: "N", "X,Y,Z", "rgba8|rgba16f|rgba32f"
  std::string_view default_text;  // --help's default where RenderSettings{} cannot say it ("the scene's")
  OptionScope scope = OptionScope::any;
  bool before_load = false;  // chooses what the scene yields: not in a scene's render block
  // Chooses the engine or a preset of knobs, or only how image files are encoded (OutputSettings, set from the
  // row's settings member): what `glint tradeoff` measures or never writes, so it has no such option.
  bool chooses_quality = false;
  bool encoding = false;
  // A knob of one engine only: given with the other it is an error, and an image's settings leave it out.
  bool gl_engine_only = false;
  bool reference_engine_only = false;
  bool flag = false;        // takes no value on the command line (--transparent); true/false elsewhere
  bool repeatable = false;  // --set: every value given is kept, in order
  bool reported = false;    // in the --json "settings" object (when set, for options without a default)
  bool summarised = false;  // in the settings summary of image metadata
  // Summarised only away from its default, so that the summary of a render that does not use a newer option is
  // the one images have always carried (--ssaa).
  bool summarised_unless_default = false;

  // Derived from the member and its value kind (render_options.cpp); callers use the functions below.
  bool (*is_set)(const RenderOptions&) = nullptr;
  void (*take)(RenderOptions& into, const RenderOptions& from) = nullptr;
  void (*from_text)(RenderOptions&, const std::string& flag, const std::vector<std::string>& values) = nullptr;
  void (*from_json)(RenderOptions&, const nlohmann::json& value, const std::string& file,
                    const std::string& pointer) = nullptr;
  std::optional<std::string> (*problem)(const RenderOptions&) = nullptr;
  void (*resolve)(const RenderOptions&, RenderSettings&) = nullptr;
  std::optional<nlohmann::json> (*report)(const RenderSettings&) = nullptr;  // nothing: unset
  std::string (*text)(const RenderSettings&) = nullptr;                      // the value as the command line spells it
};

// Every option, in the order --help lists them.
std::span<const OptionRow> render_option_table();
const OptionRow* find_render_option(std::string_view name);

// "bit_depth" -> "--bit-depth": how the command line spells an option's name.
std::string option_flag(std::string_view name);
// What --help shows as the default ("4", "rgba32f", "the scene's, else 800"); empty for flags.
std::string option_default_text(const OptionRow& row);

// Sets the row's value in `layer` from the command line's text (every value given, in order; the last counts
// unless the row is repeatable). Throws UsageError naming `flag`.
void set_option_from_text(const OptionRow& row, RenderOptions& layer, const std::string& flag,
                          const std::vector<std::string>& values);

// A "render" block (a scene's, or a batch job's when `allow_before_load`): every key is an option's name.
// Unknown keys, wrong types and out-of-range values are InputErrors at `pointer` + "/key" in `file`.
RenderOptions parse_render_block(const nlohmann::json& block, const std::string& file, const std::string& pointer,
                                 bool allow_before_load = false);

// A value of a layer that resolve_settings would refuse. `option` is the option's name ("bit_depth"), so
// each caller can word the location its own way: "--bit-depth" on the command line, "/render/bit_depth" in a
// scene.
struct OptionProblem {
  std::string option;
  std::string message;
};
// The first value out of range in the layer (in table order), or nothing when all are usable.
std::optional<OptionProblem> find_option_problem(const RenderOptions& options);

// The settings a preset starts from (docs/quality.md, "Quality presets"): final is RenderSettings{}; the others change
// the frame's knobs only.
RenderSettings preset_settings(Quality quality);

// Applies the layer to its preset's settings (final unless the layer sets `quality`); throws UsageError naming the
// flag for a value out of range.
RenderSettings resolve_settings(const RenderOptions& options);

// Throws UsageError for the first option set in the layer that does not apply to a scene of `kind`;
// `scene_name` is what the message calls the scene.
void check_options_apply(const RenderOptions& options, SceneKind kind, const std::string& scene_name);

// The reported options with their resolved values: the --json "settings" object.
nlohmann::json settings_json(const RenderSettings& settings);
// "msaa=4 precision=rgba32f ...": the summarised options as the command line spells them.
std::string settings_summary(const RenderSettings& settings);

}  // namespace glint
