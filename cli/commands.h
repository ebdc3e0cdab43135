#pragma once
// Each subcommand registers its options on the app and sets `run` when it is the one chosen; main()
// parses, calls `run`, and maps exceptions to exit codes. Only cli/ sees argv.
#include <CLI/CLI.hpp>
#include <functional>

namespace glint::cli {

using Action = std::function<int()>;

void add_render_command(CLI::App& app, Action& run);
void add_batch_command(CLI::App& app, Action& run);
void add_info_command(CLI::App& app, Action& run);
void add_probe_command(CLI::App& app, Action& run);
void add_compare_command(CLI::App& app, Action& run);
void add_tradeoff_command(CLI::App& app, Action& run);
void add_coco_command(CLI::App& app, Action& run);

}  // namespace glint::cli
