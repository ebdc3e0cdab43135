#pragma once
// The value kinds of render_options.cpp's option table: how one kind of value is read from the command line and from
// JSON, and written back. Internal to the option table (renderer/base/render_options.cpp), apart so that neither file
// outgrows what a reader takes in.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <glm/glm.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/base/render_option_layer.h"
#include "renderer/base/strict_json.h"

namespace glint::option_values {

using nlohmann::json;
using strict_json::Reader;

inline std::vector<double> parse_numbers(const std::string& flag, const std::string& text, std::size_t min_count,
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

inline std::string join_numbers(std::initializer_list<double> values) {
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

}  // namespace glint::option_values
