#include "renderer/base/render_options.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>

#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"

namespace glint {
namespace {

using nlohmann::json;
using strict_json::Reader;

// ---------------------------------------------------------------------------------------------------------
// Value kinds: how one kind of value is read from the command line and from JSON, and written back.

std::vector<double> parse_numbers(const std::string& flag, const std::string& text, std::size_t min_count,
                                  std::size_t max_count) {
  std::vector<double> numbers;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    // "1, 2, 3" as a shell user quotes it: blanks around a number are not part of it.
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    double value = 0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || error != std::errc() || end != item.data() + item.size() || !std::isfinite(value)) {
      throw UsageError(fmt::format("{}: '{}' is not a finite number", flag, item));
    }
    numbers.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (numbers.size() < min_count || numbers.size() > max_count) {
    throw UsageError(min_count == max_count ? fmt::format("{}: expected {} comma-separated numbers, got {}", flag,
                                                          min_count, numbers.size())
                                            : fmt::format("{}: expected {} to {} comma-separated numbers, got {}", flag,
                                                          min_count, max_count, numbers.size()));
  }
  return numbers;
}

std::string join_numbers(std::initializer_list<double> values) {
  std::string text;
  for (double value : values) text += fmt::format("{}{}", text.empty() ? "" : ",", value);
  return text;
}

struct Integer {
  using type = int;
  static constexpr std::string_view value_name = "N";
  static int parse(const std::string& flag, const std::string& text) {
    int value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || end != text.data() + text.size() ||
        (error != std::errc() && error != std::errc::result_out_of_range)) {
      throw UsageError(fmt::format("{}: '{}' is not a whole number", flag, text));
    }
    if (error == std::errc::result_out_of_range)
      throw OutOfRange{text[0] == '-' ? std::numeric_limits<int>::min() : std::numeric_limits<int>::max()};
    return value;
  }
  // A whole number beyond an int: the row says what its range is (from_text).
  struct OutOfRange {
    int nearest;
  };
  static int read(const Reader& reader, const json& value, const std::string& pointer) {
    return reader.integer(value, pointer, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  }
  static json to_json(int value) { return value; }
  static std::string to_text(int value) { return fmt::format("{}", value); }
};

struct Number {
  using type = double;
  static constexpr std::string_view value_name = "X";
  static double parse(const std::string& flag, const std::string& text) { return parse_numbers(flag, text, 1, 1)[0]; }
  static double read(const Reader& reader, const json& value, const std::string& pointer) {
    return reader.number(value, pointer);
  }
  static json to_json(double value) { return value; }
  static std::string to_text(double value) { return fmt::format("{}", value); }
};

struct Vector3 {
  using type = glm::dvec3;
  static constexpr std::string_view value_name = "X,Y,Z";
  static glm::dvec3 parse(const std::string& flag, const std::string& text) {
    const std::vector<double> v = parse_numbers(flag, text, 3, 3);
    return {v[0], v[1], v[2]};
  }
  static glm::dvec3 read(const Reader& reader, const json& value, const std::string& pointer) {
    return reader.vec3(value, pointer);
  }
  static json to_json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
  static std::string to_text(const glm::dvec3& v) { return join_numbers({v.x, v.y, v.z}); }
};

// Seconds, or on the command line a sequence START:END:STEP (glint render: docs/cli.md, "Sequences"), which sets
// RenderOptions::time_sequence instead.
struct SecondsOrSequence : Number {
  static constexpr std::string_view value_name = "T|START:END:STEP";
  static void from_text(RenderOptions& layer, const std::string& flag, const std::vector<std::string>& values) {
    const std::string& text = values.back();
    if (text.find(':') == std::string::npos) {
      layer.time = Number::parse(flag, text);
      layer.time_sequence.reset();
      return;
    }
    std::string commas = text;
    std::replace(commas.begin(), commas.end(), ':', ',');
    std::vector<double> v;
    try {
      v = parse_numbers(flag, commas, 3, 3);
    } catch (const UsageError&) {
      throw UsageError(fmt::format("{}: '{}' is neither seconds nor START:END:STEP", flag, text));
    }
    const TimeSequence sequence{v[0], v[1], v[2]};
    if (!(sequence.step > 0.0) || sequence.end < sequence.start)
      throw UsageError(fmt::format("{} {}: a sequence needs STEP > 0 and END >= START", flag, text));
    if (sequence.frames() > max_sequence_frames)
      throw UsageError(fmt::format("{} {}: {} frames, more than the {} a sequence may have", flag, text,
                                   sequence.frames(), max_sequence_frames));
    layer.time_sequence = sequence;
    layer.time.reset();
  }
};

// NEAR,FAR.
struct Range {
  using type = glm::dvec2;
  static constexpr std::string_view value_name = "NEAR,FAR";
  static glm::dvec2 parse(const std::string& flag, const std::string& text) {
    const std::vector<double> v = parse_numbers(flag, text, 2, 2);
    return {v[0], v[1]};
  }
  static glm::dvec2 read(const Reader& reader, const json& value, const std::string& pointer) {
    reader.array(value, pointer, 2, 2, "numbers");
    return {reader.number(value[0], strict_json::child(pointer, 0)),
            reader.number(value[1], strict_json::child(pointer, 1))};
  }
  static json to_json(const glm::dvec2& v) { return {v.x, v.y}; }
  static std::string to_text(const glm::dvec2& v) { return join_numbers({v.x, v.y}); }
};

// R,G,B or R,G,B,A; alpha defaults to 1.
struct Color {
  using type = glm::dvec4;
  static constexpr std::string_view value_name = "R,G,B[,A]";
  static glm::dvec4 parse(const std::string& flag, const std::string& text) {
    const std::vector<double> v = parse_numbers(flag, text, 3, 4);
    return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0};
  }
  static glm::dvec4 read(const Reader& reader, const json& value, const std::string& pointer) {
    return reader.rgba(value, pointer);
  }
  static json to_json(const glm::dvec4& c) { return {c.x, c.y, c.z, c.w}; }
  static std::string to_text(const glm::dvec4& c) { return join_numbers({c.x, c.y, c.z, c.w}); }
};

