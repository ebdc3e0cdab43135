// Rendering through the library: output consistency, the rgba8 fast path, caches and "only what the scene
// requires".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/image/color.h"
#include "renderer/image/image_io.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_validate.h"
#include "tests/render/test_support.h"

namespace glint {
namespace {

int level(double linear) {
  return static_cast<int>(std::lround(srgb_encode(linear) * 255.0));
}

Scene small_crates(int width = 200, int height = 150) {
  Scene scene =
      builtin_crates_scene({"image.width=" + std::to_string(width), "image.height=" + std::to_string(height)});
  validate_scene(scene);
  return scene;
}

TEST(Frame, PngEqualsSrgbEncodingOfExrWithinOneLevel) {
  const Scene scene = small_crates();
  const Image image = shared_renderer().render(scene, RenderSettings{});
  const TempFolder folder;
  EncodeOptions encode;  // half EXR, 8-bit sRGB PNG: the defaults
  write_image(image, folder.path() / "a.png", ImageFormat::png, encode);
  write_image(image, folder.path() / "a.exr", ImageFormat::exr, encode);
  const Image png = read_image(folder.path() / "a.png");
  const Image exr = read_image(folder.path() / "a.exr");
  ASSERT_EQ(png.width, exr.width);
  ASSERT_EQ(png.height, exr.height);
  int worst = 0;
  long lit = 0;
  for (std::size_t i = 0; i < png.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    worst = std::max(worst, std::abs(level(png.rgba[i]) - level(exr.rgba[i])));
    lit += level(png.rgba[i]) > 0;
  }
  EXPECT_LE(worst, 1);
  EXPECT_GT(lit, static_cast<long>(png.rgba.size() / 20)) << "the crates should cover part of the image";
}

TEST(Frame, Rgba8FastPathStaysWithinTwoLevelsOfTheFloatPath) {
  // llvmpipe's sRGB render-target encoding is a polynomial, 1 level off for ~7 % of values
  // (docs/dev/numerics.md, "Colour curves"); the float path is encoded on the CPU with the exact curve.
  const Scene scene = small_crates();
  RenderSettings exact;
  RenderSettings fast;
  fast.frame.precision = Precision::rgba8;
  const Image reference = shared_renderer().render(scene, exact);
  const Image quick = shared_renderer().render(scene, fast);
  int worst = 0;
  long off = 0, total = 0;
  for (std::size_t i = 0; i < reference.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const int difference = std::abs(level(reference.rgba[i]) - level(quick.rgba[i]));
    worst = std::max(worst, difference);
    off += difference > 0;
    ++total;
  }
  std::printf("rgba8 vs rgba32f: max %d levels, %.2f%% of channel values differ\n", worst,
              100.0 * static_cast<double>(off) / static_cast<double>(total));
  EXPECT_LE(worst, 2);
  EXPECT_LT(off, total / 5);
}

TEST(Frame, SecondFrameReusesProgramsMeshesAndTextures) {
  Renderer renderer(BackendKind::automatic, 0);
  const Scene scene = small_crates(64, 48);
  FrameStats first, second;
  const Image a = renderer.render(scene, RenderSettings{}, &first);
  const Image b = renderer.render(scene, RenderSettings{}, &second);
  EXPECT_EQ(first.programs_compiled, 1);
  EXPECT_EQ(first.meshes_uploaded, 1);  // five crates, one cube mesh
  EXPECT_EQ(first.textures_uploaded, 1);
  EXPECT_EQ(second.programs_compiled, 0);
  EXPECT_EQ(second.meshes_uploaded, 0);
  EXPECT_EQ(second.textures_uploaded, 0);
  EXPECT_EQ(a.rgba, b.rgba) << "the same frame twice must give the same pixels";
}

TEST(Frame, OnlyUsedTexturesAreDecoded) {
  // A material that no instance uses names a texture file that does not exist: it must never be read.
  const Scene scene = [] {
    Scene s = small_crates(32, 24);
    Texture missing;
    missing.name = "unused";
    missing.source_path = "/textures/unused";
    missing.file = "/nonexistent/glint/texture.png";
    s.textures.push_back(missing);
    Material material;
    material.name = "unused";
    material.source_path = "/materials/unused";
    material.texture = s.textures.size() - 1;
    s.materials.push_back(material);
    return s;
  }();
  FrameStats stats;
  EXPECT_NO_THROW(shared_renderer().render(scene, RenderSettings{}, &stats));
  EXPECT_EQ(stats.variants.size(), 1u);
}

TEST(Frame, NoMsaaMeansOneSample) {
  RenderSettings settings;
  settings.frame.msaa = 1;
  FrameStats stats;
  shared_renderer().render(small_crates(32, 24), settings, &stats);
  EXPECT_EQ(stats.samples, 1);
  settings.frame.msaa = 4;
  shared_renderer().render(small_crates(32, 24), settings, &stats);
  EXPECT_GE(stats.samples, 2);
}

// MSAA in bands (docs/dev/architecture.md, "MSAA in bands"): the same frame drawn and resolved in bands of rows
// equals it drawn whole, up to the rare edge sample that the shifted viewport's float rounding moves; and the
// default band size splits an 800x600 4x RGBA32F frame (38 MB of samples) into bands, smaller ones than the 6 MiB
// bound for the crates' 60 triangles.
TEST(Frame, MsaaInBandsMatchesTheWholeFrame) {
  RenderSettings settings;
  settings.frame.msaa = 4;
  settings.frame.multisample_only_where_drawn = false;  // bands of whole rows
  const Scene scene = small_crates(160, 120);
  FrameStats whole_stats, banded_stats;
  settings.frame.multisample_band_bytes = std::size_t{1} << 40;
  const Image whole = shared_renderer().render(scene, settings, &whole_stats);
  settings.frame.multisample_band_bytes = std::size_t{160} * 4 * 20 * 7;  // 7 rows a band: 18, the last of 1 row
  const Image banded = shared_renderer().render(scene, settings, &banded_stats);
  ASSERT_GE(whole_stats.samples, 2);
  ASSERT_GT(banded_stats.bands, whole_stats.bands) << "the small band budget must split the frame";
  EXPECT_TRUE(banded_stats.anything_drawn);
  int differing = 0;
  double largest = 0;
  for (std::size_t i = 0; i < whole.rgba.size(); ++i) {
    const double difference = std::abs(srgb_encode(whole.rgba[i]) - srgb_encode(banded.rgba[i])) * 255.0;
    largest = std::max(largest, difference);
    if (difference > 1.0) ++differing;
  }
  EXPECT_LE(differing, 40) << "of " << whole.rgba.size() << " channel values; largest " << largest;

  RenderSettings full_size;
  full_size.frame.multisample_only_where_drawn = false;
  FrameStats default_stats;
  shared_renderer().render(small_crates(800, 600), full_size, &default_stats);
  EXPECT_GT(default_stats.bands, 7);  // 6 MiB bands would be 7
}

// MSAA only where the geometry is (docs/dev/architecture.md): the bands cover only the pixels the meshes' boxes reach,
// and the frame equals the one drawn over every pixel, up to the rare edge sample the shifted viewport moves, in
// every precision and with a transparent background; every pixel outside is exactly the background. A camera
// inside the geometry (a box corner behind the eye) gets the whole frame, and a view of nothing gets no band.
TEST(Frame, MsaaOnlyWhereTheGeometryIsMatchesTheWholeFrame) {
  const auto compare = [](const Scene& scene, RenderSettings settings, const std::string& what) {
    settings.frame.msaa = 4;
    FrameStats whole_stats, narrow_stats;
    settings.frame.multisample_only_where_drawn = false;
    const Image whole = shared_renderer().render(scene, settings, &whole_stats);
    settings.frame.multisample_only_where_drawn = true;
    const Image narrow = shared_renderer().render(scene, settings, &narrow_stats);
    EXPECT_EQ(whole_stats.anything_drawn, narrow_stats.anything_drawn) << what;
    // The viewport shifted left as well as down moves the rasterisation's float rounding: a few edge samples and
    // texture lookups by a hair (81 dB PSNR between the two crates frames here).
    int differing = 0;
    double largest = 0;
    for (std::size_t i = 0; i < whole.rgba.size(); ++i) {
      const double difference = std::abs(srgb_encode(whole.rgba[i]) - srgb_encode(narrow.rgba[i])) * 255.0;
      largest = std::max(largest, difference);
      if (difference > 1.5) ++differing;
    }
    EXPECT_LE(differing, static_cast<int>(whole.rgba.size() / 1000)) << what << ": of " << whole.rgba.size();
    EXPECT_LE(largest, 8.0) << what;
    return std::pair{whole_stats.bands, narrow_stats.bands};
  };
  const Scene crates = small_crates(200, 150);
  for (const Precision precision : {Precision::rgba32f, Precision::rgba16f, Precision::rgba8}) {
    RenderSettings settings;
    settings.frame.precision = precision;
    const auto [whole_bands, narrow_bands] =
        compare(crates, settings, "precision " + std::to_string(static_cast<int>(precision)));
    EXPECT_GE(whole_bands, 1);
    EXPECT_GE(narrow_bands, 1);
  }
  RenderSettings transparent;
  transparent.frame.transparent = true;
  compare(crates, transparent, "transparent");

  // The background outside the area is exact: the crates' corners (no crate reaches them) hold the clear colour.
  RenderSettings settings;
  settings.frame.msaa = 4;
  settings.frame.background = glm::dvec4(0.25, 0.5, 0.75, 1.0);
  const Image narrow = shared_renderer().render(crates, settings);
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{199, 0}, std::pair{0, 149}, std::pair{199, 149}}) {
    EXPECT_EQ(narrow.pixel(x, y)[0], 0.25f) << x << "," << y;
    EXPECT_EQ(narrow.pixel(x, y)[1], 0.5f) << x << "," << y;
    EXPECT_EQ(narrow.pixel(x, y)[2], 0.75f) << x << "," << y;
  }

