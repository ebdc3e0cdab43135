// The reference engine as a whole: the analytic plane to 1e-12, convergence as the samples grow, deterministic
// jitter, culling, alpha compositing in exact per-ray order, and what it leaves out.
#include "renderer/reference/reference_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "renderer/image/image_io.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/scene/builtin_meshes.h"
#include "renderer/scene/camera.h"
#include "tests/render/analytic_plane.h"

namespace glint {
namespace {

RenderSettings samples(int per_axis, bool jitter = false) {
  RenderSettings settings;
  settings.frame.reference_samples = per_axis;
  settings.frame.reference_jitter = jitter;
  return settings;
}

TEST(Reference, AnalyticPlaneMatchesTheDoubleEvaluationTo1e12) {
  const PlaneSetup setup;
  const int width = 80, height = 60;
  const Scene scene = plane_scene(setup, width, height);
  const ReferenceImage image = render_reference_exact(scene, samples(1));
  ASSERT_EQ(image.width, width);
  int compared = 0;
  double worst = 0.0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::dvec3 p = plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5);
      if (std::abs(p.x) > setup.half_size * 0.999 || std::abs(p.y) > setup.half_size * 0.999) continue;
      const glm::dvec3 expected = expected_radiance(setup, p);
      for (int c = 0; c < 3; ++c) {
        const double error = std::abs(image.at(x, y)[c] - expected[c]) / expected[c];
        worst = std::max(worst, error);
        ASSERT_LE(error, 1e-12) << "pixel (" << x << ", " << y << ") channel " << c;
      }
      EXPECT_EQ(image.at(x, y).w, 1.0);
      ++compared;
    }
  }
  EXPECT_GT(compared, width * height / 2);
  std::printf("reference analytic plane: %d pixels, worst relative error %.3g\n", compared, worst);
}

// The ORM plane (analytic_plane.h): the reference maps metallic-roughness and occlusion textures per pixel as the
// constant factors are, to double precision.
TEST(Reference, MetallicRoughnessAndOcclusionTexturesMatchTheDoubleEvaluation) {
  PlaneSetup setup;
  setup.ambient = 0.2;
  const OrmPlane orm;
  const int width = 80, height = 60;
  Image texels(2, 2);
  const std::vector<glm::dvec4> values = orm_texels(orm);
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 4; ++c)
      texels.pixel(i % 2, i / 2)[c] = static_cast<float>(values[static_cast<std::size_t>(i)][c]);
  }
  const std::filesystem::path png = std::filesystem::temp_directory_path() / "glint-reference-orm.png";
  write_image(texels, png, ImageFormat::png, EncodeOptions{});
  std::ifstream in(png, std::ios::binary);
  const Scene scene = orm_plane_scene(setup, orm, width, height,
                                      {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
  std::filesystem::remove(png);
  const ReferenceImage image = render_reference_exact(scene, samples(1));
  int compared = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::optional<glm::ivec3> code = orm_code_at(setup, orm, width, height, x, y, 1.0);
      if (!code) continue;
      const glm::dvec3 expected =
          expected_orm_radiance(setup, orm, plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5), *code)
              .radiance;
      for (int c = 0; c < 3; ++c) {
        ASSERT_LE(std::abs(image.at(x, y)[c] - expected[c]), 1e-10 * expected[c])
            << "pixel (" << x << ", " << y << ") channel " << c;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, width * height / 2);
}

