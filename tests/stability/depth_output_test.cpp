// Depth precision, output encodings and image sizes (cases 10-12, 14, 15 of the stability suite;
// docs/dev/numerics.md, "Testing at the edges").
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/scene/builtin_meshes.h"
#include "tests/stability/stability_support.h"

namespace glint::stability {
namespace {

// Two colours that an ambient-only light reproduces exactly on surfaces facing the camera (a = L = 1, the
// light from behind): each pixel tells which surface won the depth test.
const glm::dvec3 near_colour{1.0, 0.0, 0.0}, far_colour{0.0, 1.0, 0.0};

// Planes facing a camera at the origin that looks down -z, each filling the view at its distance.
Scene planes_at(const std::vector<double>& distances, const std::vector<glm::dvec3>& colours, double near_plane,
                double far_plane, int n) {
  Scene scene;
  scene.file = "depth";
  scene.image.width = scene.image.height = n;
  scene.camera.position = glm::dvec3(0.0);
  scene.camera.fov_y_deg = 40.0;
  scene.camera.near_plane = near_plane;
  scene.camera.far_plane = far_plane;
  scene.lights.push_back(test::ambient_only_light());
  scene.lights.back().source_path = "/lights/0";
  const std::size_t plane = add_mesh(scene, make_plane(), "plane");
  for (std::size_t i = 0; i < distances.size(); ++i) {
    Material material;
    material.color = colours[i];
    const double half = distances[i] * std::tan(glm::radians(20.0)) * 1.5;
    add_instance(scene, plane, add_material(scene, material, fmt::format("colour{}", i)),
                 translation(0, 0, -distances[i]) * scaling(half, half, 1.0));
  }
  return scene;
}

int pixels_of(const Image& image, const glm::dvec3& colour) {
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      count += p[0] == static_cast<float>(colour.x) && p[1] == static_cast<float>(colour.y) &&
                       p[2] == static_cast<float>(colour.z)
                   ? 1
                   : 0;
    }
  }
  return count;
}

// Case 10: two surfaces a relative gap g apart at distances 0.1 ... 5e4 with near = 0.01, drawn in both
// orders: the nearer must cover every pixel.
// Reversed-Z (D32F, glClipControl zero-to-one, GL_GREATER) keeps float's relative precision at every distance
// (depth ~ near / D), so g = 1e-6 (~16 float ulps of the view-space depth) must separate them everywhere.
// Without clip control glint falls back to standard depth, where the window depth is ~1 - near / D: two
// depths differ by near g / D against a spacing of 2^-24 near 1 (D32F and D24 alike), so they separate only
// for g >= m 2^-24 D / near. docs/dev/numerics.md, "Depth", measured 3% at D = 1000, i.e. m ~ 5 (the interpolation
// error of depth across a triangle); the weaker expectation uses m = 10 (6e-6 at D = 0.1, 6% at 1000, 3 at 5e4).
TEST(Stability, SurfacesARelativeGapApartDoNotZFight) {
  const GlInfo& info = shared_renderer().gl_info();
  const double near_plane = 0.01;
  const double far_plane = 1e6;
  constexpr int n = 48;
  for (double distance : {0.1, 1.0, 10.0, 100.0, 1000.0, 1e4, 5e4}) {
    const double gap = info.clip_control ? 1e-6 : std::max(1e-6, 10.0 * std::ldexp(1.0, -24) * distance / near_plane);
    for (bool near_first : {true, false}) {
      const std::vector<double> distances = near_first ? std::vector<double>{distance, distance * (1 + gap)}
                                                       : std::vector<double>{distance * (1 + gap), distance};
      const std::vector<glm::dvec3> colours = near_first ? std::vector<glm::dvec3>{near_colour, far_colour}
                                                         : std::vector<glm::dvec3>{far_colour, near_colour};
      const Image image = render_checked(planes_at(distances, colours, near_plane, far_plane, n));
      EXPECT_EQ(pixels_of(image, near_colour), n * n)
          << "distance " << distance << ", gap " << gap << (near_first ? ", nearer drawn first" : ", nearer drawn last")
          << (info.clip_control ? " (reversed-Z)" : " (standard depth)");
    }
  }
  std::printf("z-fighting: %s depth, gaps from %s\n", info.clip_control ? "reversed-Z" : "standard",
              info.clip_control ? "1e-6 at every distance" : "max(1e-6, 10 2^-24 D / near)");
}

