#pragma once
// --auto-quality EPS (docs/quality.md, "--auto-quality EPS"): the cheapest setting of the quality ladder whose error on
// a small trial render of this scene, against the reference engine, meets EPS.
#include <string>
#include <vector>

#include "renderer/base/render_options.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene.h"

namespace glint::cli {

struct QualityChoice {
  RenderSettings settings;  // what to render with
  RenderOptions options;    // the layer those settings come from: the step under the command line's own knobs
  std::string chosen;       // the ladder step, e.g. "--ssaa 2 --msaa 1"
  bool met = false;         // false: no GL step met EPS and the reference engine renders instead
  std::string report;       // JSON: the target, the trial size and each step tried with its error
  std::string summary;      // one line for stderr
};

// Tries the ladder's steps in order of cost on `renderer` at a trial size (the image scaled to at most 200 pixels
// wide), each under the command line's own knobs, and returns the first that meets the target in `command_line`.
QualityChoice choose_quality(Renderer& renderer, const Scene& scene, const RenderOptions& command_line);

}  // namespace glint::cli
