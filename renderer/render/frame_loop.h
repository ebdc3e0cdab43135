#pragma once
// Many frames of one prepared scene in a loop (docs/dev/architecture.md, "Frame loop"): the calling thread, which owns
// the GL context, renders frame i + 1 while a worker thread encodes and writes frame i. The batch and tradeoff
// commands build on it; bench/frame_loop_benchmark.cpp measures it.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/image/image_file.h"
#include "renderer/image/image_io.h"
#include "renderer/render/prepared_scene.h"
#include "renderer/render/renderer.h"

namespace glint {

struct FrameOutput {
  std::filesystem::path path;
  ImageFormat format = ImageFormat::png;
};

struct LoopFrame {
  RenderSettings settings;           // this frame's camera and frame settings (each frame may differ)
  EncodeOptions encode;              // how its outputs are encoded
  std::vector<FrameOutput> outputs;  // written beside a temporary and renamed (base/atomic_file.h)
};

struct LoopStats {
  std::size_t frames = 0;
  double render_ms = 0;  // on the calling thread: Renderer::render of every frame
  double wait_ms = 0;    // the calling thread waiting for the worker: what the overlap did not hide
  double total_ms = 0;   // first render to the last output in place
  FrameStats last;       // the last frame's
};

// Renders `frames` in order and returns once the last frame's outputs are in place. The first error (a render, an
// encode or a write) stops the loop and is rethrown once the worker is idle; frames written before it stay.
LoopStats render_frames(Renderer& renderer, const PreparedScene& prepared, const std::vector<LoopFrame>& frames);

}  // namespace glint