// Case 11: a surface at 0.99 of the far plane is drawn in full; at 1.01 of it, not at all (so the check
// would see clipping at the wrong place), for perspective and orthographic cameras.
TEST(Stability, GeometryAt99PercentOfTheFarPlaneIsFullyDrawn) {
  constexpr int n = 48;
  for (double far_plane : {100.0, 1e5}) {
    for (Projection projection : {Projection::perspective, Projection::orthographic}) {
      for (double fraction : {0.99, 1.01}) {
        Scene scene = planes_at({fraction * far_plane}, {near_colour}, 0.01, far_plane, n);
        scene.camera.projection = projection;
        scene.camera.ortho_height = 1.0;
        const Image image = render_checked(scene);
        EXPECT_EQ(pixels_of(image, near_colour), fraction < 1 ? n * n : 0)
            << "far " << far_plane << ", surface at " << fraction << " of it, "
            << (projection == Projection::perspective ? "perspective" : "orthographic");
      }
    }
  }
}

// Case 12: HDR values through each format. A plane under a point light of intensity I (k = 1, 0.5 above the
// centre) has values from ~0.1 I to 0.8 I: for I = 1e5 they straddle half's largest value, 65504.
TEST(Stability, HdrIntensitiesThroughPngAndHalfAndFloatExr) {
  constexpr int n = 32;
  for (double intensity : {1e3, 1e5}) {
    Scene scene = square_view(n);
    scene.file = fmt::format("hdr-{}", intensity);
    Light light;
    light.position = {0.0, 0.0, 0.5};
    light.attenuation = 1.0;
    light.intensities = glm::dvec3(intensity);
    light.source_path = "/lights/0";
    scene.lights.push_back(light);
    Material material;
    material.color = {1.0, 0.75, 0.5};
    add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "plane"));
    const Image image = render_checked(scene);
    const Image exact = through_float_exr(image);  // bit for bit: checked inside

    const TempFolder folder;
    EncodeOptions half_options;
    half_options.exr_type = ExrType::half;
    write_image(image, folder.path() / "half.exr", ImageFormat::exr, half_options);
    const Image half = read_image(folder.path() / "half.exr");
    write_image(image, folder.path() / "frame.png", ImageFormat::png, EncodeOptions{});
    const Image png = read_image(folder.path() / "frame.png");
    ASSERT_EQ(non_finite_pixels(half), 0) << "half EXR must never hold Inf";
    int clamped = 0, failures = 0;
    double lowest = 1e300;
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
      if (i % 4 == 3) continue;
      const double v = image.rgba[i];
      lowest = std::min(lowest, v);
      // Half keeps 11 significant bits, rounded to nearest: relative error <= 2^-11. Above 65504 the value
      // is clamped to it (OpenImageIO alone would round >= 65520 to Inf).
      clamped += v > 65504.0 ? 1 : 0;
      if (v > 65504.0 ? half.rgba[i] != 65504.0f : std::abs(half.rgba[i] - v) > v * std::ldexp(1.0, -11)) {
        if (++failures <= 5) ADD_FAILURE() << "half EXR value " << i << ": " << v << " -> " << half.rgba[i];
      }
      // 8-bit PNG: clamped to the top code (read back as exactly 1), never wrapped round to a dark code.
      if (png.rgba[i] != 1.0f && ++failures <= 5)
        ADD_FAILURE() << "PNG value " << i << ": " << v << " -> " << png.rgba[i];
    }
    EXPECT_EQ(failures, 0);
    EXPECT_GT(lowest, 1.0) << "every value should be HDR";
    if (intensity > 65504.0) {
      EXPECT_GT(clamped, 0) << "some values should exceed half's range";
      EXPECT_LT(clamped, n * n * 3) << "and some not";
    }
    EXPECT_EQ(exact.rgba, image.rgba);
    std::printf("HDR %g: lowest value %.6g, %d channel values clamped to 65504 in half EXR\n", intensity, lowest,
                clamped);
  }
}

