#include "renderer/batch/output_template.h"

#include <fmt/format.h>

#include <charconv>
#include <optional>
#include <vector>

#include "renderer/base/errors.h"

namespace glint {
namespace {

enum class Field { index, stem, scene, camera, pass, frame };

struct Piece {
  std::string literal;         // text before the field, braces unescaped
  std::optional<Field> field;  // none after the last field
  int width = 0;               // {index:04}: zero-padded to this many digits
};

[[noreturn]] void bad_template(std::string_view pattern, const std::string& why) {
  throw UsageError(
      fmt::format("output template {}: {}", quoted_for_message(pattern), why),
      "fields are {index}, {index:04}, {stem}, {scene}, {camera}, {pass} and {frame}; {{ and }} are braces");
}

std::vector<Piece> parse_template(std::string_view pattern) {
  std::vector<Piece> pieces(1);
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c == '}') {
      if (i + 1 < pattern.size() && pattern[i + 1] == '}') {
        pieces.back().literal += '}';
        ++i;
        continue;
      }
      bad_template(pattern, "a '}' without its '{' (write }} for a brace)");
    }
    if (c != '{') {
      pieces.back().literal += c;
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '{') {
      pieces.back().literal += '{';
      ++i;
      continue;
    }
    const std::size_t close = pattern.find('}', i);
    if (close == std::string_view::npos) bad_template(pattern, "a '{' without its '}' (write {{ for a brace)");
    const std::string_view inside = pattern.substr(i + 1, close - i - 1);
    const std::string_view name = inside.substr(0, inside.find(':'));
    Piece& piece = pieces.back();
    if (name == "index") {
      piece.field = Field::index;
    } else if (name == "stem") {
      piece.field = Field::stem;
    } else if (name == "scene") {
      piece.field = Field::scene;
    } else if (name == "camera") {
      piece.field = Field::camera;
    } else if (name == "pass") {
      piece.field = Field::pass;
    } else if (name == "frame") {
      piece.field = Field::frame;
    } else {
      bad_template(pattern, fmt::format("unknown field {{{}}}", inside));
    }
    if (inside.size() > name.size()) {
      const std::string_view format = inside.substr(name.size() + 1);
      int width = 0;
      const auto [end, error] = std::from_chars(format.data(), format.data() + format.size(), width);
      if ((piece.field != Field::index && piece.field != Field::frame) || format.empty() || format.front() != '0' ||
          error != std::errc() || end != format.data() + format.size() || width < 1 || width > 20)
        bad_template(pattern, fmt::format("{{{}}}: only {{index:0N}} and {{frame:0N}} take a width (N digits, 1 to 20)",
                                          inside));
      piece.width = width;
    }
    pieces.emplace_back();
    i = close;
  }
  return pieces;
}

// A name as one path component: separators and a leading dot become '_', nothing becomes '_'.
std::string as_component(const std::string& name) {
  std::string out = name.empty() ? "_" : name;
  for (char& c : out) {
    if (c == '/' || c == '\0') c = '_';
  }
  if (out.front() == '.') out.front() = '_';
  return out;
}

}  // namespace

TemplateFields template_fields(std::string_view pattern) {
  TemplateFields fields;
  for (const Piece& piece : parse_template(pattern)) {
    if (!piece.field) continue;
    switch (*piece.field) {
      case Field::index:
        fields.index = true;
        break;
      case Field::stem:
        fields.stem = true;
        break;
      case Field::scene:
        fields.scene = true;
        break;
      case Field::camera:
        fields.camera = true;
        break;
      case Field::pass:
        fields.pass = true;
        break;
      case Field::frame:
        fields.frame = true;
        break;
    }
  }
  return fields;
}

std::string expand_output_template(std::string_view pattern, const TemplateValues& values) {
  std::string out;
  for (const Piece& piece : parse_template(pattern)) {
    out += piece.literal;
    if (!piece.field) continue;
    switch (*piece.field) {
      case Field::index:
        out += piece.width > 0 ? fmt::format("{:0{}}", values.index, piece.width) : std::to_string(values.index);
        break;
      case Field::stem:
        out += as_component(values.stem);
        break;
      case Field::scene:
        out += as_component(values.scene);
        break;
      case Field::camera:
        out += as_component(values.camera);
        break;
      case Field::pass:
        out += as_component(values.pass);
        break;
      case Field::frame:
        out += piece.width > 0 ? fmt::format("{:0{}}", values.frame, piece.width) : std::to_string(values.frame);
        break;
    }
  }
  return out;
}

}  // namespace glint
