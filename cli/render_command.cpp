// `glint render [SCENE] -o FILE...`: load, validate, render once, encode every output from the same pixels,
// and rename them into place together.
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cli/auto_quality.h"
#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/report.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/stopwatch.h"
#include "renderer/image/image_io.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/reference/reference_renderer.h"
#include "renderer/render/renderer.h"
#include "renderer/render/texture_levels.h"

namespace glint::cli {
namespace {

struct RenderArguments {
  std::string scene;
  std::unique_ptr<RenderOptionBindings> options;
  std::vector<std::string> outputs;
  bool json = false;
  bool stats = false;
};

// The combinations one render cannot honour, refused before any work is done.
void check_outputs(const RenderSettings& settings, const std::vector<std::pair<std::string, ImageFormat>>& outputs) {
  const FrameSettings& frame = settings.frame;
  const OutputSettings& output = settings.output;
  if (frame.precision == Precision::rgba16f && output.bit_depth == 16) {
    // docs/numerics.md, "Half floats": a half framebuffer (11 significant bits, rounding toward zero) is off by up to
    // 11 levels of a 16-bit code; 16-bit output must come from float32.
    throw UsageError(
        "--bit-depth 16 needs a float32 framebuffer: --precision rgba16f would cost up to 11 of its levels",
        "use --precision rgba32f (the default)");
  }
  // The same file twice would be written twice and renamed over itself: a mistake, never what was meant.
  std::set<std::filesystem::path> seen;
  for (const auto& [path, format] : outputs) {
    std::error_code ignored;
    const std::filesystem::path file = std::filesystem::weakly_canonical(path, ignored);
    if (!seen.insert(file.empty() ? std::filesystem::path(path) : file).second)
      throw UsageError(fmt::format("-o {} is given twice", path), "give each output file once");
  }
  if (frame.precision != Precision::rgba8) return;
  for (const auto& [path, format] : outputs) {
    if (format == ImageFormat::exr || output.bit_depth != 8 || output.transfer != Transfer::srgb) {
      // The hint offers only what works: 16-bit output needs float32 (a half framebuffer costs 16-bit levels).
      const bool sixteen_bit = format != ImageFormat::exr && output.bit_depth != 8;
      throw UsageError(fmt::format("--precision rgba8 stores sRGB-encoded 8-bit pixels and cannot give {} ({})", path,
                                   format == ImageFormat::exr ? "EXR is linear float"
                                   : sixteen_bit              ? "16-bit output"
                                                              : "--transfer gamma"),
                       sixteen_bit ? "use --precision rgba32f (the default) for 16-bit output"
                                   : "use --precision rgba16f or rgba32f (the default) for EXR or gamma outputs");
    }
  }
}

std::string reference_engine_name(const ReferenceStats& stats) {
  return fmt::format("glint reference engine (CPU ray caster, double precision, {}x{} {} samples per pixel)",
                     stats.samples_per_axis, stats.samples_per_axis, stats.jittered ? "jittered" : "centred");
}

nlohmann::json reference_json(const ReferenceStats& stats) {
  return {{"samples_per_axis", stats.samples_per_axis},
          {"jittered", stats.jittered},
          {"threads", stats.threads},
          {"triangles", stats.triangles},
          {"build_ms", stats.build_ms},
          {"trace_ms", stats.trace_ms}};
}

// The reference engine (docs/reference.md), with a progress bar on stderr when it is a terminal.
Image render_with_reference_engine(const Scene& scene, const RenderSettings& settings, FrameStats& frame,
                                   ReferenceStats& stats) {
  const bool terminal = isatty(STDERR_FILENO) != 0;
  const auto bar = [](double done) {
    constexpr int columns = 40;
    const int filled = static_cast<int>(done * columns);
    std::fprintf(stderr, "\rglint: reference [%s%s] %3d%%", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(columns - filled), ' ').c_str(), static_cast<int>(done * 100));
    std::fflush(stderr);
  };
  Image image = render_reference(scene, settings, &stats, terminal ? std::function<void(double)>(bar) : nullptr);
  if (terminal) std::fprintf(stderr, "\n");
  frame.width = image.width;
  frame.height = image.height;
  frame.samples = stats.samples_per_axis * stats.samples_per_axis;
  frame.precision = settings.frame.precision;
  frame.upload_ms = stats.build_ms;
  frame.draw_ms = stats.trace_ms;
  frame.anything_drawn = stats.anything_drawn;
  return image;
}

int run_render(const RenderArguments& arguments) {
  const double startup_ms = ms_since_process_start();
  FrameStats frame;
  const auto load_start = Clock::now();
  const RenderOptions command_line = arguments.options->layer();
  const Scene scene = load_scene(scene_path(arguments.scene), command_line);
  std::vector<std::string> warnings = scene.warnings;
  for (const std::string& warning : warnings) std::fprintf(stderr, "glint: warning: %s\n", warning.c_str());
  RenderSettings settings = settings_for_scene(scene, command_line);
  const double load_ms = elapsed_ms(load_start);

  std::vector<std::pair<std::string, ImageFormat>> outputs;
  for (const std::string& path :
       arguments.outputs.empty() ? std::vector<std::string>{"glint.png"} : arguments.outputs) {
    outputs.emplace_back(path, output_format(path));
  }
  check_outputs(settings, outputs);
  AtomicOutputs files;
  std::vector<std::filesystem::path> temporaries;
  temporaries.reserve(outputs.size());
  for (const auto& output : outputs) temporaries.push_back(files.reserve(output.first));

  double context_ms = 0.0;
  GlInfo gl_info;
  Image image;
  std::optional<ReferenceStats> reference;
  std::optional<Renderer> renderer;  // never destroyed: see the end of this function
  std::optional<nlohmann::json> auto_quality;
  if (settings.frame.engine == Engine::gl) {
    // The textures decode on worker threads while this thread starts the context (docs/architecture.md, "Textures
    // decoded ahead"); the renderer waits for each where it uploads it.
    PreparedScene prepared = prepare_scene(scene);
    decode_textures_ahead(prepared, settings.frame.texture_filter);
    const auto context_start = Clock::now();
    renderer.emplace(settings.backend);
    context_ms = elapsed_ms(context_start);
    gl_info = renderer->gl_info();
    if (settings.frame.auto_quality) {
      const QualityChoice choice = choose_quality(*renderer, scene, command_line);
      settings = choice.settings;  // the reference engine where no GL setting is good enough
      auto_quality = nlohmann::json::parse(choice.report);
      std::fprintf(stderr, "glint: %s\n", choice.summary.c_str());
    }
    if (settings.frame.engine == Engine::gl) image = renderer->render(prepared, settings, &frame);
  }
  if (settings.frame.engine == Engine::reference) {
    image = render_with_reference_engine(scene, settings, frame, reference.emplace());
    gl_info = GlInfo{};
    gl_info.renderer = reference_engine_name(*reference);
    gl_info.vendor = "glint";
    for (const std::string& warning : reference->warnings) {
      warnings.push_back(warning);
      std::fprintf(stderr, "glint: warning: %s\n", warning.c_str());
    }
  }
  if (!frame.anything_drawn) {
    // An empty view can be intended (a background plate), so the image is still written; but never silently.
    warnings.emplace_back(
        "nothing was drawn: no geometry reaches the view (outside the frustum or culled), every pixel is the "
        "background; check the camera (glint info shows it)");
    std::fprintf(stderr, "glint: warning: %s\n", warnings.back().c_str());
  }

  const auto encode_start = Clock::now();
  EncodeOptions encode(settings.output);
  const glm::dvec4 background = settings.frame.background.value_or(scene.image.background);
  encode.write_alpha = settings.frame.transparent || background.w < 1.0;
  encode.metadata = {{"Software", fmt::format("glint {}", GLINT_VERSION)},
                     {"glint:scene", scene.file},
                     {"glint:settings", settings_summary(settings, frame)},
                     {"glint:gl_renderer", gl_info.renderer}};
  for (std::size_t i = 0; i < outputs.size(); ++i) write_image(image, temporaries[i], outputs[i].second, encode);
  files.commit();
  const double encode_ms = elapsed_ms(encode_start);
  // The context is not released: see the end of this function.
  const double teardown_ms = 0.0;

  const Timings timings{startup_ms,    context_ms,        load_ms,   frame.compile_ms, frame.upload_ms,
                        frame.draw_ms, frame.readback_ms, encode_ms, teardown_ms};
  if (arguments.stats) print_stats(stderr, timings, frame);
  std::vector<std::string> written;
  written.reserve(outputs.size());
  for (const auto& output : outputs) written.push_back(output.first);
  if (arguments.json) {
    nlohmann::json report = render_report(scene, settings, gl_info, frame, timings, written, warnings);
    if (reference) report["reference"] = reference_json(*reference);
    if (auto_quality) report["auto_quality"] = *auto_quality;
    std::printf("%s\n", report.dump(2).c_str());
  } else {
    for (const std::string& path : written) std::printf("wrote %s (%dx%d)\n", path.c_str(), frame.width, frame.height);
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