// One of an enum's spellings (settings.h); the spellings are listed in declaration order.
template <typename Enum>
struct Choice {
  using type = Enum;
  static std::string_view names() {
    static const std::string joined = [] {
      std::string text;
      for (std::string_view name : spellings(Enum{})) text += fmt::format("{}{}", text.empty() ? "" : "|", name);
      return text;
    }();
    return joined;
  }
  static Enum parse(const std::string& flag, const std::string& text) {
    const std::vector<std::string_view> names = spellings(Enum{});
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == text) return static_cast<Enum>(i);
    }
    if (auto suggestion = strict_json::nearest_name(text, names)) {
      throw UsageError(fmt::format("{}: unknown value '{}' (did you mean '{}'?)", flag, text, *suggestion));
    }
    throw UsageError(fmt::format("{}: unknown value '{}' (expected one of: {})", flag, text, strict_json::join(names)));
  }
  static Enum read(const Reader& reader, const json& value, const std::string& pointer) {
    const std::vector<std::string_view> names = spellings(Enum{});
    return static_cast<Enum>(reader.choice_index(value, pointer, names));
  }
  static json to_json(Enum value) { return to_string(value); }
  static std::string to_text(Enum value) { return std::string(to_string(value)); }
};

// on|off on the command line, true/false in JSON.
struct OnOff {
  using type = bool;
  static constexpr std::string_view value_name = "on|off";
  static bool parse(const std::string& flag, const std::string& text) {
    if (text == "on") return true;
    if (text == "off") return false;
    throw UsageError(fmt::format("{}: expected on or off, got '{}'", flag, text));
  }
  // A boolean, or the command line's own words "on" and "off", so that a render block can be written either way.
  static bool read(const Reader& reader, const json& value, const std::string& pointer) {
    if (value.is_string() && (value == "on" || value == "off")) return value == "on";
    if (value.is_string()) {
      reader.fail(pointer,
                  fmt::format("expected true, false, \"on\" or \"off\", got \"{}\"", value.get<std::string>()));
    }
    return reader.boolean(value, pointer);
  }
  static json to_json(bool value) { return value; }
  static std::string to_text(bool value) { return value ? "on" : "off"; }
};