// The normal-mapped plane (analytic_plane.h), frames from the triangle and from file tangents of both handedness.
TEST(Reference, NormalTextureTiltsTheNormalByItsTexel) {
  const PlaneSetup setup;
  const int width = 40, height = 30;
  NormalMappedPlane derived, tangent_minus, tangent_plus, mirrored, back;
  tangent_minus.tangent_w = -1.0;
  tangent_plus.tangent_w = 1.0;
  mirrored.mirrored_u = true;
  back.back_face = true;
  for (const NormalMappedPlane& plane : {derived, tangent_minus, tangent_plus, mirrored, back}) {
    Image texels(2, 2);
    for (int i = 0; i < 4; ++i) {
      for (int c = 0; c < 4; ++c) texels.pixel(i % 2, i / 2)[c] = static_cast<float>(normal_texel_value(plane)[c]);
    }
    const std::filesystem::path png = std::filesystem::temp_directory_path() / "glint-reference-normal.png";
    write_image(texels, png, ImageFormat::png, EncodeOptions{});
    std::ifstream in(png, std::ios::binary);
    const Scene scene = normal_mapped_plane_scene(
        setup, plane, width, height, {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
    std::filesystem::remove(png);
    const ReferenceImage image = render_reference_exact(scene, samples(1));
    const glm::dvec3 normal = mapped_plane_normal(plane);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const glm::dvec3 p = plane_point_at_pixel(setup, width, height, x + 0.5, y + 0.5);
        if (std::abs(p.x) > setup.half_size * 0.999 || std::abs(p.y) > setup.half_size * 0.999) continue;
        const glm::dvec3 expected = expected_radiance_with_normal(setup, p, normal).radiance;
        for (int c = 0; c < 3; ++c) {
          ASSERT_LE(std::abs(image.at(x, y)[c] - expected[c]), 1e-10 * expected[c])
              << "pixel (" << x << ", " << y << ") channel " << c << " tangent w " << plane.tangent_w.value_or(0.0);
        }
      }
    }
  }
}

TEST(Reference, PlaneMeanOverSubPixelsIsTheMeanOfTheirCentres) {
  // S x S samples sit at the centres of an S x S grid of sub-pixels: the pixel is their mean, exactly.
  const PlaneSetup setup;
  const int width = 40, height = 30;
  const Scene scene = plane_scene(setup, width, height);
  const ReferenceImage image = render_reference_exact(scene, samples(3));
  const int x = 21, y = 13;
  glm::dvec3 mean(0.0);
  for (int b = 0; b < 3; ++b) {
    for (int a = 0; a < 3; ++a) {
      mean +=
          expected_radiance(setup, plane_point_at_pixel(setup, width, height, x + (a + 0.5) / 3, y + (b + 0.5) / 3));
    }
  }
  mean /= 9.0;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(x, y)[c], mean[c], 1e-12 * mean[c]);
}

double rmse(const ReferenceImage& a, const ReferenceImage& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) sum += (a.pixels[i][c] - b.pixels[i][c]) * (a.pixels[i][c] - b.pixels[i][c]);
  }
  return std::sqrt(sum / static_cast<double>(3 * a.pixels.size()));
}

// S x S samples per pixel, at `width` x `height`.
RenderSettings sized(int per_axis, bool jitter, int width, int height) {
  RenderSettings settings = samples(per_axis, jitter);
  settings.frame.width = width;
  settings.frame.height = height;
  return settings;
}

TEST(Reference, ErrorFallsAsTheSamplesGrow) {
  // The crates at 96x72: edges, textures and the highlight. Against 16 x 16 jittered samples, each doubling of S
  // must lower the error.
  const Scene scene = load_scene(std::nullopt, RenderOptions{});
  const ReferenceImage reference = render_reference_exact(scene, sized(16, true, 96, 72));
  double previous = std::numeric_limits<double>::infinity();
  for (int s : {1, 2, 4, 8}) {
    const double error = rmse(render_reference_exact(scene, sized(s, false, 96, 72)), reference);
    std::printf("S = %d: RMSE %.3g against 16x16 jittered\n", s, error);
    EXPECT_LT(error, previous) << "S = " << s;
    previous = error;
  }
}

TEST(Reference, JitterIsSeededAndDiffersFromTheGrid) {
  const Scene scene = load_scene(std::nullopt, RenderOptions{});
  const ReferenceImage first = render_reference_exact(scene, sized(2, true, 48, 36));
  const ReferenceImage again = render_reference_exact(scene, sized(2, true, 48, 36));
  const ReferenceImage grid = render_reference_exact(scene, sized(2, false, 48, 36));
  ASSERT_EQ(first.width, 48);
  EXPECT_EQ(rmse(first, again), 0.0) << "the same seed, the same image";
  EXPECT_GT(rmse(first, grid), 0.0);
}

