// Shading at its numerical edges (cases 1-3, 8, 9, 13 of the stability suite;
// docs/dev/numerics.md, "Testing at the edges"): extreme shininess and attenuation, lights at infinity and on the
// surface, degenerate vertex normals, back faces, denormal intensities. Each is checked against spec_radiance (the
// Phong model of docs/dev/shading.md, "The Phong model", in double) at pixel centres or against another render that
// must match.
#include <cstdio>

#include "renderer/scene/builtin_meshes.h"
#include "tests/stability/stability_support.h"

namespace glint::stability {
namespace {

// The analytic plane of tests/render/analytic_test.cpp: the square z = 0 of half size 3 facing a
// perspective camera on +z, with one point light in front.
struct PlaneCase {
  double half_size = 3.0;
  glm::dvec3 camera{0.0, 0.0, 5.0};
  double fov_y_deg = 50.0;
  Light light;
  Material material;
  int size = 64;
};

PlaneCase default_plane_case() {
  PlaneCase c;
  c.light.position = {0.7, 0.4, 1.5};
  c.light.intensities = {1.0, 0.9, 0.8};
  c.light.attenuation = 0.1;
  c.light.ambient_coefficient = 0.05;
  c.material.color = {0.8, 0.6, 0.4};
  c.material.specular_color = {0.5, 0.5, 0.5};
  c.material.shininess = 16.0;
  return c;
}

Scene plane_scene(const PlaneCase& c, const std::string& name) {
  Scene scene;
  scene.file = name;
  scene.image.width = scene.image.height = c.size;
  scene.camera.position = c.camera;
  scene.camera.fov_y_deg = c.fov_y_deg;
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 20.0;
  scene.lights.push_back(c.light);
  scene.lights.back().source_path = "/lights/0";
  add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, c.material, "plane"),
               scaling(c.half_size, c.half_size, 1.0));
  return scene;
}

// The double evaluation at each pixel centre that sees the plane away from its edge; nothing elsewhere.
std::vector<std::optional<glm::dvec3>> plane_expectation(const Scene& scene, double half_size) {
  std::vector<std::optional<glm::dvec3>> expected;
  const int w = scene.image.width, h = scene.image.height;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Ray ray = pixel_ray(scene.camera, w, h, x, y);
      const auto p = hit_plane(ray, {0, 0, 0}, {0, 0, 1});
      if (!p || std::abs(p->x) > 0.99 * half_size || std::abs(p->y) > 0.99 * half_size) {
        expected.emplace_back();
        continue;
      }
      expected.emplace_back(
          spec_radiance(scene, scene.materials[0], *p, {0, 0, 1}, to_camera_at(scene.camera, ray, *p)));
    }
  }
  return expected;
}

struct Worst {
  double relative = 0.0;
  int compared = 0;
};

// Per channel |rendered - expected| <= relative_bound * expected + absolute_floor.
Worst expect_matches(const Image& image, const std::vector<std::optional<glm::dvec3>>& expected, double relative_bound,
                     double absolute_floor, const std::string& what) {
  Worst worst;
  int failures = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto& e =
          expected[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)];
      if (!e) continue;
      ++worst.compared;
      for (int c = 0; c < 3; ++c) {
        const double error = std::abs(image.pixel(x, y)[c] - (*e)[c]);
        if ((*e)[c] > 0) worst.relative = std::max(worst.relative, error / (*e)[c]);
        if (error > relative_bound * (*e)[c] + absolute_floor && ++failures <= 5) {
          ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") channel " << c << ": expected " << (*e)[c]
                        << ", rendered " << image.pixel(x, y)[c];
        }
      }
    }
  }
  EXPECT_EQ(failures, 0) << what;
  return worst;
}

// The bound against spec_radiance for s <= 16, per channel and relative to the expected value: the analytic test's
// budget (float view-space position ~1e-6 relative, the lobe's error ~ s x 3e-7, exp/log within a few ulp), 5e-5, which
// is ~40x below one 8-bit level at the darkest value here.
constexpr double low_shininess_bound = 5e-5;

