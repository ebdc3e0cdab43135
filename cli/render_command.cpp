// `glint render [SCENE] -o FILE...`: load, validate, render once, encode every output from the same pixels,
// and rename them into place together.
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cli/coco_output.h"
#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/render_job.h"
#include "cli/report.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/scene/camera.h"

namespace glint::cli {
namespace {

struct RenderArguments {
  std::vector<std::string> scenes;
  std::unique_ptr<RenderOptionBindings> options;
  std::vector<std::string> outputs;
  std::optional<std::string> camera_json;    // --camera-json
  std::optional<std::string> coco;           // --coco FILE (docs/passes.md, "COCO")
  std::string coco_categories = "material";  // --coco-categories
  std::optional<int> orbit;
  std::optional<int> frames;  // --frames N: N frames over the animation's duration
  bool json = false;
  bool stats = false;
  ProgressFlags progress;
};

// The times of a sequence (docs/cli.md, "Sequences"): --time START:END:STEP's, or --frames N spread evenly from 0 to
// the end of the scene's animation (the one --animation names, else the longest), its first and last instant included.
std::vector<double> sequence_times(const RenderArguments& arguments, const RenderOptions& layer, const Scene& scene) {
  std::vector<double> times;
  if (layer.time_sequence) {
    for (std::size_t frame = 0; frame < layer.time_sequence->frames(); ++frame)
      times.push_back(layer.time_sequence->time(frame));
    return times;
  }
  double duration = 0.0;
  for (const FileItem& animation : scene.contents.animations) {
    const bool named =
        layer.animation && (*layer.animation == animation.name || *layer.animation == std::to_string(animation.index));
    if (!layer.animation || named) duration = std::max(duration, animation.duration);
  }
  const int frames = *arguments.frames;
  for (int frame = 0; frame < frames; ++frame) times.push_back(frames == 1 ? 0.0 : duration * frame / (frames - 1));
  return times;
}

// Each view once per frame of the sequence, {frame} counting them, where a sequence is asked for.
std::vector<JobRequest> sequence_frames(const RenderArguments& arguments, const RenderOptions& layer, JobRenderer& jobs,
                                        std::vector<JobRequest> views) {
  if (!layer.time_sequence && !arguments.frames) return views;
  if (layer.time_sequence && arguments.frames)
    throw UsageError("--frames N and --time START:END:STEP are two ways to choose a sequence's times");
  std::vector<JobRequest> frames;
  for (const JobRequest& view : views) {
    JobRequest still = view;
    still.options.time_sequence.reset();
    if (scene_kind(view.scene) != SceneKind::gltf) {
      throw UsageError(fmt::format("{}: a sequence samples glTF animations, and this is not a glTF file",
                                   view.scene ? view.scene->string() : std::string(builtin_crates_name)));
    }
    const std::vector<double> times = sequence_times(arguments, layer, jobs.scene(still));
    for (std::size_t frame = 0; frame < times.size(); ++frame) {
      JobRequest at = still;
      at.options.time = times[frame];
      at.must_take_effect.time = times[frame];
      at.must_take_effect.time_sequence.reset();
      at.frame = frame;
      frames.push_back(std::move(at));
    }
  }
  return frames;
}

// The views one `glint render` makes (docs/cli.md, "Several images from one command"): one per scene, or per glTF
// camera with --camera all, or N around each scene with --orbit N; {index} counts them all, from 0.
std::vector<JobRequest> plan_views(const RenderArguments& arguments, JobRenderer& jobs) {
  const RenderOptions layer = arguments.options->layer();
  const bool all_cameras = layer.camera == "all";
  if (all_cameras && arguments.orbit) throw UsageError("--orbit and --camera all are two ways to choose the views");
  std::vector<std::optional<std::filesystem::path>> scenes;
  for (const std::string& scene : arguments.scenes) scenes.push_back(scene_path(scene));
  if (scenes.empty()) scenes.emplace_back();
  std::vector<JobRequest> views;
  for (const auto& scene : scenes) {
    // --camera all on a JSON scene is the glTF-only option it is, not "has no cameras".
    if (all_cameras)
      check_options_apply(layer, scene_kind(scene), scene ? scene->string() : std::string(builtin_crates_name));
    JobRequest base;
    base.scene = scene;
    base.options = layer;
    base.must_take_effect = layer;
    base.outputs = arguments.outputs.empty() ? std::vector<std::string>{"glint.png"} : arguments.outputs;
    base.camera_json = arguments.camera_json;
    base.coco = arguments.coco.has_value();
    base.coco_categories = coco_categories_named(arguments.coco_categories);
    // A scene that cannot be loaded among several is rendered (and fails, and is reported) like the others.
    const auto loads = [&](const JobRequest& request) {
      try {
        jobs.scene(request);
        return true;
      } catch (const Error&) {
        if (scenes.size() == 1) throw;
        return false;
      }
    };
    if (all_cameras) base.options.camera.reset();  // each view names its camera
    const bool many_views = all_cameras || arguments.orbit;
    if (!many_views || !loads(base)) {
      views.push_back(std::move(base));
    } else if (all_cameras) {
      const std::size_t cameras = jobs.scene(base).contents.cameras.size();
      const std::string name = scene ? scene->string() : std::string("the built-in scene");
      if (cameras == 0)
        throw UsageError(fmt::format("--camera all: {} has no cameras", name), "--orbit N makes views around it");
      for (std::size_t camera = 0; camera < cameras; ++camera) {
        JobRequest view = base;
        view.options.camera = std::to_string(camera);
        views.push_back(std::move(view));
      }
    } else {
      const Scene& loaded = jobs.scene(base);
      const Camera camera = effective_camera(loaded.camera, settings_for_scene(loaded, base.options).camera);
      for (const OrbitView& orbit : orbit_views(loaded, camera, *arguments.orbit)) {
        JobRequest view = base;
        view.options.look_from = orbit.eye;
        view.options.look_at = orbit.target;
        view.options.up = orbit.up;
        views.push_back(std::move(view));
      }
    }
  }
  views = sequence_frames(arguments, layer, jobs, std::move(views));
  for (std::size_t i = 0; i < views.size(); ++i) views[i].index = i;
  // The COCO file, written last, would replace an output of the same name.
  const std::optional<std::filesystem::path> coco_file =
      arguments.coco ? std::optional(std::filesystem::absolute(*arguments.coco).lexically_normal()) : std::nullopt;
  if (views.size() > 1 || coco_file) {
    // Two views writing one file: refused before anything renders.
    std::map<std::filesystem::path, std::size_t> writers;
    std::set<std::filesystem::path> folders;
    for (JobRequest& view : views) {
      std::vector<std::string> outputs;
      try {
        outputs = jobs.outputs_of(view);
      } catch (const Error&) {
        continue;  // its scene cannot be loaded: the view fails when it renders, and is reported then
      }
      for (const std::string& output : outputs) {
        const std::filesystem::path absolute = std::filesystem::absolute(output).lexically_normal();
        if (coco_file && absolute == *coco_file)
          throw UsageError(fmt::format("--coco {} is an output too", *arguments.coco),
                           "give it a .json name of its own");
        if (views.size() == 1) continue;
        const auto [at, first] = writers.emplace(absolute, view.index);
        if (!first)
          throw UsageError(
              fmt::format("views {} and {} would both write {}", at->second, view.index, output),
              "name the outputs with {index}, {frame}, {stem}, {scene} or {camera}, e.g. -o 'out/{stem}_{index}.png'");
        // Each folder made (or found unmakeable: one error, exit 5) before anything renders.
        if (folders.insert(absolute.parent_path()).second) {
          AtomicOutputs probe;  // uncommitted: its temporary is removed again
          probe.reserve(output);
        }
      }
    }
  }
  return views;
}

void print_view(const RenderArguments& arguments, const JobResult& result, double startup_ms, nlohmann::json& reports) {
  Timings timings = result.timings;
  timings.startup_ms = startup_ms;
  timings.teardown_ms = 0.0;  // the context is never released: see the end of run_render
  clear_progress_line();
  if (arguments.stats) print_stats(stderr, timings, result.frame);
  if (arguments.json) {
    nlohmann::json report = render_report(*result.scene, result.settings, result.gl_info, result.frame, timings,
                                          result.written, result.warnings);
    report["status"] = "ok";
    if (result.reference) report["reference"] = reference_json(*result.reference);
    if (result.auto_quality) report["auto_quality"] = *result.auto_quality;
    reports.push_back(std::move(report));
  } else {
    for (const std::string& path : result.written)
      std::printf("wrote %s (%dx%d)\n", path.c_str(), result.frame.width, result.frame.height);
  }
}

int run_render(const RenderArguments& arguments) {
  const double startup_ms = ms_since_process_start();
  JobRenderer jobs(std::max<std::size_t>(1, arguments.scenes.size()));  // never destroyed: see the end
  set_progress_mode_from(arguments.progress);
  std::optional<ProgressLine> progress(std::in_place);
  jobs.show_progress_on(&*progress);
  // A failure has its entry in --json too, with its error, as a failed batch job has its line: a failed view's names
  // its scene; one before any view is planned (two views writing one file, --camera all on a file without cameras,
  // an output folder that cannot be made) is the command's, and names its scene only where it has one.
  const auto failure_entry = [](const Error& error) {
    return nlohmann::json{{"status", "failed"},
                          {"error", error.what()},
                          {"exit_code", static_cast<int>(error.code())},
                          {"warnings", nlohmann::json::array()}};
  };
  std::vector<JobRequest> views;
  try {
    views = plan_views(arguments, jobs);
  } catch (const Error& error) {
    if (arguments.json) {
      nlohmann::json entry = failure_entry(error);
      if (arguments.scenes.size() <= 1)
        entry["scene"] = arguments.scenes.empty() ? std::string(builtin_crates_name) : arguments.scenes.front();
      std::printf("%s\n", json_text(entry, 2).c_str());
    }
    throw;
  }
  std::optional<CocoOutput> coco;  // reserved before any view renders
  if (arguments.coco) coco.emplace(*arguments.coco);
  const auto run_view = [&](const JobRequest& view) {
    JobResult result = jobs.run(view);
    if (coco && result.coco) coco->add(*result.coco);
    return result;
  };
  nlohmann::json reports = nlohmann::json::array();
  int failed = 0;
  const auto failed_view = [&](const JobRequest& view, const Error& error) {
    if (!arguments.json) return;
    nlohmann::json entry = {{"scene", view.scene ? view.scene->string() : std::string(builtin_crates_name)}};
    entry.update(failure_entry(error));
    reports.push_back(std::move(entry));
  };
  if (views.size() == 1) {
    // One image: its failure is the command's, with its own exit code.
    try {
      print_view(arguments, run_view(views.front()), startup_ms, reports);
    } catch (const Error& error) {
      failed_view(views.front(), error);
      if (arguments.json) std::printf("%s\n", json_text(reports.front(), 2).c_str());
      throw;
    }
  } else {
    // Several: a failed one is reported and the others go on; the exit code says that one failed.
    for (const JobRequest& view : views) {
      try {
        print_view(arguments, run_view(view), startup_ms, reports);
      } catch (const Error& error) {
        ++failed;
        failed_view(view, error);
        print_message("error", error.what());
        if (!error.hint().empty()) print_message("hint", error.hint());
      }
    }
  }
  if (coco) {
    coco->write();
    if (!arguments.json) std::printf("wrote %s\n", coco->path().c_str());
  }
  progress.reset();  // its line cleared before the last words
  if (arguments.json) std::printf("%s\n", json_text(reports.size() == 1 ? reports.front() : reports, 2).c_str());
  if (failed) std::fprintf(stderr, "glint: %d of %zu views failed\n", failed, views.size());
  // Every output is renamed into place and reported: the GL context, llvmpipe's threads and LLVM's static state
  // are left to the kernel, which frees them at exit ~30 ms sooner than their destructors do (docs/dev/architecture.md,
  // "Memory").
  std::fflush(nullptr);
  std::_Exit(failed ? static_cast<int>(ExitCode::differ) : 0);
}

}  // namespace

void add_render_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<RenderArguments>();
  CLI::App* command = app.add_subcommand("render", "render images of scenes (no SCENE: the built-in crates scene)");
  command->add_option("scene", arguments->scenes,
                      "scene files: .json (docs/scenes.md), .gltf or .glb, one image each (or each view: --orbit, "
                      "--camera all) [default: the built-in crates scene]");
  command
      ->add_option("-o,--output", arguments->outputs,
                   "output file, repeatable; format by extension: .png (gamma-encoded), .exr (linear), "
                   ".tif, .jpg [default: glint.png]")
      ->allow_extra_args(false);  // one file per -o, so a scene after it is not taken for a second output
  arguments->options = std::make_unique<RenderOptionBindings>(*command, RenderOptionBindings::Rows::all);
  arguments->options->allow_time_sequences();
  command
      ->add_option("--orbit", arguments->orbit,
                   "N views around the scene's centre, about the camera's up axis, at its distance and height; "
                   "name the outputs with {index}; 1 to 100000")
      ->type_name("N")
      ->check(whole_number_from(1, 100000));
  command
      ->add_option("--camera-json", arguments->camera_json,
                   "also write the camera's intrinsics, extrinsics and each instance's pixels and box as JSON "
                   "(docs/passes.md); a name or output template")
      ->type_name("FILE");
  CLI::Option* coco =
      command
          ->add_option("--coco", arguments->coco,
                       "also write COCO instance annotations (RLE masks, boxes, areas; categories from materials or "
                       "nodes) of every view to FILE (docs/passes.md)")
          ->type_name("FILE");
  add_coco_categories_option(*command, arguments->coco_categories, coco);
  command
      ->add_option("--frames", arguments->frames,
                   "a sequence of N frames over the glTF animation's duration, first and last instant included; "
                   "name the outputs with {frame} (--time START:END:STEP gives the times instead)")
      ->type_name("N")
      ->check(whole_number_from(1, static_cast<long long>(max_sequence_frames)));
  command->add_flag("--json", arguments->json,
                    "print one JSON object: outputs, timings, back-end, settings (an array of them for several views)");
  command->add_flag("--stats", arguments->stats, "print the time of each phase on stderr");
  add_progress_flags(*command, arguments->progress);
  command->callback([arguments, &run] { run = [arguments] { return run_render(*arguments); }; });
}

}  // namespace glint::cli