  RenderSettings inside;  // the camera in the middle of a crate: a box corner behind the eye
  inside.camera.look_from = glm::dvec3(0.0, 0.0, 0.0);
  inside.camera.look_at = glm::dvec3(0.0, 0.0, -1.0);
  const auto [inside_whole, inside_narrow] = compare(crates, inside, "camera inside");
  EXPECT_EQ(inside_narrow, inside_whole) << "the whole frame, in as many bands";

  RenderSettings away;  // looking away from every crate
  away.camera.look_from = glm::dvec3(0.0, 0.0, 40.0);
  away.camera.look_at = glm::dvec3(0.0, 0.0, 80.0);
  const auto [away_whole, away_narrow] = compare(crates, away, "looking away");
  EXPECT_GE(away_whole, 1);
  EXPECT_EQ(away_narrow, 0);
}

// A frame given back (Renderer::recycle) is drawn over as it is, not zeroed: every pixel of the next frame must be
// written, whatever the area, band count, precision or MSAA. The frame given back is poisoned with NaN first, so a
// render that reuses it equals, value for value, the same frame drawn into a fresh buffer only if it wrote every
// value (NaN equals nothing).
TEST(Frame, RecycledFramesAreDrawnOverWhole) {
  const Scene crates = small_crates(200, 150);
  const auto settings_for = [](glm::dvec3 from, glm::dvec3 at, int msaa, Precision precision, bool transparent) {
    RenderSettings settings;
    settings.camera.look_from = from;
    settings.camera.look_at = at;
    settings.frame.msaa = msaa;
    settings.frame.precision = precision;
    settings.frame.transparent = transparent;
    return settings;
  };
  const glm::dvec3 front(-4.0, 0.0, 17.0), ahead(0.0, 0.0, 0.0);
  const std::vector<std::pair<std::string, RenderSettings>> frames = {
      {"the crates", settings_for(front, ahead, 4, Precision::rgba32f, false)},
      {"looking away (no band)", settings_for({0.0, 0.0, 40.0}, {0.0, 0.0, 80.0}, 4, Precision::rgba32f, false)},
      {"close up (another area)", settings_for({1.0, 0.5, 4.0}, ahead, 4, Precision::rgba32f, false)},
      {"no MSAA", settings_for(front, ahead, 1, Precision::rgba32f, false)},
      {"rgba8, transparent", settings_for(front, ahead, 4, Precision::rgba8, true)},
      {"the camera inside a crate", settings_for({0.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, 4, Precision::rgba16f, false)},
  };
  Renderer& renderer = shared_renderer();
  Image previous = renderer.render(crates, frames.back().second);
  for (const auto& [what, settings] : frames) {
    const Image fresh = renderer.render(crates, settings);  // nothing given back: a new, zeroed buffer
    std::fill(previous.rgba.begin(), previous.rgba.end(), std::numeric_limits<float>::quiet_NaN());
    renderer.recycle(std::move(previous));
    Image drawn_over = renderer.render(crates, settings);
    EXPECT_TRUE(drawn_over.rgba == fresh.rgba) << what;
    previous = std::move(drawn_over);
  }
  // A frame of another size is not used: the render allocates its own.
  renderer.recycle(std::move(previous));
  const Image other = renderer.render(small_crates(64, 48), frames.front().second);
  EXPECT_EQ(other.rgba.size(), std::size_t{64} * 48 * 4);
}

// Encoding while drawing (docs/dev/architecture.md): the renderer says, band by band from the top, how many rows are
// final, and those rows are already what the returned frame holds; the frame is the same as without being told,
// in the same buffer; and a supersampled frame, final only once filtered down, says nothing.
TEST(Frame, RowsAreFinalFromTheTopBandByBand) {
  RenderSettings settings;
  settings.frame.msaa = 4;
  settings.frame.multisample_only_where_drawn = false;                    // bands of whole rows
  settings.frame.multisample_band_bytes = std::size_t{160} * 4 * 20 * 7;  // 7 rows a band: 18, the last of 1 row
  const Scene scene = small_crates(160, 120);
  const PreparedScene prepared = prepare_scene(scene);
  std::vector<int> counts;
  std::vector<std::vector<float>> seen;  // the final rows as they were when told
  FrameStats stats;
  const Image told = shared_renderer().render(prepared, settings, &stats, [&](const Image& frame, int final_rows) {
    counts.push_back(final_rows);
    seen.emplace_back(frame.rgba.begin(), frame.rgba.begin() + static_cast<std::ptrdiff_t>(final_rows) * 160 * 4);
  });
  // The outcome, not the banding: rows are told final in order, each time more of them, up to the whole frame, and
  // every row told final is the row of the frame returned.
  ASSERT_GE(stats.samples, 2);
  ASSERT_GT(counts.size(), 1u) << "the small band budget must split the frame";
  for (std::size_t i = 1; i < counts.size(); ++i) EXPECT_GT(counts[i], counts[i - 1]) << "call " << i;
  EXPECT_EQ(counts.back(), 120);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_TRUE(std::equal(seen[i].begin(), seen[i].end(), told.rgba.begin())) << "rows told final at call " << i;
  }
  const Image untold = shared_renderer().render(prepared, settings);
  EXPECT_EQ(untold.rgba, told.rgba);

  settings.frame.ssaa = 2;
  int supersampled_calls = 0;
  shared_renderer().render(prepare_scene(small_crates(40, 30)), settings, nullptr,
                           [&](const Image&, int) { ++supersampled_calls; });
  EXPECT_EQ(supersampled_calls, 0);
}

