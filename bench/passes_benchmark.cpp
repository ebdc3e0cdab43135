// What the ground-truth passes cost (docs/passes.md, "Cost"): the built-in crates scene at 800x600 with glint's
// defaults (MSAA 4), rendered to linear float with no pass, with each pass alone and with every pass, in one process.
// The time is the renderer's whole frame (upload, draw, resolve, readback, and the passes' conversion on the CPU);
// bytes_per_sample counts the multisample storage of one sample, colour and depth included (the point-sampled passes
// take none: they are drawn single-sample), and pass_bytes what the finished passes hold. Measurements only, never a
// pass/fail test. Run: build/bench/glint_passes_benchmark [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/crates_renderer.h"
#include "renderer/render/attachments.h"
#include "renderer/render/renderer.h"

namespace {

using namespace glint;
using glint::bench::crates;
using glint::bench::renderer;

void render_with(benchmark::State& state, const std::vector<PassKind>& passes) {
  const PreparedScene prepared = prepare_scene(crates());
  RenderSettings settings;
  settings.frame.passes = passes;
  std::size_t pass_bytes = 0;
  FrameStats stats;
  for (auto _ : state) {
    Image image = renderer().render(prepared, settings, &stats);
    FramePasses made = renderer().take_passes();
    pass_bytes = 0;
    for (const PassLayer& layer : made.layers)
      pass_bytes += layer.values.size() * sizeof(float) + layer.ids.size() * sizeof(std::uint32_t);
    benchmark::DoNotOptimize(image.rgba.data());
    renderer().recycle(std::move(image));
    renderer().recycle(std::move(made));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["bytes_per_sample"] =
      static_cast<double>(sample_bytes(Precision::rgba32f, multisampled_part(pass_attachments(passes))) + 4);
  state.counters["pass_bytes"] = static_cast<double>(pass_bytes);
  // The phases of the whole run, per frame: where the passes' time goes.
  const auto per_frame = [&](double ms) { return ms / static_cast<double>(state.iterations()); };
  state.counters["draw_ms"] = per_frame(stats.draw_ms);
  state.counters["readback_ms"] = per_frame(stats.readback_ms);
  state.counters["bands"] = stats.bands;
}

void BM_Frame(benchmark::State& state, const std::vector<PassKind>& passes) {
  render_with(state, passes);
}

const std::vector<PassKind> every_pass{
    PassKind::depth,    PassKind::distance, PassKind::normal,      PassKind::geometric_normal,
    PassKind::position, PassKind::uv,       PassKind::instance_id, PassKind::material_id,
    PassKind::mesh_id,  PassKind::albedo,   PassKind::coverage};

}  // namespace

BENCHMARK_CAPTURE(BM_Frame, colour_only, std::vector<PassKind>{})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, depth, std::vector<PassKind>{PassKind::depth})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, position, std::vector<PassKind>{PassKind::position})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, normal, std::vector<PassKind>{PassKind::normal})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, geometric_normal, std::vector<PassKind>{PassKind::geometric_normal})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, uv, std::vector<PassKind>{PassKind::uv})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, instance_id, std::vector<PassKind>{PassKind::instance_id})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, albedo, std::vector<PassKind>{PassKind::albedo})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, depth_normal_ids,
                  std::vector<PassKind>{PassKind::depth, PassKind::normal, PassKind::instance_id,
                                        PassKind::material_id})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, every_pass, every_pass)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
