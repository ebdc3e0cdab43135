#include "cli/option_parsing.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdio>

#include "renderer/base/errors.h"

namespace glint::cli {
namespace {

std::string names_of(const OptionRow& row, std::string_view name) {
  std::string names = option_flag(name);
  if (row.short_name && name == row.name) names = fmt::format("-{},{}", row.short_name, names);
  return names;
}

std::string help_of(const OptionRow& row) {
  const std::string default_text = option_default_text(row);
  return default_text.empty() ? std::string(row.help) : fmt::format("{} [default: {}]", row.help, default_text);
}

CLI::Option* bind(CLI::App& command, const OptionRow& row, std::string_view name) {
  CLI::Option* option = row.flag ? command.add_flag(names_of(row, name)) : command.add_option(names_of(row, name));
  option->description(help_of(row));
  if (!row.flag) option->type_name(std::string(row.value_name));
  // One value per occurrence, so a scene after it is not swallowed; repeatable options keep every occurrence.
  if (row.repeatable) option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return option;
}

std::vector<std::string> given(const OptionRow& row, const CLI::Option* option) {
  if (!option || option->count() == 0) return {};
  // A flag has no text of its own; "on" stands for it being present.
  return row.flag ? std::vector<std::string>{"on"} : option->results();
}

}  // namespace

RenderOptionBindings::RenderOptionBindings(CLI::App& command, Rows rows) {
  for (const OptionRow& row : render_option_table()) {
    if (rows == Rows::before_load && !row.before_load) continue;
    if (rows == Rows::measured && (row.chooses_quality || row.encoding)) continue;
    Bound bound{&row, bind(command, row, row.name), nullptr};
    if (!row.deprecated.empty()) {
      bound.deprecated = bind(command, row, row.deprecated);
      bound.deprecated->description(fmt::format("deprecated spelling of {}", option_flag(row.name)));
      bound.deprecated->group("");  // accepted, not listed
    }
    bound_.push_back(bound);
  }
}

RenderOptions RenderOptionBindings::layer() const {
  RenderOptions layer;
  for (const Bound& bound : bound_) {
    std::vector<std::string> values = given(*bound.row, bound.deprecated);
    if (!values.empty()) {
      std::fprintf(stderr, "glint: warning: %s is deprecated; use %s\n", option_flag(bound.row->deprecated).c_str(),
                   option_flag(bound.row->name).c_str());
    }
    const std::vector<std::string> current = given(*bound.row, bound.option);
    values.insert(values.end(), current.begin(), current.end());  // the current spelling wins when both are given
    set_option_from_text(*bound.row, layer, option_flag(bound.row->name), values);
  }
  if (layer.time_sequence && !time_sequences_) {
    throw UsageError("--time START:END:STEP renders a sequence, which glint render does",
                     "give one time here (a batch job each its own)");
  }
  return layer;
}

CLI::Validator whole_number_from(long long low, long long high) {
  return CLI::Validator(
      [low, high](const std::string& text) -> std::string {
        long long value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || end != text.data() + text.size() ||
            (error != std::errc() && error != std::errc::result_out_of_range))
          return fmt::format("'{}' is not a whole number", text);
        if (error == std::errc::result_out_of_range || value < low || value > high)
          return fmt::format("{} is out of range ({} to {})", text, low, high);
        return "";
      },
      "");
}

CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        double value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || end != text.data() + text.size() || error != std::errc() || !std::isfinite(value))
          return fmt::format("'{}' is not a finite number of seconds", text);
        if (value <= 0) return fmt::format("must be more than 0 seconds, got {}", text);
        return "";
      },
      "");
}

void add_scene_argument(CLI::App& command, std::string& scene) {
  command.add_option("scene", scene,
                     "scene file: .json (docs/scenes.md), .gltf or .glb [default: the built-in crates scene]");
}

std::optional<std::filesystem::path> scene_path(const std::string& scene) {
  if (scene.empty()) return std::nullopt;
  return std::filesystem::path(scene);
}

}  // namespace glint::cli