// Case 1, s = 0 and 1: x^0 = 1 wherever the surface is lit (the specular colour is added at full strength
// over the whole lit plane), and the s = 1 lobe, both against the double evaluation at every pixel.
TEST(Stability, ShininessZeroAndOneMatchTheDoubleEvaluation) {
  for (double shininess : {0.0, 1.0}) {
    PlaneCase c = default_plane_case();
    c.material.shininess = shininess;
    const Scene scene = plane_scene(c, fmt::format("shininess-{}", shininess));
    const Image image = through_float_exr(render_checked(scene));
    const Worst worst =
        expect_matches(image, plane_expectation(scene, c.half_size), low_shininess_bound, 0.0, scene.file);
    EXPECT_GT(worst.compared, c.size * c.size / 2);
    std::printf("shininess %g: worst relative error %.3g (bound %.3g)\n", shininess, worst.relative,
                low_shininess_bound);
  }
}

// The half-maximum width, in pixels, of a row of values: the distance between the two crossings of half the
// row's maximum, each placed by linear interpolation between the pixel centres around it.
double half_maximum_width(const std::vector<double>& row) {
  const auto peak = std::max_element(row.begin(), row.end());
  const double half = *peak / 2.0;
  const auto crossing = [&](int from, int step) {
    for (int i = from, next = from + step; next >= 0 && next < static_cast<int>(row.size()); i = next, next += step) {
      const double a = row[static_cast<std::size_t>(i)], b = row[static_cast<std::size_t>(next)];
      if (a >= half && b < half) return i + step * (a - half) / (a - b);
    }
    return std::nan("");
  };
  const int centre = static_cast<int>(peak - row.begin());
  return crossing(centre, 1) - crossing(centre, -1);
}

