// The per-frame cost of many frames in one process (issue 11.4; docs/dev/architecture.md, "Frame loop"): the built-in
// crates scene at 800x600 with glint's defaults, the camera moving a little every frame, each frame written as
// an 8-bit PNG. Measurements only, never a pass/fail test.
//   BM_OneFrame:  render then encode and write, one after the other: the per-frame floor of the same work
//                 (draw + readback + encode at the same settings)
//   BM_FrameLoop: render_frames over 16 frames, frame i written on the worker while frame i + 1 renders; its
//                 time per frame (items_per_second) against BM_OneFrame's is the loop's overhead or gain
// Run: build/bench/glint_frame_loop_benchmark [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "bench/crates_renderer.h"
#include "renderer/base/atomic_file.h"
#include "renderer/render/frame_loop.h"

namespace {

using namespace glint;
using glint::bench::crates;
using glint::bench::renderer;

constexpr int frames_per_loop = 16;

std::filesystem::path output_folder() {
  static const std::filesystem::path folder = [] {
    std::filesystem::path made = std::filesystem::temp_directory_path() / "glint-frame-loop-benchmark";
    std::filesystem::create_directories(made);
    return made;
  }();
  return folder;
}

// Frame i: the tutorial's camera moved along x, so no two frames are the same image.
LoopFrame frame(int i) {
  LoopFrame made;
  made.settings.camera.look_from = glm::dvec3(-4.0 + 0.05 * i, 0.0, 17.0);
  made.encode = EncodeOptions(made.settings.output);
  made.outputs.push_back({output_folder() / ("frame" + std::to_string(i % 4) + ".png"), ImageFormat::png});
  return made;
}

void BM_OneFrame(benchmark::State& state) {
  const PreparedScene prepared = prepare_scene(crates());
  int i = 0;
  for (auto _ : state) {
    const LoopFrame one = frame(i++);
    const Image image = renderer().render(prepared, one.settings);
    AtomicOutputs files;
    write_image(image, files.reserve(one.outputs[0].path), one.outputs[0].format, one.encode);
    files.commit();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OneFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameLoop(benchmark::State& state) {
  const PreparedScene prepared = prepare_scene(crates());
  std::vector<LoopFrame> frames;
  frames.reserve(frames_per_loop);
  for (int i = 0; i < frames_per_loop; ++i) frames.push_back(frame(i));
  double waited_ms = 0;
  for (auto _ : state) waited_ms += render_frames(renderer(), prepared, frames).wait_ms;
  state.SetItemsProcessed(state.iterations() * frames_per_loop);
  state.counters["wait_ms_per_frame"] = waited_ms / static_cast<double>(state.iterations() * frames_per_loop);
}
BENCHMARK(BM_FrameLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
