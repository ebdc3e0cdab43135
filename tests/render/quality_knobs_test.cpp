// Each quality knob changes what it claims, measured against the reference engine (docs/dev/reference.md) at small
// sizes: supersampling lowers the error at edges, nearest filtering raises it inside textured faces, vertex lighting
// and coarse spheres raise it, anisotropic filtering lowers it, and the presets are ordered by accuracy. Each claim
// must hold by a margin of 1 dB of PSNR: a knob's effect, not a rounding's. Timings are the tradeoff benchmark's
// (docs/quality.md, "Speed against accuracy"), never asserted here.
#include <gtest/gtest.h>

#include "renderer/compare/quality_metrics.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/reference/reference_renderer.h"
#include "renderer/render/renderer.h"

namespace glint {
namespace {

struct Truth {
  Image image;
  std::vector<bool> edges;
};

// The reference at 8 x 8 samples of `scene`, at the size `options` gives it.
Truth reference_of(const Scene& scene, const RenderSettings& settings) {
  RenderSettings reference = settings;
  reference.frame.engine = Engine::reference;
  const ReferenceImage exact = render_reference_exact(scene, reference);
  return {rounded_image(exact), edge_pixels(exact, 1)};
}

class QualityKnobs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer_ = std::make_unique<Renderer>(BackendKind::automatic, 0); }
  static void TearDownTestSuite() { renderer_.reset(); }

  // The crates at 160 x 120 with `knobs` over the defaults (the final preset).
  static QualityMetrics crates_with(const RenderOptions& knobs) {
    static const Scene scene = load_scene(std::nullopt, RenderOptions{});
    static const Truth truth = reference_of(scene, settings_for(scene, {}));
    return measure_quality(renderer_->render(scene, settings_for(scene, knobs)), truth.image, truth.edges);
  }

  static RenderSettings settings_for(const Scene& scene, RenderOptions knobs) {
    knobs.width = 160;
    knobs.height = 120;
    return settings_for_scene(scene, knobs);
  }

  static std::unique_ptr<Renderer> renderer_;
};
std::unique_ptr<Renderer> QualityKnobs::renderer_;

TEST_F(QualityKnobs, SupersamplingLowersTheErrorAtEdges) {
  RenderOptions single, supersampled;
  single.msaa = 1;
  supersampled.msaa = 1;
  supersampled.ssaa = 2;
  const QualityMetrics one = crates_with(single), two = crates_with(supersampled);
  std::printf("edge PSNR: --msaa 1 %.2f dB, --ssaa 2 --msaa 1 %.2f dB\n", one.psnr_edge, two.psnr_edge);
  EXPECT_GT(two.psnr_edge, one.psnr_edge + 1.0);
  EXPECT_GT(two.psnr, one.psnr);
}

TEST_F(QualityKnobs, NearestFilteringRaisesTheErrorInsideTexturedFaces) {
  RenderOptions nearest, trilinear;
  nearest.texture_filter = TextureFilter::nearest;
  trilinear.texture_filter = TextureFilter::trilinear;
  const QualityMetrics coarse = crates_with(nearest), fine = crates_with(trilinear);
  std::printf("interior PSNR: nearest %.2f dB, trilinear %.2f dB\n", coarse.psnr_interior, fine.psnr_interior);
  EXPECT_LT(coarse.psnr_interior, fine.psnr_interior - 1.0);
}

TEST_F(QualityKnobs, AnisotropicFilteringLowersTheErrorOnObliqueFaces) {
  RenderOptions anisotropic, trilinear;
  anisotropic.texture_filter = TextureFilter::anisotropic;
  trilinear.texture_filter = TextureFilter::trilinear;
  const QualityMetrics sharp = crates_with(anisotropic), blurred = crates_with(trilinear);
  std::printf("PSNR: anisotropic %.2f dB, trilinear %.2f dB\n", sharp.psnr, blurred.psnr);
  EXPECT_GT(sharp.psnr, blurred.psnr + 1.0);
}

TEST_F(QualityKnobs, VertexLightingRaisesTheError) {
  RenderOptions vertex;
  vertex.lighting = Lighting::vertex;
  const QualityMetrics per_vertex = crates_with(vertex), per_fragment = crates_with({});
  std::printf("PSNR: vertex lighting %.2f dB, fragment %.2f dB\n", per_vertex.psnr, per_fragment.psnr);
  EXPECT_LT(per_vertex.psnr, per_fragment.psnr - 1.0);
}

TEST_F(QualityKnobs, PresetsAreOrderedByAccuracy) {
  double previous = 0.0;
  for (Quality quality : {Quality::draft, Quality::preview, Quality::final}) {
    RenderOptions preset;
    preset.quality = quality;
    const double psnr = crates_with(preset).psnr;
    std::printf("--quality %s: %.2f dB\n", std::string(to_string(quality)).c_str(), psnr);
    EXPECT_GE(psnr, previous) << to_string(quality);
    previous = psnr;
  }
}

TEST_F(QualityKnobs, CoarserSpheresRaiseTheError) {
  // scenes/three_lights.json: a sphere among other shapes. The truth is its sphere at 512 slices.
  const std::filesystem::path file = std::filesystem::path(GLINT_SOURCE_DIR) / "scenes/three_lights.json";
  RenderOptions smooth;
  smooth.segments = 512;
  const Scene truth_scene = load_scene(file, smooth);
  const Truth truth = reference_of(truth_scene, settings_for(truth_scene, {}));
  double previous = 0.0;
  for (int segments : {8, 24, 96}) {
    RenderOptions coarse;
    coarse.segments = segments;
    const Scene scene = load_scene(file, coarse);
    const double psnr =
        measure_quality(renderer_->render(scene, settings_for(scene, {})), truth.image, truth.edges).psnr;
    std::printf("--segments %d: %.2f dB\n", segments, psnr);
    EXPECT_GT(psnr, previous) << segments;
    previous = psnr;
  }
}

}  // namespace
}  // namespace glint