// Case 1, s = 10^4 and 10^6: the highlight alone (black diffuse colour, no ambient, k = 0), framed so that
// its half-maximum width covers ~16 pixels. With the light beside the camera at height h above the plane,
// R.V ~ cos(2x/h) at lateral offset x, so the lobe exp(-2 s x^2 / h^2) has full width 2 h sqrt(ln 2 / (2 s)).
TEST(Stability, HighShininessPeakAndHalfMaximumWidthMatchTheDoubleEvaluation) {
  for (double shininess : {1e4, 1e6}) {
    PlaneCase c;
    c.size = 96;
    const double h = c.camera.z;
    const double width = 2.0 * h * std::sqrt(std::log(2.0) / (2.0 * shininess));
    // The view spans 6 half-maximum widths: 16 pixels across the lobe.
    c.fov_y_deg = 2.0 * std::atan(3.0 * width / h) * 180.0 / 3.14159265358979323846;
    c.half_size = 3.0 * width * 1.5;
    // Beside the camera by a fraction of the lobe, so that its peak falls between pixel centres.
    c.light.position = {0.37 * width, 0.21 * width, h};
    c.light.attenuation = 0.0;
    c.light.ambient_coefficient = 0.0;
    c.material.color = glm::dvec3(0.0);
    c.material.specular_color = {1.0, 0.75, 0.5};
    c.material.shininess = shininess;
    const Scene scene = plane_scene(c, fmt::format("shininess-{}", shininess));
    const Image image = through_float_exr(render_checked(scene));
    const auto expected = plane_expectation(scene, c.half_size);

    // The error budget. The lobe is exp(-s (1 - R.V)) and the shader takes 1 - R.V = |R - V|^2 / 2, so an
    // error dt in the angle t = |R - V| moves the exponent by s t dt: the relative error of the lobe is
    // s t dt, not s x ulp(1) as for pow(R.V, s) (docs/dev/numerics.md, "Shader functions": llvmpipe's pow has absolute
    // error ~5e-8 n, which at n = 10^6 would be 0.05). dt comes from the float view-space position (|p| ~ 5,
    // interpolated across the triangle: ~1 ulp of 5 = 4.8e-7, i.e. ~1e-7 rad seen from 5 away) and from normalising V
    // and L (~6e-8 rad each); dt = 5e-7 is their sum with a margin of ~2. At the half maximum t = sqrt(2 ln 2 / s): a
    // relative error of 5.9e-4 at s = 10^6, 1e-4 at 10^4 (measured: below 1e-5 everywhere). Far down the tail (t larger
    // still) the absolute floor, 1e-5 of the specular colour, takes over.
    const double dt = 5e-7;
    int failures = 0;
    double worst_relative = 0.0;
    std::vector<double> rendered_row, expected_row;
    const glm::dvec3 peak_point = 0.5 * glm::dvec3(c.light.position.x, c.light.position.y, 0.0);
    int peak_row = -1;
    {
      double nearest = 1e300;
      for (int y = 0; y < c.size; ++y) {
        const Ray ray = pixel_ray(scene.camera, c.size, c.size, c.size / 2, y);
        const double d = std::abs(hit_plane(ray, {0, 0, 0}, {0, 0, 1})->y - peak_point.y);
        if (d < nearest) nearest = d, peak_row = y;
      }
    }
    double peak_expected = 0.0, peak_rendered = 0.0, peak_bound = 0.0;
    for (int y = 0; y < c.size; ++y) {
      for (int x = 0; x < c.size; ++x) {
        const auto& e =
            expected[static_cast<std::size_t>(y) * static_cast<std::size_t>(c.size) + static_cast<std::size_t>(x)];
        ASSERT_TRUE(e) << "the plane must fill the view";
        const double lobe = (*e).x / c.material.specular_color.x;
        const double t = std::sqrt(std::max(0.0, -2.0 * std::log(std::max(lobe, 1e-300)) / shininess));
        const double relative = shininess * t * dt + low_shininess_bound;
        for (int ch = 0; ch < 3; ++ch) {
          const double error = std::abs(image.pixel(x, y)[ch] - (*e)[ch]);
          const double bound = relative * (*e)[ch] + 1e-5 * c.material.specular_color[ch];
          if ((*e)[ch] > 1e-3) worst_relative = std::max(worst_relative, error / (*e)[ch]);
          if (error > bound && ++failures <= 5) {
            ADD_FAILURE() << scene.file << ": pixel (" << x << ", " << y << ") channel " << ch << ": expected "
                          << (*e)[ch] << ", rendered " << image.pixel(x, y)[ch] << ", bound " << bound;
          }
        }
        if ((*e).x > peak_expected) peak_expected = (*e).x, peak_bound = relative;
        peak_rendered = std::max(peak_rendered, static_cast<double>(image.pixel(x, y)[0]));
        if (y == peak_row) {
          rendered_row.push_back(image.pixel(x, y)[0]);
          expected_row.push_back((*e).x);
        }
      }
    }
    EXPECT_EQ(failures, 0);
    EXPECT_NEAR(peak_rendered, peak_expected, peak_bound * peak_expected) << "the highlight's peak";
    EXPECT_GT(peak_expected, 0.9 * c.material.specular_color.x) << "the frame should hold the lobe's top";
    // Width: each crossing moves by (value error) / (slope); at half maximum the slope of exp(-a x^2) is
    // ln 2 / x_half of the peak per pixel-distance unit, so a relative value error r moves it by
    // r x_half / (2 ln 2) pixels; both crossings, plus 0.01 pixel for the interpolation of a curved lobe
    // being done identically on both rows.
    const double expected_width = half_maximum_width(expected_row);
    const double rendered_width = half_maximum_width(rendered_row);
    const double half_relative = shininess * std::sqrt(2.0 * std::log(2.0) / shininess) * dt + low_shininess_bound;
    const double width_bound = 2.0 * half_relative * (expected_width / 2.0) / (2.0 * std::log(2.0)) + 0.01;
    EXPECT_GT(expected_width, 12.0) << "the lobe should cover many pixels";
    EXPECT_NEAR(rendered_width, expected_width, width_bound) << scene.file << ": half-maximum width in pixels";
    std::printf(
        "shininess %g: peak %.7g vs %.7g, half-maximum width %.5f vs %.5f px (bound %.3g), worst relative "
        "error %.3g\n",
        shininess, peak_rendered, peak_expected, rendered_width, expected_width, width_bound, worst_relative);
  }
}