// --ssaa K renders K times larger and box-filters down: the same as rendering the larger frame and averaging its
// K x K blocks, and closer to a densely supersampled reference than one sample per pixel (edges and textures both).
TEST(Frame, SupersamplingIsTheBoxFilteredLargerFrame) {
  RenderSettings settings;
  settings.frame.msaa = 1;
  FrameStats stats;
  settings.frame.ssaa = 2;
  const Image supersampled = shared_renderer().render(small_crates(80, 60), settings, &stats);
  EXPECT_EQ(stats.width, 80);
  EXPECT_EQ(stats.ssaa, 2);
  settings.frame.ssaa = 1;
  const Image large = shared_renderer().render(small_crates(160, 120), settings);
  ASSERT_EQ(supersampled.width, 80);
  ASSERT_EQ(supersampled.height, 60);
  double largest = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) {
      for (int c = 0; c < 4; ++c) {
        const double mean = (static_cast<double>(large.pixel(2 * x, 2 * y)[c]) + large.pixel(2 * x + 1, 2 * y)[c] +
                             large.pixel(2 * x, 2 * y + 1)[c] + large.pixel(2 * x + 1, 2 * y + 1)[c]) /
                            4.0;
        largest = std::max(largest, std::abs(mean - supersampled.pixel(x, y)[c]));
      }
    }
  }
  EXPECT_LE(largest, 1e-6);
}

