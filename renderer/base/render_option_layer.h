#pragma once
// One layer of render option values (a scene's render block, the command line, a batch job's line), before the
// option table (renderer/base/render_options.h) merges and resolves the layers into RenderSettings.
#include <cmath>
#include <cstddef>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/settings.h"

namespace glint {

// --time START:END:STEP: the times START, START + STEP, ... up to END (and END itself within a thousandth of a step),
// one frame each (docs/cli.md, "Sequences").
struct TimeSequence {
  double start = 0.0, end = 0.0, step = 1.0;
  std::size_t frames() const { return static_cast<std::size_t>(std::floor((end - start) / step + 1e-3)) + 1; }
  double time(std::size_t frame) const { return start + static_cast<double>(frame) * step; }
  bool operator==(const TimeSequence&) const = default;
};
inline constexpr std::size_t max_sequence_frames = 100000;

// One layer of option values, every one optional. Layers are merged (a scene's render block, then the command
// line, later a batch job) and resolved into RenderSettings.
struct RenderOptions {
  // What the scene file yields (LoadOptions): the command line and batch jobs only.
  std::optional<std::vector<std::string>> set;
  std::optional<int> scene;
  std::optional<std::string> camera;
  std::optional<bool> allow_external;
  std::optional<LightFalloff> light_falloff;
  std::optional<double> time;
  // Set instead of `time` by the command line's --time START:END:STEP; glint render makes one view per frame of it.
  // No row of its own: merged, resolved and reported through the views' `time`.
  std::optional<TimeSequence> time_sequence;
  std::optional<std::string> animation;
  std::optional<int> segments;
  std::optional<int> max_texture_pixels;
  std::optional<int> max_vertices;
  // The camera, the frame, the outputs, the back-end.
  std::optional<int> width, height;
  std::optional<Quality> quality;
  std::optional<std::string> auto_quality;
  std::optional<Engine> engine;
  std::optional<int> reference_samples;
  std::optional<bool> reference_jitter;
  std::optional<glm::dvec3> look_from, look_at, up;
  std::optional<double> fov;
  std::optional<int> msaa;
  std::optional<int> ssaa;
  std::optional<Precision> precision;
  std::optional<Lighting> lighting;
  std::optional<double> texture_lod_bias;
  std::optional<TextureFilter> texture_filter;
  std::optional<Transfer> transfer;
  std::optional<ToneMap> tone_map;
  std::optional<double> gamma;
  std::optional<int> bit_depth;
  std::optional<int> png_level;
  std::optional<bool> dither;
  std::optional<ExrType> exr_type;
  std::optional<double> exposure;
  std::optional<glm::dvec2> depth_range;
  std::optional<glm::dvec4> background;
  std::optional<bool> transparent;
  std::optional<std::vector<PassKind>> passes;
  std::optional<NormalSpace> normal_space;
  std::optional<double> depth_background;
  std::optional<BackendKind> backend;
  std::optional<int> device;
  std::optional<int> threads;

  // Values set in `over` replace those here.
  void merge(const RenderOptions& over);
  bool operator==(const RenderOptions&) const = default;
};

}  // namespace glint