// Case 2: k = 0, 1e-12 (1 + k d^2 rounds to 1 in float: the same as 0 within float) and 1e6 (the attenuated
// terms ~1e-6 of the unattenuated ones). Ambient is off, so the relative bound applies to the attenuated terms
// themselves, not to an ambient floor that would hide them.
TEST(Stability, AttenuationExtremesMatchTheDoubleEvaluation) {
  for (double k : {0.0, 1e-12, 1e6}) {
    PlaneCase c = default_plane_case();
    c.light.attenuation = k;
    c.light.ambient_coefficient = 0.0;
    const Scene scene = plane_scene(c, fmt::format("attenuation-{}", k));
    const Image image = through_float_exr(render_checked(scene));
    const Worst worst =
        expect_matches(image, plane_expectation(scene, c.half_size), low_shininess_bound, 0.0, scene.file);
    EXPECT_GT(worst.compared, c.size * c.size / 2);
    std::printf("attenuation %g: worst relative error %.3g (bound %.3g)\n", k, worst.relative, low_shininess_bound);
  }
}

// Case 2: a point light 1e20 away with k = 0 is a directional light. Its view-space position (~1e20) is a
// normal float and the shader pre-scales before normalising, so the directions agree to float precision.
TEST(Stability, APointLightAtDistance1e20MatchesADirectionalLight) {
  PlaneCase c = default_plane_case();
  const glm::dvec3 travelling = glm::normalize(glm::dvec3(-0.3, -0.2, -1.0));
  c.light.type = LightType::directional;
  c.light.direction = travelling;
  const Scene directional = plane_scene(c, "directional");
  c.light.type = LightType::point;
  c.light.attenuation = 0.0;
  c.light.position = -1e20 * travelling;
  const Scene point = plane_scene(c, "point-at-1e20");
  const Image expected = render_checked(directional);
  const Image image = through_float_exr(render_checked(point));
  const ImageDifference difference = compare_levels(expected, image, directional.image.background);
  EXPECT_LE(difference.max_levels, 1.0);
  EXPECT_EQ(difference.coverage_changes, 0);
  double worst = 0.0;
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    worst = std::max(
        worst, static_cast<double>(std::abs(image.rgba[i] - expected.rgba[i]) / std::max(1e-6f, expected.rgba[i])));
  }
  std::printf("point light at 1e20 vs directional: %.3g levels, worst relative %.3g\n", difference.max_levels, worst);
}