// Case 12b: user input at the top of the float range never reaches "this is a bug" (docs/robustness.md, "Numerical
// robustness"). A background of 1e38 under 4x MSAA (the resolve sums four samples: 4e38 is beyond float), lights of
// intensity 3e38 (three of them sum beyond float in the shader), and exposure +64 EV on all of it: every value finite,
// saturated at the framebuffer's largest value (the float maximum / 16), through a float EXR.
TEST(Stability, ValuesAtTheTopOfTheFloatRangeSaturateInsteadOfOverflowing) {
  constexpr int n = 16;
  constexpr double largest_output = std::numeric_limits<float>::max() / 16.0;
  Scene scene = square_view(n);
  scene.file = "float-range";
  for (int i = 0; i < 3; ++i) {
    Light& light = add_point_light(scene, {0.0, 0.0, 0.5}, 0.0, 0.0);
    light.intensities = glm::dvec3(3e38);
    light.source_path = fmt::format("/lights/{}", i);
  }
  Material material;
  material.color = {1.0, 1.0, 1.0};
  // Half the view: the plane covers x < 0, the background the rest.
  add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "plane"),
               translation(-1.0, 0.0, 0.0));
  RenderSettings settings = exact_settings();
  settings.frame.msaa = 4;
  settings.frame.background = glm::dvec4(1e38, 0.0, 0.0, 1.0);
  const Image image = render_checked(scene, settings);  // no NaN or Inf: checked inside
  EXPECT_FLOAT_EQ(image.pixel(n - 1, n / 2)[0], static_cast<float>(largest_output)) << "the background saturates";
  EXPECT_FLOAT_EQ(image.pixel(0, n / 2)[1], static_cast<float>(largest_output)) << "the lit plane saturates";
  const Image exact = through_float_exr(image);
  // Exposure in double, saturated: +64 EV keeps every value finite and 0 at 0 (2^128 as a float scale was
  // Inf, and 0 x Inf NaN).
  const TempFolder folder;
  EncodeOptions exposed;
  exposed.exr_type = ExrType::float32;
  exposed.exposure = 64.0;
  write_image(image, folder.path() / "exposed.exr", ImageFormat::exr, exposed);
  const Image bright = read_image(folder.path() / "exposed.exr");
  EXPECT_EQ(non_finite_pixels(bright), 0);
  EXPECT_EQ(bright.pixel(n - 1, n / 2)[0], std::numeric_limits<float>::max());
  EXPECT_EQ(bright.pixel(n - 1, n / 2)[1], 0.0f);
  EXPECT_EQ(exact.rgba, image.rgba);
}

// Case 14: the smallest image, 1x1, whose single pixel centre is the view's centre.
TEST(Stability, AOneByOneImageMatchesTheDoubleEvaluation) {
  Scene scene;
  scene.file = "one-pixel";
  scene.image.width = scene.image.height = 1;
  scene.camera.position = {0.25, -0.125, 4.0};
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 20.0;
  add_point_light(scene, {0.7, 0.4, 1.5}, 0.1, 0.05);
  Material material;
  material.color = {0.8, 0.6, 0.4};
  material.specular_color = glm::dvec3(0.5);
  material.shininess = 16.0;
  add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "plane"), scaling(3, 3, 1));
  const Image image = through_float_exr(render_checked(scene));
  ASSERT_EQ(image.width, 1);
  const glm::dvec3 p{scene.camera.position.x, scene.camera.position.y, 0.0};
  const glm::dvec3 expected = spec_radiance(scene, material, p, {0, 0, 1}, {0, 0, 1});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.pixel(0, 0)[c], expected[c], 5e-5 * expected[c]);
}

