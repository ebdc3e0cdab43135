// The 8-bit PNG encode of one frame, piece by piece (issue 11.1; docs/dev/architecture.md, "Encoding"): the built-in
// crates scene at 800x600 with glint's defaults, rendered once, then
//   BM_Quantize8:  linear float -> dithered sRGB codes, one thread (AVX2 where the CPU has it)
//   BM_Quantize8Portable: the same one value at a time (to8_row_portable), what a CPU without AVX2 runs
//   BM_WritePng/L: write_image to a temporary file, as `glint render` writes it (the whole encode phase), at
//                  --png-level L (1, the default, is glint's run-length deflate; the others zlib's levels)
// Measurements only, never a pass/fail test. Run: build/bench/glint_png_encode_benchmark [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <filesystem>

#include "renderer/base/atomic_file.h"
#include "renderer/image/image_io.h"
#include "renderer/image/quantize.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_validate.h"

namespace {

using namespace glint;

const Image& frame() {
  static const Image image = [] {
    Scene scene = builtin_crates_scene({});
    validate_scene(scene);
    Renderer renderer(BackendKind::automatic, 0);
    return renderer.render(prepare_scene(scene), RenderSettings{});
  }();
  return image;
}

void BM_Quantize8(benchmark::State& state) {
  const Image& image = frame();
  const EncodeOptions options{OutputSettings{}};
  for (auto _ : state) {
    std::vector<std::uint8_t> codes = image_io_detail::quantize8(image, options, 3);
    benchmark::DoNotOptimize(codes.data());
  }
}
BENCHMARK(BM_Quantize8)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Quantize8Portable(benchmark::State& state) {
  const Image& image = frame();
  const auto quantizer = image_io_detail::ColorQuantizer::shared(Transfer::srgb, 2.2, true);
  std::vector<std::uint8_t> codes(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (auto _ : state) {
    for (int y = 0; y < image.height; ++y) {
      quantizer->to8_row_portable(
          image.pixel(0, y), image.width, y, 3,
          codes.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3);
    }
    benchmark::DoNotOptimize(codes.data());
  }
}
BENCHMARK(BM_Quantize8Portable)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WritePng(benchmark::State& state) {
  const Image& image = frame();
  OutputSettings output;
  output.png_level = static_cast<int>(state.range(0));
  const EncodeOptions options{output};
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "glint-png-encode-benchmark.png";
  for (auto _ : state) {
    AtomicOutputs files;
    write_image(image, files.reserve(file), ImageFormat::png, options);
    files.commit();
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(file));
}
BENCHMARK(BM_WritePng)->Arg(1)->Arg(0)->Arg(2)->Arg(3)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
