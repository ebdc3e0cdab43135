#pragma once
// Strict JSON for every JSON input glint reads (scenes, glTF's JSON chunk, render blocks, batch manifests):
// duplicate keys, numbers beyond double and syntax errors are InputErrors with a JSON pointer or line and
// column, and Reader gives typed access to a parsed document in which every failure names the pointer of the
// offending value (RFC 6901) and suggests the nearest name for a typo.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/glm.hpp>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "renderer/base/errors.h"

namespace glint {

// Handed each element of a streamed array as soon as it is parsed, with its index; it may keep the element (move it).
using ElementSink = std::function<void(std::size_t index, nlohmann::json& element)>;

struct StrictJsonOptions {
  // Tokens (strings and numbers, as written) longer than this are refused before any parsing, naming their line and
  // column and `tokens_are` ("a JSON scene's strings are names and paths, of"): nlohmann's lexer keeps two growing
  // copies of every token, so a 200 MB string would cost over a gigabyte to refuse once read (docs/robustness.md, "Bad
  // and hostile files"). 0: no limit (glTF, whose data: URIs are legitimately hundreds of megabytes).
  std::size_t max_token_bytes = 0;
  std::string_view tokens_are;
  // The array at the document's top-level key `streamed_key` goes to `sink` element by element and is left empty
  // in the document: a section of millions of small objects never exists as a whole document.
  std::string_view streamed_key;
  ElementSink sink;
};

// Parses JSON text strictly: syntax errors (a NUL byte anywhere, anything but whitespace after the document) are
// InputErrors with line and column, duplicate keys and numbers out of double range are InputErrors at the pointer
// of the offending value.
nlohmann::json parse_json_strictly(std::string_view text, const std::string& display_name,
                                   const StrictJsonOptions& options = {});

// The token check of StrictJsonOptions::max_token_bytes on its own: one pass of memchr over the strings, and a byte
// loop over what lies between them for runs of number characters.
void refuse_long_tokens(std::string_view text, const std::string& display_name, std::size_t max_bytes,
                        std::string_view tokens_are);

// The JSON text of `value` for glint's reports, messages and metadata. A string that is not UTF-8 (a file name in
// Latin-1, a --set value) comes from the system, not from a parsed document, so its bad bytes are written as U+FFFD
// rather than refused (nlohmann::json's dump() would throw).
std::string json_text(const nlohmann::json& value, int indent = -1);

namespace strict_json {

using nlohmann::json;

// The pointer of a member or an element of the value at `pointer` ('~' and '/' escaped as RFC 6901 says; a key of
// more than 160 bytes shortened as messages show it).
std::string child(const std::string& pointer, std::string_view key);
std::string child(const std::string& pointer, std::size_t index);

// Levenshtein distance, for spelling suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

// "an object", "the string \"x\"", "the number 4": what a value is, for messages.
std::string describe(const json& value);

// The candidate a typo most likely meant, if any is close enough to be worth suggesting.
template <typename Names>
std::optional<std::string> nearest_name(std::string_view typed, const Names& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : candidates) {
    const std::size_t distance = edit_distance(typed, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = std::string(candidate);
    }
  }
  const std::size_t tolerance = std::max<std::size_t>(2, typed.size() / 3);
  if (best && best_distance <= tolerance && best_distance < typed.size()) return best;
  // Abbreviations and extensions ("deg" for "degrees", "color" for "color_space") are far apart by edits.
  if (typed.size() >= 3) {
    for (const auto& candidate : candidates) {
      const std::string_view name(candidate);
      if (name.size() >= 3 && (name.starts_with(typed) || typed.starts_with(name))) return std::string(name);
    }
  }
  return std::nullopt;
}

template <typename Names>
std::string join(const Names& names) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

// Typed access to a document, every failure an InputError at the pointer of the value.

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& pointer, const std::string& message, const std::string& hint = {}) const {
    throw InputError(file_, pointer, message, hint);
  }

  const json& object(const json& value, const std::string& pointer) const {
    if (!value.is_object()) fail(pointer, fmt::format("expected an object, got {}", describe(value)));
    return value;
  }

  // Rejects keys outside `allowed`. A key in `elsewhere` (valid for a sibling kind, e.g. attenuation on a
  // directional light) gets a message saying so rather than a spelling suggestion.
  void check_keys(const json& value, const std::string& pointer, std::initializer_list<std::string_view> allowed,
                  std::string_view what, std::initializer_list<std::string_view> elsewhere = {}) const {
    check_keys(value, pointer, std::span(allowed.begin(), allowed.size()), what,
               std::span(elsewhere.begin(), elsewhere.size()));
  }
  void check_keys(const json& value, const std::string& pointer, std::span<const std::string_view> allowed,
                  std::string_view what, std::span<const std::string_view> elsewhere) const {
    object(value, pointer);
    for (const auto& item : value.items()) {
      const std::string& key = item.key();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const std::string key_pointer = child(pointer, key);
      if (std::find(elsewhere.begin(), elsewhere.end(), key) != elsewhere.end()) {
        fail(key_pointer, fmt::format("{} has no \"{}\" (its keys: {})", what, key, join(allowed)));
      }
      if (auto suggestion = nearest_name(key, allowed)) {
        fail(key_pointer, fmt::format("unknown key (did you mean \"{}\"?)", *suggestion));
      }
      fail(key_pointer, fmt::format("unknown key ({} takes: {})", what, join(allowed)));
    }
  }

  static const json* find(const json& object, std::string_view key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  const json& required(const json& object, const std::string& pointer, std::string_view key) const {
    if (const json* value = find(object, key)) return *value;
    fail(pointer, fmt::format("missing required key \"{}\"", key));
  }

  double number(const json& value, const std::string& pointer) const {
    if (!value.is_number()) fail(pointer, fmt::format("expected a number, got {}", describe(value)));
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(pointer, fmt::format("must be a finite number, got {}", x));
    return x;
  }

  // Integers may be written 4 or 4.0 (JSON Schema counts both as integers); the range check names the key.
  int integer(const json& value, const std::string& pointer, int min, int max) const {
    if (!value.is_number()) fail(pointer, fmt::format("expected an integer, got {}", describe(value)));
    const double x = value.get<double>();
    if (!std::isfinite(x) || std::floor(x) != x)
      fail(pointer, fmt::format("expected an integer, got {}", json_text(value)));
    if (x < min || x > max) fail(pointer, fmt::format("must be between {} and {}, got {}", min, max, json_text(value)));
    return static_cast<int>(x);
  }

  std::string string(const json& value, const std::string& pointer) const { return string_ref(value, pointer); }
  // The same, without the copy: valid as long as `value` is.
  const std::string& string_ref(const json& value, const std::string& pointer) const {
    if (!value.is_string()) fail(pointer, fmt::format("expected a string, got {}", describe(value)));
    return value.get_ref<const std::string&>();
  }

  bool boolean(const json& value, const std::string& pointer) const {
    if (!value.is_boolean()) fail(pointer, fmt::format("expected true or false, got {}", describe(value)));
    return value.get<bool>();
  }

  const json& array(const json& value, const std::string& pointer, std::size_t min_size, std::size_t max_size,
                    std::string_view elements) const {
    if (!value.is_array()) fail(pointer, fmt::format("expected an array of {}, got {}", elements, describe(value)));
    if (value.size() < min_size || value.size() > max_size) {
      const std::string count =
          min_size == max_size ? std::to_string(min_size) : fmt::format("{} to {}", min_size, max_size);
      fail(pointer, fmt::format("expected {} {}, got {}", count, elements, value.size()));
    }
    return value;
  }

  std::vector<double> numbers(const json& value, const std::string& pointer, std::size_t min_size,
                              std::size_t max_size) const {
    array(value, pointer, min_size, max_size, "numbers");
    std::vector<double> out;
    out.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
      // The element's pointer is made only for its message: a scene of 10^6 instances reads 3 10^6 numbers.
      const double* x = value[i].get_ptr<const double*>();
      out.push_back(x != nullptr && std::isfinite(*x) ? *x : number(value[i], child(pointer, i)));
    }
    return out;
  }

  glm::dvec3 vec3(const json& value, const std::string& pointer) const {
    if (value.is_array() && value.size() == 3) {
      const double* x = value[0].get_ptr<const double*>();
      const double* y = value[1].get_ptr<const double*>();
      const double* z = value[2].get_ptr<const double*>();
      if (x != nullptr && y != nullptr && z != nullptr && std::isfinite(*x) && std::isfinite(*y) && std::isfinite(*z))
        return {*x, *y, *z};
    }
    const std::vector<double> v = numbers(value, pointer, 3, 3);
    return {v[0], v[1], v[2]};
  }

  // [r, g, b] or [r, g, b, a]; alpha defaults to 1.
  glm::dvec4 rgba(const json& value, const std::string& pointer) const {
    const std::vector<double> v = numbers(value, pointer, 3, 4);
    return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0};
  }

  // The index of the string value among `names`; an unknown one fails with the nearest name suggested.
  std::size_t choice_index(const json& value, const std::string& pointer,
                           std::span<const std::string_view> names) const {
    const std::string text = string(value, pointer);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == text) return i;
    }
    if (auto suggestion = nearest_name(text, names)) {
      fail(pointer,
           fmt::format("unknown value \"{}\" (did you mean \"{}\"?)", shortened_for_message(text), *suggestion));
    }
    fail(pointer, fmt::format("unknown value \"{}\" (expected one of: {})", shortened_for_message(text), join(names)));
  }

  template <typename Enum>
  Enum choice(const json& value, const std::string& pointer,
              std::initializer_list<std::pair<std::string_view, Enum>> choices) const {
    const std::string text = string(value, pointer);
    std::vector<std::string_view> names;
    for (const auto& [name, result] : choices) {
      if (name == text) return result;
      names.push_back(name);
    }
    if (auto suggestion = nearest_name(text, names)) {
      fail(pointer,
           fmt::format("unknown value \"{}\" (did you mean \"{}\"?)", shortened_for_message(text), *suggestion));
    }
    fail(pointer, fmt::format("unknown value \"{}\" (expected one of: {})", shortened_for_message(text), join(names)));
  }

 private:
  std::string file_;
};

}  // namespace strict_json
}  // namespace glint