// Case 14: at the GL size limit. One pixel beyond it must throw BackendError naming the limit; a strip of
// limit x 1 and 1 x limit (16384 x 1 x 16 bytes = 256 KiB here, where limit^2 would be 4 GiB of RGBA32F)
// must render, every pixel matching the double evaluation of an orthographic view of a lit plane.
TEST(Stability, TheGlSizeLimitIsEnforcedAndAStripAtTheLimitRenders) {
  const GlInfo& info = shared_renderer().gl_info();
  const int limit = std::min({info.max_renderbuffer_size, info.max_viewport_width, info.max_viewport_height});
  ASSERT_GT(limit, 0);
  for (bool wide : {true, false}) {
    Scene scene = square_view(1);
    scene.file = wide ? "strip-wide" : "strip-tall";
    scene.image.width = wide ? limit : 1;
    scene.image.height = wide ? 1 : limit;
    // The view is 2 units along the strip, 2 / limit across it.
    scene.camera.ortho_height = wide ? 2.0 / limit : 2.0;
    add_point_light(scene, {0.3, -0.2, 0.5}, 0.5, 0.0625);
    Material material;
    material.color = {0.75, 0.5, 0.25};
    add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "plane"),
                 scaling(1.5, 1.5, 1.0));
    const Image image = render_checked(scene);
    ASSERT_EQ(image.width, scene.image.width);
    ASSERT_EQ(image.height, scene.image.height);
    int failures = 0;
    for (int i = 0; i < limit; ++i) {
      const int x = wide ? i : 0, y = wide ? 0 : i;
      const Ray ray = pixel_ray(scene.camera, scene.image.width, scene.image.height, x, y);
      const glm::dvec3 p{ray.origin.x, ray.origin.y, 0.0};
      const glm::dvec3 expected = spec_radiance(scene, material, p, {0, 0, 1}, {0, 0, 1});
      for (int c = 0; c < 3; ++c) {
        if (std::abs(image.pixel(x, y)[c] - expected[c]) > 5e-5 * expected[c] && ++failures <= 5) {
          ADD_FAILURE() << scene.file << ": pixel " << i << " channel " << c << ": expected " << expected[c]
                        << ", rendered " << image.pixel(x, y)[c];
        }
      }
    }
    EXPECT_EQ(failures, 0);

    Scene too_big = scene;
    (wide ? too_big.image.width : too_big.image.height) = limit + 1;
    validate_scene(too_big);  // within the validator's 65536: the GL limit is the renderer's to enforce
    try {
      shared_renderer().render(too_big, exact_settings());
      ADD_FAILURE() << "an image of " << too_big.image.width << "x" << too_big.image.height << " should not render";
    } catch (const BackendError& error) {
      EXPECT_NE(std::string(error.what()).find(std::to_string(limit)), std::string::npos)
          << "the message should name the limit: " << error.what();
    }
  }
  std::printf("GL size limit %d: strips rendered, %d + 1 refused\n", limit, limit);
}

// Case 15: a slow ramp 0.200 -> 0.210 (linear) spans under 3 8-bit codes over 1024 pixels: without dither the
// codes stay flat for ~400 pixels (banding, docs/dev/numerics.md, "Dither"); the seeded dither must break it into runs
// under 64 along every row and channel, and be deterministic (the same bytes on every write). glint's first dither,
// rectangular (uniform in +-0.49 level), failed this (longest run 90; every one of the 8 rows had a run >= 64): for
// such a dither a ramp of slope 0.0027 level/pixel keeps its code over a run of L pixels centred on a code with
// probability ~exp(-L^2 0.0027 / 4), so runs of 64 are a coin flip per row (simulated: median longest run 66 per row
// and channel; 60 for +-0.5). A triangular dither (sum of two uniforms) gives median 17, max 40 in 2000 simulated
// rows; glint's is now triangular (renderer/image/quantize.cpp, dither_offset), and values within 1% of a level of a
// code keep that code, so files still round-trip.
int longest_flat_run(const Image& image) {
  int longest = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int c = 0; c < 3; ++c) {
      int run = 0, previous = -1;
      for (int x = 0; x < image.width; ++x) {
        const int code = test::srgb_level(image.pixel(x, y)[c]);
        run = code == previous ? run + 1 : 1;
        previous = code;
        longest = std::max(longest, run);
      }
    }
  }
  return longest;
}

std::vector<char> file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Stability, ADitheredRampHasNoLongFlatRunsAndIsDeterministic) {
  Image ramp(1024, 8);
  for (int y = 0; y < ramp.height; ++y) {
    for (int x = 0; x < ramp.width; ++x) {
      float* p = ramp.pixel(x, y);
      p[0] = p[1] = p[2] = static_cast<float>(0.2 + 0.01 * x / (ramp.width - 1));
      p[3] = 1.0f;
    }
  }
  const TempFolder folder;
  EncodeOptions dithered;
  dithered.dither = true;
  write_image(ramp, folder.path() / "a.png", ImageFormat::png, dithered);
  write_image(ramp, folder.path() / "b.png", ImageFormat::png, dithered);
  write_image(ramp, folder.path() / "plain.png", ImageFormat::png, EncodeOptions{});
  const int dithered_run = longest_flat_run(read_image(folder.path() / "a.png"));
  const int plain_run = longest_flat_run(read_image(folder.path() / "plain.png"));
  EXPECT_LT(dithered_run, 64);
  EXPECT_GT(plain_run, 300) << "without dither the ramp should band (else this test shows nothing)";
  EXPECT_EQ(file_bytes(folder.path() / "a.png"), file_bytes(folder.path() / "b.png"));
  std::printf("ramp: longest flat run %d with dither, %d without\n", dithered_run, plain_run);
}

}  // namespace
}  // namespace glint::stability