// A flag on the command line (present: true), true/false in JSON.
struct Flag : OnOff {
  static bool read(const Reader& reader, const json& value, const std::string& pointer) {
    return reader.boolean(value, pointer);
  }
  static constexpr std::string_view value_name = "";
  static bool parse(const std::string& /*flag*/, const std::string& /*text*/) { return true; }
};

struct Text {
  using type = std::string;
  static constexpr std::string_view value_name = "TEXT";
  static std::string parse(const std::string& /*flag*/, const std::string& text) { return text; }
  static std::string read(const Reader& reader, const json& value, const std::string& pointer) {
    return reader.string(value, pointer);
  }
  static json to_json(const std::string& value) { return value; }
  static std::string to_text(const std::string& value) { return value; }
};

// Repeatable: every value given, in order; a JSON array of strings.
struct TextList {
  using type = std::vector<std::string>;
  static constexpr std::string_view value_name = "PATH=VALUE";
  static std::vector<std::string> read(const Reader& reader, const json& value, const std::string& pointer) {
    reader.array(value, pointer, 0, std::numeric_limits<std::size_t>::max(), "strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < value.size(); ++i)
      out.push_back(reader.string(value[i], strict_json::child(pointer, i)));
    return out;
  }
  static json to_json(const std::vector<std::string>& value) { return value; }
  static std::string to_text(const std::vector<std::string>& value) {
    std::string text;
    for (const std::string& item : value) text += fmt::format("{}{}", text.empty() ? "" : " ", item);
    return text;
  }
};

// Repeatable: one of an enum's spellings per value, or several separated by commas ("depth,normal"), every one kept
// in order; in JSON a string or an array of strings. The command line spells the whole list with commas.
template <typename Enum>
struct ChoiceList {
  using type = std::vector<Enum>;
  static std::string_view names() { return Choice<Enum>::names(); }
  static std::vector<Enum> parse_all(const std::string& flag, const std::vector<std::string>& values) {
    std::vector<Enum> out;
    for (const std::string& value : values) {
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t comma = std::min(value.find(',', start), value.size());
        out.push_back(Choice<Enum>::parse(flag, value.substr(start, comma - start)));
        start = comma + 1;
      }
    }
    return out;
  }
  static std::vector<Enum> read(const Reader& reader, const json& value, const std::string& pointer) {
    if (value.is_string()) return {Choice<Enum>::read(reader, value, pointer)};
    reader.array(value, pointer, 1, std::numeric_limits<std::size_t>::max(), "strings");
    std::vector<Enum> out;
    for (std::size_t i = 0; i < value.size(); ++i)
      out.push_back(Choice<Enum>::read(reader, value[i], strict_json::child(pointer, i)));
    return out;
  }
  static json to_json(const std::vector<Enum>& value) {
    json list = json::array();
    for (Enum item : value) list.push_back(to_string(item));
    return list;
  }
  static std::string to_text(const std::vector<Enum>& value) {
    std::string text;
    for (Enum item : value) text += fmt::format("{}{}", text.empty() ? "" : ",", to_string(item));
    return text;
  }
};

// ---------------------------------------------------------------------------------------------------------
// Range checks. Each returns the message for a value the renderer cannot use.

using Problem = std::optional<std::string>;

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