// Case 3. An orthographic view of the plane z = 0 (every pixel centre a known point; view-space z is exactly
// -5 at every vertex and constant across the plane), lit by a point light at height h above the centre of
// pixel (20, 40). The shader sees the light at the float nearest to -5 + h: for h below ulp(5)/2 = 2.4e-7 the
// light is on the surface, where the Phong model gives ambient only (N.L = 0; docs/dev/numerics.md, "Normalisation")
// and the direction to the light is zero at the light's own point. The double evaluation uses the true h; the GPU may
// differ by the rounding of the light's height (and of the interpolated depth), dz <= 2 ulp(5) ~ 9.5e-7, which changes
// N.L = h / d by at most dz / d. That bound is what "where meaningful" means: for h = 1e-4 it is a 1% match, for
// h = 1e-30 it says the surface shows (essentially) ambient only.
TEST(Stability, APointLightOnOrJustAboveTheSurfaceIsFiniteAndMatchesTheDoubleEvaluation) {
  constexpr int size = 64;
  const int light_x = 20, light_y = 40;
  const double pixel = 2.0 / size;
  const double dz = 2.0 * std::ldexp(1.0, -21);  // 2 ulp of 5 in float (5 is in [4, 8): ulp 2^-21)
  for (double h : {0.0, 1e-4, 1e-5, 1e-6, 1e-8, 1e-12, 1e-20, 1e-30}) {
    Scene scene = square_view(size);
    scene.file = fmt::format("light-at-height-{}", h);
    const Light light = add_point_light(
        scene, {test::pixel_centre_x(light_x, size), test::pixel_centre_y(light_y, size), h}, 0.25, 0.0625);
    Material material;
    material.color = {0.75, 0.5, 0.25};
    material.specular_color = glm::dvec3(0.5);
    material.shininess = 8.0;
    add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "plane"));
    const Image image = through_float_exr(render_checked(scene));
    double worst = 0.0;
    int failures = 0;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const glm::dvec3 p{test::pixel_centre_x(x, size), test::pixel_centre_y(y, size), 0.0};
        const glm::dvec3 expected = spec_radiance(scene, material, p, {0, 0, 1}, {0, 0, 1});
        const glm::dvec3 ambient = light.ambient_coefficient * material.color;
        const double r = glm::length(glm::dvec2(p - light.position));
        for (int c = 0; c < 3; ++c) {
          const double rendered = image.pixel(x, y)[c];
          if (r < 0.5 * pixel) {
            // The light's own pixel: anything from ambient only to fully lit is a correct float answer.
            EXPECT_GE(rendered, ambient[c] * (1 - 1e-6)) << scene.file;
            EXPECT_LE(rendered, ambient[c] + material.color[c] + material.specular_color[c] + 1e-6) << scene.file;
            continue;
          }
          // N.L off by dz / r, the lobe (s = 8, V = +z) by at most s dz / r on top: both times C or S, att.
          const double bound = (material.color[c] + material.shininess * material.specular_color[c]) * dz / r +
                               low_shininess_bound * expected[c];
          const double error = std::abs(rendered - expected[c]);
          worst = std::max(worst, error);
          if (error > bound && ++failures <= 5) {
            ADD_FAILURE() << scene.file << ": pixel (" << x << ", " << y << ") channel " << c << ": expected "
                          << expected[c] << ", rendered " << rendered << ", bound " << bound;
          }
        }
      }
    }
    EXPECT_EQ(failures, 0) << scene.file;
    std::printf("light at height %g: worst absolute error %.3g\n", h, worst);
  }
}

// Case 8: a tilted plane whose vertex normals are all zero is shaded with its face normal: the same as with the
// true normal in every vertex, and as the double evaluation. The face normal comes from screen-space
// derivatives of the view-space position: differences of floats ~5 across one pixel (~0.07), so its
// direction is off by ~2 ulp(5) / 0.07 ~ 1.4e-5 rad; with s = 8 the lobe adds 8x that. 3e-4 relative is that
// with a margin of ~2, still 100x below a level.
TEST(Stability, ZeroVertexNormalsAreShadedWithTheFaceNormal) {
  PlaneCase c = default_plane_case();
  c.material.shininess = 8.0;
  Scene with_normals = plane_scene(c, "tilted-plane");
  const glm::dmat4 tilt = compose_transform({0, 0, 0}, {1, 0.5, 0}, 30.0, {c.half_size, c.half_size, 1});
  with_normals.instances[0].world = tilt;
  Scene zero_normals = with_normals;
  zero_normals.file = "tilted-plane-zero-normals";
  for (Vertex& vertex : zero_normals.meshes[0].vertices) vertex.normal = glm::vec3(0.0f);
  zero_normals.meshes[0].name = "zero-normals";

  const Image image = through_float_exr(render_checked(zero_normals));
  const Image reference = render_checked(with_normals);
  const glm::dvec3 normal = glm::normalize(glm::dvec3(tilt * glm::dvec4(0, 0, 1, 0)));
  std::vector<std::optional<glm::dvec3>> expected;
  for (int y = 0; y < c.size; ++y) {
    for (int x = 0; x < c.size; ++x) {
      const Ray ray = pixel_ray(zero_normals.camera, c.size, c.size, x, y);
      const auto p = hit_plane(ray, {0, 0, 0}, normal);
      const glm::dvec3 local = p ? glm::dvec3(glm::inverse(tilt) * glm::dvec4(*p, 1.0)) : glm::dvec3(9.0);
      if (!p || std::abs(local.x) > 0.97 || std::abs(local.y) > 0.97) {
        expected.emplace_back();
        continue;
      }
      expected.emplace_back(spec_radiance(zero_normals, c.material, *p, normal, glm::normalize(c.camera - *p)));
    }
  }
  const double bound = 3e-4;
  const Worst worst = expect_matches(image, expected, bound, 0.0, zero_normals.file);
  EXPECT_GT(worst.compared, c.size * c.size / 3);
  const ImageDifference difference = compare_levels(reference, image, with_normals.image.background);
  EXPECT_LE(difference.max_levels, 1.0);
  EXPECT_EQ(difference.coverage_changes, 0);
  std::printf("zero normals: worst relative error %.3g (bound %.3g), %.3g levels from the true normals\n",
              worst.relative, bound, difference.max_levels);
}

