// `glint render [SCENE] -o FILE...`: load, validate, render once, encode every output from the same pixels,
// and rename them into place together.
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/render_job.h"
#include "cli/report.h"
#include "renderer/base/errors.h"

namespace glint::cli {
namespace {

struct RenderArguments {
  std::string scene;
  std::unique_ptr<RenderOptionBindings> options;
  std::vector<std::string> outputs;
  bool json = false;
  bool stats = false;
};

int run_render(const RenderArguments& arguments) {
  const double startup_ms = ms_since_process_start();
  JobRequest request;
  request.scene = scene_path(arguments.scene);
  request.options = arguments.options->layer();
  request.outputs = arguments.outputs.empty() ? std::vector<std::string>{"glint.png"} : arguments.outputs;
  JobRenderer jobs(1);  // never destroyed when the render succeeds: see the end of this function
  const JobResult result = jobs.run(request);
  // The context is not released: see the end of this function.
  Timings timings = result.timings;
  timings.startup_ms = startup_ms;
  timings.teardown_ms = 0.0;
  if (arguments.stats) print_stats(stderr, timings, result.frame);
  if (arguments.json) {
    nlohmann::json report = render_report(*result.scene, result.settings, result.gl_info, result.frame, timings,
                                          result.written, result.warnings);
    if (result.reference) report["reference"] = reference_json(*result.reference);
    if (result.auto_quality) report["auto_quality"] = *result.auto_quality;
    std::printf("%s\n", report.dump(2).c_str());
  } else {
    for (const std::string& path : result.written)
      std::printf("wrote %s (%dx%d)\n", path.c_str(), result.frame.width, result.frame.height);
  }
  // Every output is renamed into place and reported: the GL context, llvmpipe's threads and LLVM's static state
  // are left to the kernel, which frees them at exit ~30 ms sooner than their destructors do (README, "Speed").
  std::fflush(nullptr);
  std::_Exit(0);
}

}  // namespace

void add_render_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<RenderArguments>();
  CLI::App* command = app.add_subcommand("render", "render one image (no SCENE: the built-in crates scene)");
  add_scene_argument(*command, arguments->scene);
  command
      ->add_option("-o,--output", arguments->outputs,
                   "output file, repeatable; format by extension: .png (gamma-encoded), .exr (linear), "
                   ".tif, .jpg [default: glint.png]")
      ->allow_extra_args(false);  // one file per -o, so a scene after it is not taken for a second output
  arguments->options = std::make_unique<RenderOptionBindings>(*command, RenderOptionBindings::Rows::all);
  command->add_flag("--json", arguments->json, "print one JSON object: outputs, timings, back-end, settings");
  command->add_flag("--stats", arguments->stats, "print the time of each phase on stderr");
  command->callback([arguments, &run] { run = [arguments] { return run_render(*arguments); }; });
}

}  // namespace glint::cli
