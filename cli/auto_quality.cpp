#include "cli/auto_quality.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"
#include "renderer/compare/quality_metrics.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/reference/reference_renderer.h"

namespace glint::cli {
namespace {

struct Step {
  std::string name;
  RenderOptions knobs;
};

// The GL engine's settings from the cheapest to the most accurate: the Pareto front `glint tradeoff` measures on
// the built-in scene (docs/quality.md, "Speed against accuracy"; 800x600, llvmpipe on the project's 2-core machine,
// two runs of the build of eee71b7: draft 8-11 ms 47.1 dB, --msaa 1 8-11 ms 50.1 dB, --ssaa 2 --msaa 1 25-44 ms
// 56.0 dB, --ssaa 2 48-50 ms 57.3 dB, --ssaa 3 426-450 ms 61.2 dB, --ssaa 4 713-890 ms 62.3 dB; preview and final
// are dominated by draft and --msaa 1). Issue 29: a fixed list of presets and --ssaa 3 skipped --ssaa 2 --msaa 1,
// which met psnr:48 at a fraction of the cost. Last, for textured scenes, anisotropic filtering on the finest step.
std::vector<Step> ladder() {
  std::vector<Step> steps;
  Step draft{"--quality draft", {}};
  draft.knobs.quality = Quality::draft;
  steps.push_back(draft);
  const auto add = [&](int ssaa, std::optional<int> msaa, std::optional<TextureFilter> filter) {
    Step step;
    if (ssaa > 1) {
      step.name = fmt::format("--ssaa {}", ssaa);
      step.knobs.ssaa = ssaa;
    }
    if (msaa) {
      step.name += fmt::format("{}--msaa {}", step.name.empty() ? "" : " ", *msaa);
      step.knobs.msaa = msaa;
    }
    if (filter) {
      step.name += fmt::format(" --texture-filter {}", to_string(*filter));
      step.knobs.texture_filter = filter;
    }
    steps.push_back(step);
  };
  add(1, 1, std::nullopt);
  add(2, 1, std::nullopt);
  add(2, std::nullopt, std::nullopt);  // with the default --msaa 4
  add(3, std::nullopt, std::nullopt);
  add(4, std::nullopt, std::nullopt);
  add(4, std::nullopt, TextureFilter::anisotropic);
  return steps;
}

bool meets(const QualityTarget& target, const QualityMetrics& metrics) {
  return target.measure == QualityTarget::Measure::psnr ? metrics.psnr >= target.bound
                                                        : metrics.max_levels <= target.bound;
}

}  // namespace

QualityChoice choose_quality(Renderer& renderer, const Scene& scene, const RenderOptions& command_line) {
  const RenderSettings asked = settings_for_scene(scene, command_line);
  const std::string& text = *asked.frame.auto_quality;
  const QualityTarget target = *parse_quality_target(text);
  const auto [width, height] = frame_size(scene.image, asked.frame);
  // The trial: at most 200 pixels wide, the aspect kept (at least 1 pixel each way).
  const double scale = std::min(1.0, 200.0 / width);
  const int trial_width = std::max(1, static_cast<int>(std::lround(width * scale)));
  const int trial_height = std::max(1, static_cast<int>(std::lround(height * scale)));
  const auto at_trial_size = [&](RenderOptions options) {
    options.width = trial_width;
    options.height = trial_height;
    options.auto_quality.reset();
    return options;
  };
  RenderSettings reference_settings = settings_for_scene(scene, at_trial_size(command_line));
  reference_settings.frame.engine = Engine::reference;
  const ReferenceImage exact = render_reference_exact(scene, reference_settings);
  const Image reference = rounded_image(exact);
  const std::vector<bool> edges = edge_pixels(exact, 1);

  QualityChoice choice;
  nlohmann::json report = {{"target", text}, {"trial", {trial_width, trial_height}}};
  nlohmann::json tried = nlohmann::json::array();
  std::string misses;
  for (const Step& step : ladder()) {
    // The step under the command line: a knob given there stays as given.
    RenderOptions options = step.knobs;
    options.merge(command_line);
    options.auto_quality.reset();
    const RenderSettings trial = settings_for_scene(scene, at_trial_size(options));
    const QualityMetrics metrics = measure_quality(renderer.render(scene, trial), reference, edges);
    const bool met = meets(target, metrics);
    tried.push_back({{"setting", step.name},
                     {"psnr", std::isinf(metrics.psnr) ? nlohmann::json("inf") : nlohmann::json(metrics.psnr)},
                     {"max_levels", metrics.max_levels},
                     {"met", met}});
    const std::string measured = fmt::format("{:.1f} dB, max {} levels", metrics.psnr, metrics.max_levels);
    if (met) {
      choice.settings = settings_for_scene(scene, options);
      choice.options = options;
      choice.chosen = step.name;
      choice.met = true;
      choice.summary = fmt::format("auto-quality {}: {} ({} at {}x{}{})", text, step.name, measured, trial_width,
                                   trial_height, misses.empty() ? "" : "; " + misses);
      break;
    }
    misses += fmt::format("{}{}: {}", misses.empty() ? "" : ", ", step.name, measured);
  }
  if (!choice.met) {
    // No GL setting is good enough: the reference engine is, by definition.
    RenderOptions options = command_line;
    options.engine = Engine::reference;
    options.auto_quality.reset();
    choice.settings = settings_for_scene(scene, options);
    choice.options = options;
    choice.chosen = "--engine reference";
    choice.summary = fmt::format("auto-quality {}: no GL setting met it at {}x{} ({}): the reference engine renders",
                                 text, trial_width, trial_height, misses);
  }
  choice.settings.frame.auto_quality = text;  // named in the metadata's settings summary
  report["tried"] = tried;
  report["chosen"] = choice.chosen;
  choice.report = json_text(report);
  return choice;
}

}  // namespace glint::cli