// Case 8: vertex normals that cancel. The plane facing the orthographic camera is 32 pixels wide, its left
// vertices carry n = (0.6, 0, 0.8) and its right ones -n, so the interpolated normal is (1 - 2t) n: n's
// shading left of the middle, -n's (no diffuse, ambient only) right of it, and exactly zero on the middle
// column: the plane is shifted by half a pixel so that column's centre lies on the plane's centre line,
// where t = 1/2 with power-of-two steps (exact in float). There the face normal (+z, towards the camera)
// must take over: three distinct, finite answers.
TEST(Stability, CancellingVertexNormalsAreFiniteAndFallBackToTheFaceNormal) {
  constexpr int size = 64;
  Scene scene = square_view(size);
  add_directional_light(scene, glm::normalize(glm::dvec3(-0.48, -0.36, -0.8)), 0.125);
  Material material;
  material.color = {0.75, 0.5, 0.25};
  Mesh mesh = make_plane();
  const glm::vec3 n{0.6f, 0.0f, 0.8f};
  for (Vertex& vertex : mesh.vertices) vertex.normal = vertex.position.x < 0 ? n : -n;
  add_instance(
      scene, add_mesh(scene, mesh, "cancelling"), add_material(scene, material, "plane"),
      translation(1.0 / size, 0, 0) * scaling(0.5, 0.5, 0.5));  // uniform: the normal matrix stays the identity
  const Image image = render_checked(scene);
  const int middle = size / 2;
  ASSERT_DOUBLE_EQ(test::pixel_centre_x(middle, size), 1.0 / size);
  const glm::dvec3 unit_n = glm::normalize(glm::dvec3(n));
  const glm::dvec3 left = spec_radiance(scene, material, {}, unit_n, {0, 0, 1});
  const glm::dvec3 right = spec_radiance(scene, material, {}, -unit_n, {0, 0, 1});
  const glm::dvec3 face = spec_radiance(scene, material, {}, {0, 0, 1}, {0, 0, 1});
  const int y = size / 2;
  for (int x = middle - 12; x <= middle + 12; ++x) {
    const glm::dvec3 expected = x < middle ? left : x > middle ? right : face;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(image.pixel(x, y)[c], expected[c], 1e-6 + low_shininess_bound * expected[c])
          << "column " << x << " channel " << c << (x == middle ? " (zero normal: the face normal's shading)" : "");
    }
  }
}

