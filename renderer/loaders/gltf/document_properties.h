#pragma once
// The property readers of the glTF document check (document.cpp): each reads one property of a JSON object, checks
// its type and range, and fails with the file and the JSON pointer of the offending value, as glTF-Validator words it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "renderer/base/errors.h"

namespace glint::gltf_document {

using nlohmann::json;

inline std::string join(const std::string& pointer, std::string_view key) {
  return fmt::format("{}/{}", pointer, key);
}
inline std::string join(const std::string& pointer, std::size_t index) {
  return fmt::format("{}/{}", pointer, index);
}

// The document being checked and the readers of its properties.
class DocumentProperties {
 public:
  // `file` names the document in messages.
  DocumentProperties(const json& doc, std::string file) : doc_(doc), file_(std::move(file)) {}

 protected:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw InputError(file_, pointer.empty() ? "/" : pointer, message);
  }

  static const json* find(const json& object, std::string_view key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  // object.extensions[name], when present.
  static const json* extension(const json& object, std::string_view name) {
    const json* extensions = find(object, "extensions");
    return extensions ? find(*extensions, name) : nullptr;
  }

  bool uses(std::string_view name) const {
    const json* used = find(doc_, "extensionsUsed");
    return used && used->is_array() && std::find(used->begin(), used->end(), name) != used->end();
  }

  std::size_t size_of(const char* collection) const {
    const json* found = find(doc_, collection);
    return found ? found->size() : 0;
  }

  template <typename Check>
  void each(const char* collection, Check check) {
    const json* found = find(doc_, collection);
    if (!found) return;
    for (std::size_t i = 0; i < found->size(); ++i) check((*found)[i], fmt::format("/{}/{}", collection, i), i);
  }

  // An integer property in [low, high]; nullopt when absent and not required.
  std::optional<std::int64_t> integer(const json& object, const std::string& pointer, std::string_view key,
                                      std::int64_t low, std::int64_t high, bool required = false) const {
    const json* value = find(object, key);
    const std::string at = join(pointer, key);
    if (!value) {
      if (required) fail(pointer, fmt::format("property '{}' must be defined", key));
      return std::nullopt;
    }
    if (!value->is_number_integer()) {
      // 2.0 and 2 are the same JSON number, but the validator (INTEGER_WRITTEN_AS_FLOAT) and tinygltf want
      // integers written as such.
      fail(at, fmt::format("must be an integer, got {}", value->dump()));
    }
    if (value->is_number_unsigned() && value->get<std::uint64_t>() > static_cast<std::uint64_t>(high)) {
      fail(at, fmt::format("value {} is out of range [{}, {}]", value->dump(), low, high));
    }
    const std::int64_t v = value->get<std::int64_t>();
    if (v < low || v > high) fail(at, fmt::format("value {} is out of range [{}, {}]", v, low, high));
    return v;
  }

  std::optional<double> number(const json& object, const std::string& pointer, std::string_view key, double low,
                               double high, bool required = false) const {
    const json* value = find(object, key);
    if (!value) {
      if (required) fail(pointer, fmt::format("property '{}' must be defined", key));
      return std::nullopt;
    }
    if (!value->is_number()) fail(join(pointer, key), fmt::format("must be a number, got {}", value->dump()));
    const double v = value->get<double>();
    if (!std::isfinite(v) || v < low || v > high) {
      fail(join(pointer, key), fmt::format("value {} is out of range [{}, {}]", v, low, high));
    }
    return v;
  }

  // An array of `length` finite numbers in [low, high] (any length when length is 0).
  void numbers(const json& object, const std::string& pointer, std::string_view key, std::size_t length,
               double low = -std::numeric_limits<double>::max(),
               double high = std::numeric_limits<double>::max()) const {
    const json* value = find(object, key);
    if (!value) return;
    const std::string at = join(pointer, key);
    if (!value->is_array() || (length != 0 && value->size() != length)) {
      fail(at, length ? fmt::format("must be an array of {} numbers", length) : "must be an array of numbers");
    }
    for (std::size_t i = 0; i < value->size(); ++i) {
      const json& element = (*value)[i];
      if (!element.is_number()) fail(join(at, i), "must be a number");
      const double v = element.get<double>();
      if (!std::isfinite(v) || v < low || v > high) fail(join(at, i), fmt::format("value {} is out of range", v));
    }
  }

  std::optional<std::string> string(const json& object, const std::string& pointer, std::string_view key,
                                    bool required = false) const {
    const json* value = find(object, key);
    if (!value) {
      if (required) fail(pointer, fmt::format("property '{}' must be defined", key));
      return std::nullopt;
    }
    if (!value->is_string()) fail(join(pointer, key), "must be a string");
    return value->get<std::string>();
  }

  void one_of(const json& object, const std::string& pointer, std::string_view key,
              std::initializer_list<std::string_view> allowed, bool required = false) const {
    const auto value = string(object, pointer, key, required);
    if (!value) return;
    if (std::find(allowed.begin(), allowed.end(), *value) == allowed.end()) {
      std::string list;
      for (std::string_view a : allowed) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", a);
      fail(join(pointer, key), fmt::format("invalid value {}; valid values are {}", quoted_for_message(*value), list));
    }
  }

  void integer_in(const json& object, const std::string& pointer, std::string_view key,
                  std::initializer_list<std::int64_t> allowed, bool required = false) const {
    const auto value = integer(object, pointer, key, std::numeric_limits<std::int64_t>::min(),
                               std::numeric_limits<std::int64_t>::max(), required);
    if (value && std::find(allowed.begin(), allowed.end(), *value) == allowed.end()) {
      fail(join(pointer, key), fmt::format("invalid value {}", *value));
    }
  }

  // An index into `collection`; returns it when present.
  std::optional<std::size_t> reference(const json& object, const std::string& pointer, std::string_view key,
                                       const char* collection, bool required = false) const {
    const json* value = find(object, key);
    if (!value) {
      if (required) fail(pointer, fmt::format("property '{}' must be defined", key));
      return std::nullopt;
    }
    return index_value(*value, join(pointer, key), collection);
  }

  std::size_t index_value(const json& value, const std::string& at, const char* collection) const {
    if (!value.is_number_integer() ||
        (value.is_number_integer() && !value.is_number_unsigned() && value.get<std::int64_t>() < 0)) {
      fail(at, fmt::format("must be a non-negative integer index, got {}", value.dump()));
    }
    const std::uint64_t index = value.get<std::uint64_t>();
    if (index >= size_of(collection)) {
      fail(at, fmt::format("unresolved reference {}: there are {} {}", index, size_of(collection), collection));
    }
    return static_cast<std::size_t>(index);
  }

  const json& doc_;
  std::string file_;
};

}  // namespace glint::gltf_document
