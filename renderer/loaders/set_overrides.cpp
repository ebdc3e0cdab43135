#include "renderer/loaders/set_overrides.h"

#include <fmt/format.h>

#include <charconv>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"

namespace glint {

using nlohmann::json;
using strict_json::child;
using strict_json::describe;

namespace {

using PathStep = std::variant<std::string, std::size_t>;

std::vector<PathStep> parse_set_path(std::string_view path, const std::string& assignment) {
  auto malformed = [&](const std::string& why) -> UsageError {
    return UsageError(fmt::format("--set {}: {}", assignment, why),
                      "write --set PATH=VALUE with PATH like lights[0].attenuation or materials.crate.color");
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  bool expect_key = true;  // the path starts with a key, and a '.' is followed by one
  while (i < path.size()) {
    if (path[i] == '[') {
      if (steps.empty()) throw malformed("the path must start with a key");
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) throw malformed("unclosed '['");
      const std::string_view digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        throw malformed(fmt::format("\"[{}]\" is not an array index", digits));
      }
      if (digits.size() > 9) throw malformed(fmt::format("array index {} is too large", digits));
      steps.emplace_back(static_cast<std::size_t>(std::stoul(std::string(digits))));
      i = close + 1;
      expect_key = false;
      continue;
    }
    if (path[i] == '.') {
      if (expect_key) throw malformed("empty key in the path");
      ++i;
      expect_key = true;
      if (i == path.size()) throw malformed("the path ends with '.'");
      continue;
    }
    if (path[i] == ']') throw malformed("unexpected ']'");
    if (!expect_key) throw malformed(fmt::format("expected '.' or '[' before \"{}\"", path.substr(i)));
    const std::size_t end = path.find_first_of(".[]", i);
    const std::string_view key = path.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i);
    if (key.empty()) throw malformed(fmt::format("unexpected '{}'", path[i]));
    steps.emplace_back(std::string(key));
    i += key.size();
    expect_key = false;
  }
  if (steps.empty()) throw malformed("empty path");
  return steps;
}

// Applies the assignment and returns the JSON pointer it wrote.
}  // namespace

std::string apply_set_override(json& doc, const std::string& assignment, const std::string& file) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw UsageError(fmt::format("--set {}: expected PATH=VALUE", assignment),
                     "for example --set lights[0].attenuation=0.5");
  }
  const std::vector<PathStep> steps = parse_set_path(std::string_view(assignment).substr(0, equals), assignment);
  const std::string text = assignment.substr(equals + 1);
  // A JSON value, else the text as a string ("--set textures.crate.file=wood.png"); but a number too large for a
  // double is out of range, as it is in a file, never the string "1e999".
  json value;
  try {
    value = json::parse(text);
  } catch (const json::out_of_range&) {
    throw UsageError(fmt::format("--set {}: number {} is out of range (beyond a double)", assignment, text));
  } catch (const json::parse_error&) {
    value = text;
  }

  // Work on a copy so that a failed assignment leaves the document untouched (a key step creates keys).
  json updated = doc;
  json* node = &updated;
  std::string pointer;
  for (const PathStep& step : steps) {
    if (const auto* key = std::get_if<std::string>(&step)) {
      if (node->is_null()) *node = json::object();
      if (!node->is_object()) {
        throw UsageError(fmt::format("--set {}: {} in {} is {}, not an object, so it has no key \"{}\"", assignment,
                                     pointer.empty() ? "the document" : pointer, file, describe(*node), *key));
      }
      node = &(*node)[*key];
      pointer = child(pointer, *key);
    } else {
      const std::size_t index = std::get<std::size_t>(step);
      if (!node->is_array()) {
        throw UsageError(fmt::format("--set {}: {} in {} is {}, not an array, so it has no element [{}]", assignment,
                                     pointer, file, node->is_null() ? "missing" : describe(*node), index));
      }
      if (index >= node->size()) {
        throw UsageError(fmt::format("--set {}: {} in {} has {} element{}, so [{}] does not exist", assignment, pointer,
                                     file, node->size(), node->size() == 1 ? "" : "s", index));
      }
      node = &(*node)[index];
      pointer = child(pointer, index);
    }
  }
  *node = std::move(value);
  doc = std::move(updated);
  return pointer;
}

}  // namespace glint