// Case 9. A plane turned away from the camera (rotated 180 degrees about y: its normal points to -z, the light
// and camera are on +z). glTF's doubleSided with flipped back-face normals lights it as its front would be:
// the same as the plane facing the camera, and as the double evaluation with normal +z. JSON's policy
// (double-sided, normal as given) shows the ambient term only, N.L < 0. Single-sided (glTF without
// doubleSided) culls it: background everywhere.
TEST(Stability, BackFacesFollowTheMaterialsSidedness) {
  PlaneCase c = default_plane_case();
  const Scene front = plane_scene(c, "front");
  const Image front_image = render_checked(front);
  const glm::dmat4 turned = compose_transform({0, 0, 0}, {0, 1, 0}, 180.0, {c.half_size, c.half_size, 1});

  Scene flipped = front;
  flipped.file = "back-face-flipped";
  flipped.instances[0].world = turned;
  flipped.materials[0].flip_back_face_normals = true;
  const Image flipped_image = through_float_exr(render_checked(flipped));
  const Worst worst =
      expect_matches(flipped_image, plane_expectation(front, c.half_size), low_shininess_bound, 0.0, flipped.file);
  EXPECT_GT(worst.compared, c.size * c.size / 2);
  const ImageDifference difference = compare_levels(front_image, flipped_image, front.image.background);
  EXPECT_LE(difference.max_levels, 1.0);
  EXPECT_EQ(difference.coverage_changes, 0);

  Scene as_given = flipped;
  as_given.file = "back-face-as-given";
  as_given.materials[0].flip_back_face_normals = false;
  const Image as_given_image = render_checked(as_given);
  const glm::dvec3 ambient = c.light.ambient_coefficient * c.material.color * c.light.intensities;
  int not_ambient = 0, covered = 0;
  for (int y = 0; y < c.size; ++y) {
    for (int x = 0; x < c.size; ++x) {
      const float* p = as_given_image.pixel(x, y);
      if (is_background(p, as_given.image.background)) continue;
      ++covered;
      for (int ch = 0; ch < 3; ++ch) {
        if (std::abs(p[ch] - ambient[ch]) > 1e-6 * ambient[ch]) ++not_ambient;
      }
    }
  }
  EXPECT_EQ(covered, c.size * c.size) << "the plane fills the view";
  EXPECT_EQ(not_ambient, 0) << "a back face lit with its own normal, away from the light, shows ambient only";

  Scene single_sided = flipped;
  single_sided.file = "back-face-single-sided";
  single_sided.materials[0].double_sided = false;
  const Image culled = render_checked(single_sided);
  int drawn = 0;
  for (int y = 0; y < c.size; ++y) {
    for (int x = 0; x < c.size; ++x) drawn += is_background(culled.pixel(x, y), single_sided.image.background) ? 0 : 1;
  }
  EXPECT_EQ(drawn, 0) << "a single-sided back face is culled";
  std::printf("back face, flipped normals: worst relative error %.3g, %.3g levels from the front face\n",
              worst.relative, difference.max_levels);
}

// Case 13: intensities that are denormal as floats (1e-40 < FLT_MIN ~1.2e-38) must render exactly as zero
// intensity: bit-identical frames. Drivers differ (llvmpipe flushes denormals in the fragment shader, softpipe
// computes in C floats and keeps them), so glint must flush them on the CPU for the result not to depend on
// the rasteriser. Each light alone, so that nothing larger can absorb its contribution.
// needs the denormal flush (being added in main): passes on llvmpipe (its shaders flush), fails on softpipe,
// whose frame holds denormals (1.2e-40 where zero intensity gives 0).
TEST(Stability, DenormalIntensitiesRenderExactlyAsZero) {
  for (LightType type : {LightType::point, LightType::directional}) {
    for (double intensity : {1e-40, 1e-45}) {
      PlaneCase c = default_plane_case();
      c.light.type = type;
      c.light.direction = glm::normalize(glm::dvec3(-0.3, -0.2, -1.0));
      c.light.ambient_coefficient = 1.0;
      c.material.color = glm::dvec3(1.0);
      c.material.specular_color = glm::dvec3(1.0);
      c.light.intensities = glm::dvec3(intensity);
      const Scene denormal = plane_scene(c, fmt::format("denormal-{}", intensity));
      c.light.intensities = glm::dvec3(0.0);
      const Scene zero = plane_scene(c, "zero-intensity");
      const Image a = render_checked(denormal);
      const Image b = render_checked(zero);
      ASSERT_EQ(a.rgba.size(), b.rgba.size());
      EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
          << (type == LightType::point ? "point" : "directional") << " light of intensity " << intensity
          << ": the frame differs from zero intensity (first value " << a.rgba[0] << ")";
    }
  }
}

}  // namespace
}  // namespace glint::stability
