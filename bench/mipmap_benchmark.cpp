// Mipmap chains: glint's CPU chain (image/mipmap.h: decode, 2x2 average in linear light, exact re-encode, then the
// upload of every level) against llvmpipe's glGenerateMipmap (level 0 uploaded, the GL builds the rest), per
// texture size (issue 11.2; docs/dev/architecture.md, "Textures decoded ahead"). Measurements only, never a pass/fail
// test.
//   BM_CpuChain/N:        build_mip_chain + upload of the N x N chain, finished
//   BM_GlGenerateMipmap/N: upload of level 0 + glGenerateMipmap, read back of level 1 (which waits for it)
// Before the benchmarks run, the first glGenerateMipmap of the process is timed on its own ("first_generate_ms" in
// the context block): it includes compiling the internal shader that every process compiles again. The largest
// difference between the two chains' level 1 at 512 x 512, in 8-bit codes, is reported as "level1_max_diff".
// Run: build/bench/glint_mipmap_benchmark [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "renderer/base/stopwatch.h"
#include "renderer/gl/mipmap_generation.h"
#include "renderer/image/mipmap.h"

namespace {

using namespace glint;

gl::Context& context() {
  static const std::unique_ptr<gl::Context> shared = gl::create_context(BackendKind::automatic, 0);
  return *shared;
}

// Deterministic texture-like content: smooth gradients with a hash's noise on top, so that neither chain meets a
// constant image.
Rgba8Image test_texture(int size) {
  Rgba8Image image;
  image.width = image.height = size;
  image.rgba.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 4);
  std::size_t offset = 0;  // four bytes a texel, row by row
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x, offset += 4) {
      const unsigned hash = (static_cast<unsigned>(x) * 73856093u) ^ (static_cast<unsigned>(y) * 19349663u);
      image.rgba[offset] = static_cast<unsigned char>(x * 255 / size);
      image.rgba[offset + 1] = static_cast<unsigned char>(y * 255 / size);
      image.rgba[offset + 2] = static_cast<unsigned char>(hash % 256);
      image.rgba[offset + 3] = 255;
    }
  }
  return image;
}

gl::MipLevelView view(const Rgba8Image& image) {
  return {image.width, image.height, image.rgba.data()};
}

void BM_CpuChain(benchmark::State& state) {
  const Rgba8Image base = test_texture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const std::vector<Rgba8Image> chain = build_mip_chain(base);
    std::vector<gl::MipLevelView> levels;
    levels.reserve(chain.size());
    for (const Rgba8Image& level : chain) levels.push_back(view(level));
    gl::upload_mip_levels(context(), levels);
  }
}
BENCHMARK(BM_CpuChain)->RangeMultiplier(2)->Range(64, 2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GlGenerateMipmap(benchmark::State& state) {
  const Rgba8Image base = test_texture(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(gl::generate_mipmaps(context(), view(base)));
}
BENCHMARK(BM_GlGenerateMipmap)->RangeMultiplier(2)->Range(64, 2048)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  const Rgba8Image small = test_texture(64);
  gl::Context& gl = context();
  const auto first = Clock::now();
  gl::generate_mipmaps(gl, view(small));
  benchmark::AddCustomContext("first_generate_ms", std::to_string(elapsed_ms(first)));
  const auto second = Clock::now();
  gl::generate_mipmaps(gl, view(small));
  benchmark::AddCustomContext("second_generate_ms", std::to_string(elapsed_ms(second)));

  const Rgba8Image base = test_texture(512);
  const std::vector<unsigned char> generated = gl::generate_mipmaps(gl, view(base));
  const std::vector<Rgba8Image> chain = build_mip_chain(base);
  int largest = 0;
  for (std::size_t i = 0; i < generated.size(); ++i)
    largest = std::max(largest, std::abs(generated[i] - chain[1].rgba[i]));
  benchmark::AddCustomContext("level1_max_diff", std::to_string(largest));

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
