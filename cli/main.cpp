// glint's entry point: builds the command line, runs the chosen subcommand, and turns every failure into
// one line on stderr and the exit code of docs/dev/coding-style.md, "Errors and exit codes". This is the only place
// that catches.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.h"
#include "cli/interrupts.h"
#include "cli/memory.h"
#include "cli/report.h"
#include "renderer/base/errors.h"
#include "renderer/base/render_options.h"
#include "renderer/base/strict_json.h"
#include "renderer/base/threads.h"

namespace {

void print_error(const std::string& message, const std::string& hint) {
  glint::cli::print_message("error", message);
  if (!hint.empty()) glint::cli::print_message("hint", hint);
}

// llvmpipe sizes its rasteriser threads by the affinity mask but not by the cgroup's CPU quota: where the quota is
// lower (a Kubernetes CPU limit), it gets the same count as glint's own work (docs/cli.md, "Threads"), unless the
// user set LP_NUM_THREADS. Before any thread starts, as setenv must be.
void follow_cpu_quota_in_llvmpipe() {
  if (std::getenv("LP_NUM_THREADS") != nullptr) return;
  const unsigned cpus = glint::available_cpus();
  if (cpus >= glint::affinity_cpus()) return;
  // llvmpipe's own rule: one CPU rasterises on the calling thread (0 threads of its own).
  setenv("LP_NUM_THREADS", std::to_string(cpus > 1 ? cpus : 0).c_str(), 0);
}

// CLI11 says only "The following argument was not expected: --msa". The first option on the command line that the
// subcommand does not have gets a message naming the subcommand, and the option it most likely meant; a render
// option another subcommand has no use for says why it has none.
bool explain_unknown_option(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return false;
  const CLI::App* command = nullptr;
  try {
    command = app.get_subcommand(argv[1]);
  } catch (const CLI::OptionNotFound&) {
    return false;  // `glint --bogus`: no subcommand to name
  }
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;
    // A value such as -1,0,0 or -.5 is not an option.
    if (arg.size() < 2 || arg[0] != '-' || std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.') continue;
    // -W800 is -W with its value; --msaa=4 is --msaa with its.
    const bool long_form = arg.starts_with("--");
    const std::string name(long_form ? arg.substr(0, arg.find('=')) : arg.substr(0, 2));
    if (command->get_option_no_throw(name) != nullptr) continue;
    const std::size_t letters = name.find_first_not_of('-');
    if (letters == std::string::npos) continue;  // "---" or "-=": CLI11's own message names it
    const std::string bare = name.substr(letters);
    std::vector<std::string> known;
    for (const CLI::Option* option : command->get_options()) {
      if (option->get_group().empty()) continue;  // hidden: the batch's own restart options
      for (const std::string& long_name : option->get_lnames()) known.push_back(long_name);
    }
    std::string why;
    std::string row_name = bare;  // --bit-depth is the row "bit_depth"
    std::replace(row_name.begin(), row_name.end(), '-', '_');
    const glint::OptionRow* row = glint::find_render_option(row_name);
    if (command->get_name() == "tradeoff" && row != nullptr) {
      if (row->chooses_quality) why = "it measures every preset and engine itself";
      if (row->encoding) why = "it writes no images, so nothing is encoded";
    }
    if (!why.empty()) {
      print_error(fmt::format("glint {} has no {}: {}", command->get_name(), name, why), "");
    } else if (const std::optional<std::string> meant = glint::strict_json::nearest_name(bare, known)) {
      print_error(fmt::format("glint {}: unknown option {} (did you mean --{}?)", command->get_name(), name, *meant),
                  fmt::format("run `glint {} --help` for the options", command->get_name()));
    } else {
      print_error(fmt::format("glint {}: unknown option {}", command->get_name(), name),
                  fmt::format("run `glint {} --help` for the options", command->get_name()));
    }
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  // The interrupting signals blocked first of all, before any other thread exists and before the exec below, which
  // keeps them blocked (and pending) in the new image: one thread takes them once it starts (docs/cli.md, "Interrupted
  // commands"), and none that arrives meanwhile ends the process with its temporaries.
  glint::cli::block_interrupts();
  // First, before any allocation worth the name; only for the commands that allocate images (an exec costs ~12 ms).
  if (argc > 1 && (std::string_view(argv[1]) == "render" || std::string_view(argv[1]) == "batch" ||
                   std::string_view(argv[1]) == "compare")) {
    glint::cli::reexec_with_huge_pages(argv);
  }
  follow_cpu_quota_in_llvmpipe();
  glint::cli::watch_interrupts();
  // The set-up of the command line is inside the handlers below too: what it throws (CLI11's ConstructionError
  // for an option declared twice, std::bad_alloc) is a bug or out of memory, reported as such, not an abort.
  try {
    CLI::App app{"glint: headless renderer of glTF and JSON scenes to PNG and EXR images", "glint"};
    app.set_version_flag("--version", fmt::format("glint {}", GLINT_VERSION));
    app.require_subcommand(1);
    app.fallthrough(false);
    glint::cli::Action run;
    glint::cli::add_render_command(app, run);
    glint::cli::add_batch_command(app, run);
    glint::cli::add_info_command(app, run);
    glint::cli::add_compare_command(app, run);
    glint::cli::add_probe_command(app, run);
    glint::cli::add_tradeoff_command(app, run);
    glint::cli::add_coco_command(app, run);

    // CLI11 would say only "A subcommand is required" for `glint foo`: name what was given and what exists.
    if (argc > 1 && argv[1][0] != '-') {
      std::vector<std::string> names;
      for (const CLI::App* command : app.get_subcommands({})) names.push_back(command->get_name());
      if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
        print_error(fmt::format("unknown subcommand '{}' (glint has {})", argv[1], fmt::join(names, ", ")),
                    "run `glint --help` for what each does");
        return static_cast<int>(glint::ExitCode::usage);
      }
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& request) {
      return app.exit(request);
    } catch (const CLI::CallForAllHelp& request) {
      return app.exit(request);
    } catch (const CLI::CallForVersion& request) {
      return app.exit(request);
    } catch (const CLI::ExtrasError& failure) {
      if (!explain_unknown_option(app, argc, argv))
        print_error(failure.what(), "run `glint --help` or `glint SUBCOMMAND --help` for the options");
      return static_cast<int>(glint::ExitCode::usage);
    } catch (const CLI::ParseError& failure) {
      print_error(failure.what(), "run `glint --help` or `glint SUBCOMMAND --help` for the options");
      return static_cast<int>(glint::ExitCode::usage);
    }

    return run();
  } catch (const glint::Error& failure) {
    print_error(failure.what(), failure.hint());
    return static_cast<int>(failure.code());
  } catch (const std::bad_alloc&) {
    print_error("out of memory", "");
    return static_cast<int>(glint::ExitCode::no_backend);
  } catch (const std::exception& failure) {
    // Anything else is a bug: say so rather than dressing it up as bad input.
    print_error(fmt::format("internal error: {}", failure.what()), "please report this with the command line");
    return 70;
  }
}
