#pragma once
// The render options table (renderer/base/render_options.h) bound to a subcommand: every row becomes --name
// (and -X) with the table's help and default, so the command line cannot drift from the scene render block or
// a batch job. What was given is turned into a RenderOptions layer after parsing, where a bad value is a
// UsageError naming the flag (exit 2).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/render_options.h"

namespace glint::cli {

class RenderOptionBindings {
 public:
  // `info` takes only what chooses what the scene yields; `tradeoff` everything but what it measures itself (the
  // engine, the presets) and what it never writes (image files' encoding).
  enum class Rows { before_load, measured, all };
  RenderOptionBindings(CLI::App& command, Rows rows);

  // The layer the command line sets; prints a warning for each deprecated spelling used. A --time START:END:STEP is a
  // UsageError unless the command renders sequences (allow_time_sequences).
  RenderOptions layer() const;
  void allow_time_sequences() { time_sequences_ = true; }

 private:
  struct Bound {
    const OptionRow* row;
    CLI::Option* option;
    CLI::Option* deprecated;  // the old spelling, or null
  };
  std::vector<Bound> bound_;
  bool time_sequences_ = false;
};

// Checks for the options outside the render options table. CLI11's own say "Value abc not in range 1 to 100000"
// for a word, and show ranges as "INT:INT in [1 - 100000]" (or a 309-digit double) in --help: these say whether the
// text is not a number or out of range, and leave the range to the help text, in words.
CLI::Validator whole_number_from(long long low, long long high);
CLI::Validator positive_seconds();

// The positional SCENE of `render` and `info`: empty means the built-in scene.
void add_scene_argument(CLI::App& command, std::string& scene);
std::optional<std::filesystem::path> scene_path(const std::string& scene);

}  // namespace glint::cli