TEST(Frame, SupersamplingLowersTheErrorAgainstADenseReference) {
  RenderSettings settings;
  settings.frame.msaa = 1;
  settings.frame.ssaa = 8;
  const Scene scene = small_crates(80, 60);
  const Image reference = shared_renderer().render(scene, settings);
  const auto squared_error = [&reference](const Image& image) {
    double sum = 0;
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
      const double difference = srgb_encode(image.rgba[i]) - srgb_encode(reference.rgba[i]);
      sum += difference * difference;
    }
    return sum;
  };
  settings.frame.ssaa = 1;
  const double one = squared_error(shared_renderer().render(scene, settings));
  settings.frame.ssaa = 2;
  const double two = squared_error(shared_renderer().render(scene, settings));
  EXPECT_LT(two, 0.7 * one) << "ssaa 1: " << one << ", ssaa 2: " << two;
}

// FrameStats::anything_drawn is GL_ANY_SAMPLES_PASSED over the draws: true when the crates are in view, false
// when the camera looks away from all of them (glint render warns then).
TEST(Frame, ReportsWhetherAnythingWasDrawn) {
  RenderSettings settings;
  FrameStats stats;
  shared_renderer().render(small_crates(32, 24), settings, &stats);
  EXPECT_TRUE(stats.anything_drawn);
  settings.camera.look_at = small_crates(32, 24).camera.position + glm::dvec3(0, 0, 1);  // behind the camera
  const Image image = shared_renderer().render(small_crates(32, 24), settings, &stats);
  EXPECT_FALSE(stats.anything_drawn);
  const float* first = image.pixel(0, 0);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    ASSERT_TRUE(std::equal(first, first + 4, image.rgba.data() + i)) << "an empty view shows only the background";
}

