#include "cli/auto_quality.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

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

// The GL engine's settings from the cheapest to the most accurate, as `glint tradeoff` measured them on the
// built-in scene and Duck (docs/quality.md, "Speed against accuracy"): the presets, then more supersampling and
// filtering.
std::vector<Step> ladder() {
  std::vector<Step> steps;
  for (Quality quality : {Quality::draft, Quality::preview, Quality::final}) {
    Step step{fmt::format("--quality {}", to_string(quality)), {}};
    step.knobs.quality = quality;
    steps.push_back(step);
  }
  const auto add = [&](std::string name, int ssaa, int msaa, TextureFilter filter) {
    Step step{std::move(name), {}};
    step.knobs.ssaa = ssaa;
    step.knobs.msaa = msaa;
    step.knobs.texture_filter = filter;
    steps.push_back(step);
  };
  add("--ssaa 3 --msaa 1 --texture-filter anisotropic", 3, 1, TextureFilter::anisotropic);
  add("--ssaa 4 --msaa 1 --texture-filter anisotropic", 4, 1, TextureFilter::anisotropic);
  add("--ssaa 4 --msaa 4 --texture-filter anisotropic", 4, 4, TextureFilter::anisotropic);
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
  const int width = asked.frame.width.value_or(scene.image.width);
  const int height = asked.frame.height.value_or(scene.image.height);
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