// A camera at z = 5 looking down -z at two unit quads of the plane mesh, lit by nothing (emissive only), so each
// surface's colour is its emissive value.
Scene two_quads(AlphaMode mode, double near_alpha, double far_alpha) {
  Scene scene;
  scene.file = "quads";
  scene.image.width = 16;
  scene.image.height = 16;
  scene.camera.position = {0, 0, 5};
  scene.camera.fov_y_deg = 20.0;
  scene.meshes.push_back(make_plane());
  for (const auto& [emissive, alpha] : {std::pair{glm::dvec3(1, 0, 0), far_alpha}, {glm::dvec3(0, 1, 0), near_alpha}}) {
    Material material;
    material.color = glm::dvec3(0.0);
    material.emissive = emissive;
    material.alpha = alpha;
    material.alpha_mode = mode;
    scene.materials.push_back(material);
  }
  // The far quad (red) at z = 0, the near one (green) at z = 1, drawn far first.
  for (std::size_t i = 0; i < 2; ++i) {
    Instance instance;
    instance.material = i;
    instance.world = compose_transform({0, 0, static_cast<double>(i)}, {0, 0, 1}, 0, {3, 3, 1});
    scene.instances.push_back(instance);
  }
  return scene;
}

TEST(Reference, BlendedSurfacesCompositeFarthestFirstAlongEachRay) {
  const ReferenceImage image = render_reference_exact(two_quads(AlphaMode::blend, 0.25, 0.5), samples(1));
  // Background black, alpha 1: red at alpha 0.5 over it, then green at 0.25 over that.
  const glm::dvec4 centre = image.at(8, 8);
  EXPECT_DOUBLE_EQ(centre.x, 0.5 * 0.75);
  EXPECT_DOUBLE_EQ(centre.y, 0.25);
  EXPECT_DOUBLE_EQ(centre.w, 1.0);
}

TEST(Reference, MaskedSurfacesBelowTheCutoffAreSeenThrough) {
  const ReferenceImage image = render_reference_exact(two_quads(AlphaMode::mask, 0.25, 0.75), samples(1));
  const glm::dvec4 centre = image.at(8, 8);
  EXPECT_EQ(centre, glm::dvec4(1, 0, 0, 1)) << "the near quad is below the 0.5 cutoff, the far one above";
}

TEST(Reference, SingleSidedBackFacesAreCulled) {
  Scene scene = two_quads(AlphaMode::opaque, 1.0, 1.0);
  // Turn the near quad around (its back faces the camera) and make it single-sided.
  scene.instances[1].world = compose_transform({0, 0, 1}, {0, 1, 0}, 180, {3, 3, 1});
  scene.materials[1].double_sided = false;
  EXPECT_EQ(render_reference_exact(scene, samples(1)).at(8, 8), glm::dvec4(1, 0, 0, 1));
  scene.materials[1].double_sided = true;
  EXPECT_EQ(render_reference_exact(scene, samples(1)).at(8, 8), glm::dvec4(0, 1, 0, 1));
}

TEST(Reference, PointsAndLinesAreLeftOutWithAWarning) {
  Scene scene = two_quads(AlphaMode::opaque, 1.0, 1.0);
  scene.meshes[0].mode = PrimitiveMode::lines;
  scene.meshes[0].source_path = "/meshes/0";
  ReferenceStats stats;
  const ReferenceImage image = render_reference_exact(scene, samples(1), &stats);
  ASSERT_EQ(stats.warnings.size(), 1u);
  EXPECT_NE(stats.warnings[0].find("quads: /meshes/0: the reference engine leaves out lines"), std::string::npos)
      << stats.warnings[0];
  EXPECT_FALSE(stats.anything_drawn);
  EXPECT_EQ(image.at(8, 8), glm::dvec4(0, 0, 0, 1));
}

}  // namespace
}  // namespace glint
