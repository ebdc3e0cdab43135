#pragma once
// A frame's ground-truth passes beside its colour (docs/passes.md): one layer per pass asked for, each the frame's
// size, top row first, with the channel names the multi-layer EXR writes (OpenEXR's, Nuke's and Blender's: Z, N.X,
// P.X, ...). Float passes hold floats; the ID passes unsigned 32-bit integers, 0 where no surface is.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "renderer/base/settings.h"

namespace glint {

// The EXR channel names of a pass, in order: its number of components.
std::span<const std::string_view> pass_channels(PassKind pass);
// The ID passes: UINT channels, never filtered.
bool is_integer_pass(PassKind pass);

struct PassLayer {
  PassKind pass = PassKind::depth;
  int components = 1;              // pass_channels(pass).size()
  std::vector<float> values;       // float passes: width * height * components
  std::vector<std::uint32_t> ids;  // ID passes: width * height
};

struct FramePasses {
  int width = 0, height = 0;
  std::vector<PassLayer> layers;  // in the order the passes were asked for

  // Layers for `passes` of a width x height frame, each filled with its background value: depth and distance
  // `depth_background`, the rest 0.
  FramePasses(int w, int h, std::span<const PassKind> passes, double depth_background);
  FramePasses() = default;
  // Layers for `passes` of a width x height frame, for a writer that writes every pixel (PassWriter does): the
  // buffers of layers this frame holds already are kept as they are, neither allocated nor filled (a fresh buffer
  // costs its page faults, a fill its time: docs/passes.md, "Cost").
  void reuse_for(int w, int h, std::span<const PassKind> passes);

  const PassLayer* find(PassKind pass) const;
  PassLayer* find(PassKind pass);
  bool empty() const { return layers.empty(); }
  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

}  // namespace glint