TEST(Frame, TransparentBackgroundHasZeroAlpha) {
  RenderSettings settings;
  settings.frame.transparent = true;
  const Image image = shared_renderer().render(small_crates(64, 48), settings);
  EXPECT_EQ(image.pixel(0, 0)[3], 0.0f);  // a corner shows the background
}

TEST(Frame, SizeBeyondTheGlLimitIsABackendError) {
  RenderSettings settings;
  settings.frame.width = shared_renderer().gl_info().max_renderbuffer_size + 1;
  settings.frame.height = 1;
  try {
    shared_renderer().render(small_crates(), settings);
    FAIL() << "expected BackendError";
  } catch (const Error& failure) {
    EXPECT_EQ(failure.code(), ExitCode::no_backend);
    EXPECT_NE(std::string(failure.what()).find(std::to_string(shared_renderer().gl_info().max_renderbuffer_size)),
              std::string::npos);
  }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(Frame, UnlitEmissiveQuadIsExactlyItsColour) {
  // scenes/emissive_quad.json: no lights, a black material with emissive (0.5, 0.25, 0.125) covering the view.
  Scene scene = load_json_scene(std::filesystem::path(GLINT_SOURCE_DIR) / "scenes/emissive_quad.json");
  validate_scene(scene);
  RenderSettings settings;
  settings.frame.msaa = 1;
  const Image image = shared_renderer().render(scene, settings);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      ASSERT_EQ(p[0], 0.5f) << x << "," << y;
      ASSERT_EQ(p[1], 0.25f) << x << "," << y;
      ASSERT_EQ(p[2], 0.125f) << x << "," << y;
      ASSERT_EQ(p[3], 1.0f) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace glint
