// `glint tradeoff [SCENE]`: the speed/accuracy table of every quality setting (docs/quality.md, "Speed against
// accuracy"). The scene is rendered by the reference engine (docs/dev/reference.md), then with each preset and each
// single-knob variation of the GL engine's settings in one process; each row gets its cold first-frame time, its median
// frame time, and its error against the reference.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/interrupts.h"
#include "cli/option_parsing.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/stopwatch.h"
#include "renderer/base/strict_json.h"
#include "renderer/compare/quality_metrics.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/reference/reference_renderer.h"
#include "renderer/render/renderer.h"

namespace glint::cli {
namespace {

struct TradeoffArguments {
  std::string scene;
  std::unique_ptr<RenderOptionBindings> options;
  int frames = 5;
  std::string csv, json, plot;
};

// One row: a preset or one knob changed from the command line's settings.
struct Variant {
  std::string name;  // what the table calls it: "final", "--msaa 1"
  std::string kind;  // "preset" or "knob"
  RenderOptions knobs;
};

struct Row {
  Variant variant;
  std::string settings;  // the settings summary the row rendered with
  double cold_ms = 0.0;  // a fresh GL context and the first frame: what one `glint render` pays for rendering
  double ms = 0.0;       // median of the frames after it, in the same context
  QualityMetrics metrics;
  bool pareto = false;   // no other row is at least as fast and as accurate, and better in one
  bool limited = false;  // at or above the reference's own convergence: its accuracy is the reference's
};

// The segments the reference renders built-in spheres with: at 512 slices a facet is far below a pixel at any size
// a tradeoff is run at, so the sphere stands for the smooth surface every tessellation approximates.
constexpr int reference_segments = 512;

std::vector<Variant> variants(bool has_spheres) {
  std::vector<Variant> list;
  for (Quality quality : {Quality::draft, Quality::preview, Quality::final}) {
    Variant preset{std::string(to_string(quality)), "preset", {}};
    preset.knobs.quality = quality;
    list.push_back(preset);
  }
  const auto knob = [&](std::string name, auto set) {
    Variant variant{std::move(name), "knob", {}};
    set(variant.knobs);
    list.push_back(variant);
  };
  for (int msaa : {1, 4}) knob(fmt::format("--msaa {}", msaa), [msaa](RenderOptions& o) { o.msaa = msaa; });
  for (int ssaa : {2, 3, 4}) knob(fmt::format("--ssaa {}", ssaa), [ssaa](RenderOptions& o) { o.ssaa = ssaa; });
  knob("--ssaa 2 --msaa 1", [](RenderOptions& o) {
    o.ssaa = 2;
    o.msaa = 1;
  });
  for (Precision precision : {Precision::rgba8, Precision::rgba16f, Precision::rgba32f}) {
    knob(fmt::format("--precision {}", to_string(precision)),
         [precision](RenderOptions& o) { o.precision = precision; });
  }
  knob("--lighting vertex", [](RenderOptions& o) { o.lighting = Lighting::vertex; });
  for (TextureFilter filter :
       {TextureFilter::nearest, TextureFilter::bilinear, TextureFilter::trilinear, TextureFilter::anisotropic}) {
    knob(fmt::format("--texture-filter {}", to_string(filter)),
         [filter](RenderOptions& o) { o.texture_filter = filter; });
  }
  for (double bias : {0.0, -1.0}) {
    knob(fmt::format("--texture-lod-bias {}", bias), [bias](RenderOptions& o) { o.texture_lod_bias = bias; });
  }
  if (has_spheres) {
    for (int segments : {16, 32, 128, 256}) {
      knob(fmt::format("--segments {}", segments), [segments](RenderOptions& o) { o.segments = segments; });
    }
  }
  return list;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// The rows on the front of time against PSNR: no other row is as fast or faster and as accurate or more, and
// strictly better in one of the two.
void mark_pareto_front(std::vector<Row>& rows) {
  for (Row& row : rows) {
    row.pareto = std::none_of(rows.begin(), rows.end(), [&row](const Row& other) {
      return &other != &row && other.ms <= row.ms && other.metrics.psnr >= row.metrics.psnr &&
             (other.ms < row.ms || other.metrics.psnr > row.metrics.psnr);
    });
  }
}

std::string number(double value, int decimals) {
  if (std::isinf(value)) return "inf";
  return fmt::format("{:.{}f}", value, decimals);
}

std::string exact(double value) {
  if (std::isinf(value)) return "inf";
  return fmt::format("{}", value);
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

const char* const csv_header =
    "name,kind,settings,cold_ms,ms,rmse,psnr,max_levels,over_one_level,ssim,flip,psnr_interior,psnr_edge,pareto,"
    "limited";

std::string csv_text(const std::vector<Row>& rows) {
  std::string text = std::string(csv_header) + "\n";
  for (const Row& row : rows) {
    const QualityMetrics& m = row.metrics;
    // Every number as it was compared (the shortest text that reads back as the same double), so that a reader
    // recomputing the Pareto front from the file gets the same one.
    text += fmt::format("\"{}\",{},\"{}\",{},{},{},{},{},{},{},{},{},{},{},{}\n", row.variant.name, row.variant.kind,
                        row.settings, exact(row.cold_ms), exact(row.ms), exact(m.rmse), exact(m.psnr),
                        exact(m.max_levels), exact(m.over_one_level), exact(m.ssim), exact(m.flip),
                        exact(m.psnr_interior), exact(m.psnr_edge), row.pareto ? 1 : 0, row.limited ? 1 : 0);
  }
  return text;
}

nlohmann::json json_number(double value) {
  if (std::isinf(value)) return "inf";
  return value;
}

// tools/plot_tradeoff.py beside the executable (the build copies it there) or where `cmake --install` puts it
// (GLINT_LIB_DIR_FROM_BIN, with the OpenImageIO module), run by python3 with matplotlib; looked for before any
// measurement.
std::filesystem::path plot_script(const std::string& path) {
  std::error_code ignored;
  const std::filesystem::path folder = std::filesystem::read_symlink("/proc/self/exe", ignored).parent_path();
  std::filesystem::path script = folder / "plot_tradeoff.py";
  if (!std::filesystem::exists(script))
    script = (folder / GLINT_LIB_DIR_FROM_BIN / "plot_tradeoff.py").lexically_normal();
  if (!std::filesystem::exists(script)) {
    throw OutputError(path, fmt::format("the plot script {} is missing (tools/plot_tradeoff.py belongs beside glint)",
                                        script.string()));
  }
  return script;
}

// The files a tradeoff writes, reserved before any measurement (issue 29: a folder that could not be made, or a plot
// format the script does not draw, failed only after the whole run). The table's files are renamed into place at
// the end, then the plot is drawn: a plot that fails keeps the table.
struct TradeoffOutputs {
  AtomicOutputs files;  // the table: committed before the plot is drawn, so a failed plot keeps it
  AtomicOutputs plot_file;
  std::filesystem::path csv, json, plot;  // the temporaries, empty where not asked for
  std::filesystem::path plot_script;      // found at reserve, where a plot is asked for
};

void reserve_outputs(const TradeoffArguments& arguments, TradeoffOutputs& outputs) {
  if (!arguments.plot.empty()) {
    std::string extension = std::filesystem::path(arguments.plot).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".png" && extension != ".svg" && extension != ".pdf") {
      throw UsageError(fmt::format("--plot {}: the plot is drawn as PNG, SVG or PDF, chosen by the extension, not '{}'",
                                   arguments.plot, extension),
                       "name the plot .png, .svg or .pdf");
    }
  }
  if (!arguments.csv.empty()) outputs.csv = outputs.files.reserve(arguments.csv);
  if (!arguments.json.empty()) outputs.json = outputs.files.reserve(arguments.json);
  if (!arguments.plot.empty()) {
    outputs.plot_script = plot_script(arguments.plot);
    outputs.plot = outputs.plot_file.reserve(arguments.plot);
  }
}

void write_text_file(const std::filesystem::path& temporary, const std::string& path, const std::string& text) {
  std::ofstream out(temporary, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw OutputError(path, "cannot write");
}

void write_plot(AtomicOutputs& files, const std::filesystem::path& script, const std::filesystem::path& reserved,
                const std::string& path, const std::string& csv, const std::string& title) {
  std::error_code ignored;
  // The script is another process: it reaches the temporary by its folder's name. Its data goes to the system's
  // temporary folder, as a name beside a temporary already as long as the folder allows would not fit.
  const std::filesystem::path temporary = files.named_path(reserved);
  const std::filesystem::path data =
      std::filesystem::temp_directory_path() / fmt::format("glint-tradeoff-{}.csv", ::getpid());
  {
    std::ofstream out(data, std::ios::binary);
    out << csv;
  }
  // Debian's interpreter, the one python3-matplotlib installs for, ahead of any other python3 on the PATH.
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  // Run directly, not through a shell: no quoting of the paths and title, and an interrupt ends the script too.
  const int status = run_program({python, script.string(), data.string(), temporary.string(), title});
  std::filesystem::remove(data, ignored);
  if (status != 0) {
    throw OutputError(path, fmt::format("the plot script {} failed (exit status {}; what it said is above)",
                                        script.string(), status));
  }
}

int run_tradeoff(const TradeoffArguments& arguments) {
  const RenderOptions command_line = arguments.options->layer();
  TradeoffOutputs outputs;
  reserve_outputs(arguments, outputs);
  const std::optional<std::filesystem::path> file = scene_path(arguments.scene);
  const Scene scene = load_scene(file, command_line);
  const RenderSettings settings = settings_for_scene(scene, command_line);
  const auto [width, height] = frame_size(scene.image, settings.frame);

  // The reference: built-in spheres at reference_segments (JSON scenes); the rest as the command line says.
  std::optional<Scene> smooth;
  bool has_spheres = false;
  if (!file || file->extension() == ".json") {
    RenderOptions finer = command_line;
    finer.segments = reference_segments;
    smooth = load_scene(file, finer);
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
      has_spheres = has_spheres || smooth->meshes[i].vertices.size() != scene.meshes[i].vertices.size();
    }
  }
  const Scene& truth_scene = has_spheres ? *smooth : scene;
  RenderSettings reference_settings = settings;
  reference_settings.frame.engine = Engine::reference;
  const int samples = settings.frame.reference_samples;
  std::fprintf(stderr, "glint: tradeoff: reference, %dx%d samples per pixel\n", samples, samples);
  const auto reference_start = Clock::now();
  const ReferenceImage exact = render_reference_exact(truth_scene, reference_settings);
  const double reference_ms = elapsed_ms(reference_start);
  const Image reference = rounded_image(exact);
  const std::vector<bool> edges = edge_pixels(exact, 1);
  // Its own convergence: S against 2S. No row can be measured as closer to the truth than this.
  std::fprintf(stderr, "glint: tradeoff: reference convergence, %dx%d samples per pixel\n", 2 * samples, 2 * samples);
  RenderSettings denser = reference_settings;
  denser.frame.reference_samples = std::min(2 * samples, 64);
  const QualityMetrics convergence = measure_quality(reference, render_reference(truth_scene, denser), edges);

  std::vector<Row> rows;
  const std::vector<Variant> list = variants(has_spheres);
  std::string gl_renderer;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Variant& variant = list[i];
    std::fprintf(stderr, "glint: tradeoff: %zu/%zu %s\n", i + 1, list.size(), variant.name.c_str());
    RenderOptions options = command_line;
    options.merge(variant.knobs);
    const std::optional<Scene> reloaded =
        variant.knobs.segments ? std::optional<Scene>(load_scene(file, options)) : std::nullopt;
    const Scene& variant_scene = reloaded ? *reloaded : scene;
    const RenderSettings variant_settings = settings_for_scene(variant_scene, options);
    Row row;
    row.variant = variant;
    row.settings = settings_summary(variant_settings);
    const auto cold_start = Clock::now();
    Renderer renderer(variant_settings.backend);
    const PreparedScene prepared = prepare_scene(variant_scene);
    Image image = renderer.render(prepared, variant_settings);
    row.cold_ms = elapsed_ms(cold_start);
    gl_renderer = renderer.gl_info().renderer;
    std::vector<double> frame_ms;
    for (int frame = 0; frame < arguments.frames; ++frame) {
      const auto start = Clock::now();
      image = renderer.render(prepared, variant_settings);
      frame_ms.push_back(elapsed_ms(start));
    }
    row.ms = median(frame_ms);
    row.metrics = measure_quality(image, reference, edges);
    row.limited = row.metrics.psnr >= convergence.psnr;
    rows.push_back(std::move(row));
  }
  mark_pareto_front(rows);

  std::printf("glint tradeoff: %s at %dx%d on %s (%s)\n", scene.file.c_str(), width, height, gl_renderer.c_str(),
              cpu_model().c_str());
  std::printf("reference: %dx%d samples per pixel, %.0f ms; against %dx%d: PSNR %s dB, max %s levels%s\n", samples,
              samples, reference_ms, denser.frame.reference_samples, denser.frame.reference_samples,
              number(convergence.psnr, 2).c_str(), number(convergence.max_levels, 0).c_str(),
              has_spheres ? fmt::format(", spheres at --segments {}", reference_segments).c_str() : "");
  std::printf("%-28s %9s %9s %10s %8s %5s %7s %8s %8s %8s %8s %s\n", "setting", "cold ms", "ms", "rmse", "psnr", "max",
              ">1 lvl", "ssim", "flip", "interior", "edge", "pareto");
  for (const Row& row : rows) {
    const QualityMetrics& m = row.metrics;
    std::printf("%-28s %9.1f %9.1f %10.3g %7s%s %5s %6.2f%% %8.5f %8.5f %8s %8s %s\n", row.variant.name.c_str(),
                row.cold_ms, row.ms, m.rmse, number(m.psnr, 2).c_str(), row.limited ? "*" : " ",
                number(m.max_levels, 0).c_str(), 100.0 * m.over_one_level, m.ssim, m.flip,
                number(m.psnr_interior, 2).c_str(), number(m.psnr_edge, 2).c_str(), row.pareto ? "yes" : "");
  }
  if (std::any_of(rows.begin(), rows.end(), [](const Row& row) { return row.limited; })) {
    std::printf("* at or above the reference's own convergence: the true error may be smaller or larger\n");
  }

  const std::string csv = csv_text(rows);
  if (!arguments.csv.empty()) write_text_file(outputs.csv, arguments.csv, csv);
  if (!arguments.json.empty()) {
    nlohmann::json report = {{"scene", scene.file},
                             {"width", width},
                             {"height", height},
                             {"gl_renderer", gl_renderer},
                             {"cpu", cpu_model()},
                             {"frames", arguments.frames},
                             {"reference",
                              {{"samples_per_axis", samples},
                               {"ms", reference_ms},
                               {"sphere_segments", has_spheres ? nlohmann::json(reference_segments) : nlohmann::json()},
                               {"convergence",
                                {{"samples_per_axis", denser.frame.reference_samples},
                                 {"psnr", json_number(convergence.psnr)},
                                 {"rmse", convergence.rmse},
                                 {"max_levels", convergence.max_levels}}}}}};
    nlohmann::json list_json = nlohmann::json::array();
    for (const Row& row : rows) {
      const QualityMetrics& m = row.metrics;
      list_json.push_back({{"name", row.variant.name},
                           {"kind", row.variant.kind},
                           {"settings", row.settings},
                           {"cold_ms", row.cold_ms},
                           {"ms", row.ms},
                           {"rmse", m.rmse},
                           {"psnr", json_number(m.psnr)},
                           {"max_levels", m.max_levels},
                           {"over_one_level", m.over_one_level},
                           {"ssim", m.ssim},
                           {"flip", m.flip},
                           {"psnr_interior", json_number(m.psnr_interior)},
                           {"psnr_edge", json_number(m.psnr_edge)},
                           {"pareto", row.pareto},
                           {"limited", row.limited}});
    }
    report["rows"] = list_json;
    write_text_file(outputs.json, arguments.json, json_text(report, 2) + "\n");
  }
  outputs.files.commit();  // the table is in place whatever becomes of the plot
  if (!arguments.plot.empty()) {
    write_plot(outputs.plot_file, outputs.plot_script, outputs.plot, arguments.plot, csv,
               fmt::format("{} at {}x{}, {}", scene.file, width, height, gl_renderer));
    outputs.plot_file.commit();
  }
  return 0;
}

}  // namespace

void add_tradeoff_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<TradeoffArguments>();
  CLI::App* command =
      app.add_subcommand("tradeoff", "the speed/accuracy table of every quality setting against the reference engine");
  add_scene_argument(*command, arguments->scene);
  arguments->options = std::make_unique<RenderOptionBindings>(*command, RenderOptionBindings::Rows::measured);
  command->add_option("--frames", arguments->frames, "frames timed per row after the first, 1 to 1000 [default: 5]")
      ->type_name("N")
      ->check(whole_number_from(1, 1000));
  command->add_option("--csv", arguments->csv, "write the table as CSV");
  command->add_option("--json", arguments->json, "write the table and the reference's convergence as JSON");
  command->add_option("--plot", arguments->plot,
                      "draw error against time (PNG, SVG or PDF by extension; python3-matplotlib)");
  command->callback([arguments, &run] { run = [arguments] { return run_tradeoff(*arguments); }; });
}

}  // namespace glint::cli
