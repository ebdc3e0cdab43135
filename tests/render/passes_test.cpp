// The ground-truth passes (docs/passes.md), exact: depth, distance, position and normals against closed forms and
// against the reference engine, the ID passes against the reference engine at the very sample the GL took, under
// MSAA and supersampling, and every position re-projected onto its own pixel. The bounds are derived in
// docs/dev/numerics.md, "Passes".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "renderer/reference/reference_renderer.h"
#include "renderer/scene/camera.h"
#include "renderer/shading/camera_record.h"
#include "renderer/shading/view_space.h"
#include "tests/render/feature_scenes.h"

namespace glint::test {
namespace {

constexpr double float_epsilon = 0x1.0p-24;  // half a float ulp, relative: one rounding

// Pixel (x, y) of a row-major image `width` wide, top row first.
std::size_t pixel_index(int x, int y, int width) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
}

const PassLayer& layer_of(const FramePasses& passes, PassKind pass) {
  const PassLayer* layer = passes.find(pass);
  EXPECT_NE(layer, nullptr) << to_string(pass);
  static const PassLayer none;
  return layer ? *layer : none;
}

// A perspective view of the plane through `centre` tilted by `tilt_deg` about x, `scale` times as large and as far
// as at scale 1 (camera 5 units away), filling the frame.
struct TiltedPlane {
  double scale = 1.0;
  glm::dvec3 centre{0.0};
  double tilt_deg = 40.0;
  double near_plane = 0.5, far_plane = 100.0;  // at scale 1
  int width = 96, height = 72;
  double fov_y_deg = 50.0;

  glm::dvec3 eye() const { return centre + glm::dvec3(0.0, 0.0, 5.0 * scale); }
  glm::dmat4 world() const { return compose_transform(centre, {1, 0, 0}, tilt_deg, glm::dvec3(40.0 * scale)); }
  glm::dvec3 normal() const { return glm::normalize(glm::dvec3(world() * glm::dvec4(0, 0, 1, 0))); }

  Scene scene() const {
    Scene scene;
    scene.file = "tilted-plane";
    scene.image.width = width;
    scene.image.height = height;
    scene.camera.position = eye();
    scene.camera.fov_y_deg = fov_y_deg;
    scene.camera.near_plane = near_plane * scale;
    scene.camera.far_plane = far_plane * scale;
    Material material;
    material.color = {0.8, 0.6, 0.4};
    scene.lights.push_back(ambient_only_light());
    add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "flat"), world());
    return scene;
  }

  // The ray through pixel centre (x, y) (rows top first) meets the plane at eye + t d, with d.z = -1: t is the depth.
  struct Hit {
    glm::dvec3 position;
    double depth, distance;
  };
  Hit hit(int x, int y) const {
    const double tan_half = std::tan(glm::radians(fov_y_deg) / 2.0);
    const double aspect = static_cast<double>(width) / height;
    const glm::dvec3 d{(2.0 * (x + 0.5) / width - 1.0) * tan_half * aspect, (1.0 - 2.0 * (y + 0.5) / height) * tan_half,
                       -1.0};
    const double t = glm::dot(centre - eye(), normal()) / glm::dot(d, normal());
    return {eye() + t * d, t, t * std::sqrt(glm::dot(d, d))};
  }
};

// An empty square image seen through a perspective camera on +z, lit so that every surface shows its colour.
Scene perspective_view(const std::string& name, int size, double distance, double fov_y_deg) {
  Scene scene;
  scene.file = name;
  scene.image.width = scene.image.height = size;
  scene.camera.position = {0.0, 0.0, distance};
  scene.camera.fov_y_deg = fov_y_deg;
  scene.lights.push_back(ambient_only_light());
  return scene;
}

RenderSettings pass_settings(std::vector<PassKind> passes) {
  RenderSettings settings = exact_settings();
  settings.frame.passes = std::move(passes);
  return settings;
}

FramePasses gl_passes(const Scene& scene, const RenderSettings& settings, FrameStats* stats = nullptr) {
  Renderer& renderer = shared_renderer();
  renderer.render(scene, settings, stats);
  return renderer.take_passes();
}

RenderSettings reference_settings(RenderSettings settings, const FrameStats& gl) {
  settings.frame.engine = Engine::reference;
  settings.frame.reference_samples = 1;
  settings.frame.pass_sample_offset = glm::dvec2(gl.pass_sample_x, gl.pass_sample_y);
  return settings;
}

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

glm::dvec3 vector_at(const PassLayer& layer, std::size_t pixel) {
  return {layer.values[pixel * 3], layer.values[pixel * 3 + 1], layer.values[pixel * 3 + 2]};
}

// The plane's depth, distance, position and normals at every pixel centre, from both engines, against the ray's
// closed form: the GL within a bound of float interpolation (docs/dev/numerics.md, "Passes"), the reference engine
// within the one rounding to float.
void expect_exact_plane(const TiltedPlane& plane) {
  const Scene scene = plane.scene();
  const RenderSettings settings = pass_settings(
      {PassKind::depth, PassKind::distance, PassKind::position, PassKind::normal, PassKind::geometric_normal});
  FrameStats stats;
  const FramePasses gl = gl_passes(scene, settings, &stats);
  const ReferenceImage reference = render_reference_exact(scene, reference_settings(settings, stats));
  // The GL interpolates the view-space position in float from corners up to `reach` from the eye: its error is a few
  // roundings of the largest of them, relative to the depth at hand.
  const double reach = 40.0 * std::sqrt(2.0) + 5.0;
  double worst_gl = 0.0, worst_reference = 0.0, worst_normal = 0.0, worst_face = 0.0;
  for (int y = 0; y < plane.height; ++y) {
    for (int x = 0; x < plane.width; ++x) {
      const std::size_t pixel = pixel_index(x, y, plane.width);
      const TiltedPlane::Hit expected = plane.hit(x, y);
      const double gl_bound = 4.0 * float_epsilon * reach * plane.scale / expected.depth;
      for (const auto& [pass, value] :
           {std::pair{PassKind::depth, expected.depth}, std::pair{PassKind::distance, expected.distance}}) {
        const double gl_error = std::abs(layer_of(gl, pass).values[pixel] - value) / value;
        const double reference_error = std::abs(layer_of(reference.passes, pass).values[pixel] - value) / value;
        worst_gl = std::max(worst_gl, gl_error / gl_bound);
        worst_reference = std::max(worst_reference, reference_error);
        ASSERT_LE(gl_error, gl_bound) << to_string(pass) << " at (" << x << ", " << y << ")";
        ASSERT_LE(reference_error, 1.001 * float_epsilon) << to_string(pass) << " at (" << x << ", " << y << ")";
      }
      // The position is offset back to the world in double: its error is the view-space one, plus one rounding of
      // the world coordinate.
      const glm::dvec3 position = vector_at(layer_of(gl, PassKind::position), pixel);
      const glm::dvec3 exact_position = vector_at(layer_of(reference.passes, PassKind::position), pixel);
      for (int c = 0; c < 3; ++c) {
        const double magnitude = std::abs(expected.position[c]);
        ASSERT_LE(std::abs(exact_position[c] - expected.position[c]), 1.001 * float_epsilon * magnitude + 1e-300)
            << "reference position at (" << x << ", " << y << ")";
        ASSERT_LE(std::abs(position[c] - expected.position[c]),
                  gl_bound * expected.depth + 2.0 * float_epsilon * magnitude)
            << "GL position at (" << x << ", " << y << ") component " << c;
      }
      const glm::dvec3 normal = vector_at(layer_of(gl, PassKind::normal), pixel);
      const glm::dvec3 face = vector_at(layer_of(gl, PassKind::geometric_normal), pixel);
      worst_normal = std::max(worst_normal, angle_between(normal, plane.normal()));
      worst_face = std::max(worst_face, angle_between(face, plane.normal()));
      ASSERT_LE(angle_between(normal, plane.normal()), 1e-6) << "normal at (" << x << ", " << y << ")";
      ASSERT_LE(angle_between(vector_at(layer_of(reference.passes, PassKind::normal), pixel), plane.normal()), 1e-7);
      // The face normal comes from the position's differences between neighbouring pixels, which cancel: about 100
      // roundings of the position (docs/dev/numerics.md, "Passes").
      ASSERT_LE(angle_between(face, plane.normal()), 1e-4) << "geometric normal at (" << x << ", " << y << ")";
      ASSERT_LE(angle_between(vector_at(layer_of(reference.passes, PassKind::geometric_normal), pixel), plane.normal()),
                1e-7);
    }
  }
  ::testing::Test::RecordProperty("worst_gl_depth_over_bound", std::to_string(worst_gl));
  ::testing::Test::RecordProperty("worst_gl_normal_rad", std::to_string(worst_normal));
  ::testing::Test::RecordProperty("worst_gl_face_normal_rad", std::to_string(worst_face));
}

TEST(Passes, TiltedPlaneIsExact) {
  expect_exact_plane(TiltedPlane{});
}

TEST(Passes, TiltedPlaneIsExactAtTheStabilitySuitesExtremes) {
  TiltedPlane tiny;
  tiny.scale = 1e-6;
  expect_exact_plane(tiny);
  TiltedPlane large;
  large.scale = 1e4;
  expect_exact_plane(large);
  TiltedPlane far_from_origin;
  far_from_origin.centre = {1e6, -1e6, 1e6};
  expect_exact_plane(far_from_origin);
  TiltedPlane deep;  // near/far 10^7
  deep.near_plane = 1e-3;
  deep.far_plane = 1e4;
  expect_exact_plane(deep);
}

TEST(Passes, BackgroundHasNoSurface) {
  TiltedPlane plane;
  plane.tilt_deg = 0.0;
  Scene scene = plane.scene();
  scene.instances[0].world = compose_transform({0, 0, 0}, {0, 0, 1}, 0, glm::dvec3(0.5));  // a small square
  RenderSettings settings = pass_settings({PassKind::depth, PassKind::instance_id, PassKind::coverage});
  const FramePasses passes = gl_passes(scene, settings);
  EXPECT_TRUE(std::isinf(layer_of(passes, PassKind::depth).values[0]));
  EXPECT_EQ(layer_of(passes, PassKind::instance_id).ids[0], 0u);
  EXPECT_EQ(layer_of(passes, PassKind::coverage).values[0], 0.0f);
  const std::size_t centre = pixel_index(plane.width / 2, plane.height / 2, plane.width);
  EXPECT_NEAR(layer_of(passes, PassKind::depth).values[centre], 5.0, 1e-5);
  EXPECT_EQ(layer_of(passes, PassKind::instance_id).ids[centre], 1u);
  settings.frame.depth_background = -1.0;
  EXPECT_EQ(gl_passes(scene, settings).layers[0].values[0], -1.0f) << "--depth-background";
}

// The built-in sphere: both engines trace the same triangles, so they agree to float interpolation; against the
// round sphere they differ by the tessellation, at most its sagitta along the ray.
TEST(Passes, SphereDepthAndNormalsAgreeWithTheReferenceAndTheRoundSphere) {
  const int size = 64, segments = 64;
  Scene scene = perspective_view("sphere", size, 4.0, 35.0);
  add_instance(scene, add_mesh(scene, make_sphere(segments), "sphere"), add_material(scene, Material{}, "white"));
  const RenderSettings settings = pass_settings({PassKind::depth, PassKind::normal});
  FrameStats stats;
  const FramePasses gl = gl_passes(scene, settings, &stats);
  const ReferenceImage reference = render_reference_exact(scene, reference_settings(settings, stats));
  const std::vector<bool> edges = edge_pixels(reference, 1, 90.0);
  const double tan_half = std::tan(glm::radians(35.0) / 2.0);
  // A facet spans 2 pi / segments in longitude and in latitude (segments / 2 rings over pi): its centre lies inside
  // the sphere by at most 1 - cos^2(pi / segments).
  const double sagitta = 1.0 - std::pow(std::cos(std::numbers::pi / segments), 2);
  int compared = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t pixel = pixel_index(x, y, size);
      if (edges[pixel] || reference.surfaces[pixel].instance == ReferenceSurface::none) continue;
      const glm::dvec3 d{(2.0 * (x + 0.5) / size - 1.0) * tan_half, (1.0 - 2.0 * (y + 0.5) / size) * tan_half, -1.0};
      const glm::dvec3 eye = scene.camera.position;
      // |eye + t d| = 1, the nearer root.
      const double b = glm::dot(eye, d), c = glm::dot(eye, eye) - 1.0, a = glm::dot(d, d);
      const double discriminant = b * b - a * c;
      if (discriminant <= 0.0) continue;
      const double t = (-b - std::sqrt(discriminant)) / a;
      const glm::dvec3 round_normal = glm::normalize(eye + t * d);
      const double facing = -glm::dot(round_normal, glm::normalize(d));
      if (facing < 0.5) continue;  // grazing: the facets' offset along the ray grows as 1 / facing
      ++compared;
      const double gl_depth = layer_of(gl, PassKind::depth).values[pixel];
      const double exact_depth = layer_of(reference.passes, PassKind::depth).values[pixel];
      ASSERT_LE(std::abs(gl_depth - exact_depth) / exact_depth, 1e-6) << "(" << x << ", " << y << ")";
      ASSERT_LE(std::abs(exact_depth - t), sagitta / facing) << "(" << x << ", " << y << ")";
      const glm::dvec3 gl_normal = vector_at(layer_of(gl, PassKind::normal), pixel);
      const glm::dvec3 exact_normal = vector_at(layer_of(reference.passes, PassKind::normal), pixel);
      ASSERT_LE(angle_between(gl_normal, exact_normal), 1e-5) << "(" << x << ", " << y << ")";
      // Interpolated vertex normals turn at most a facet's angle from the round sphere's.
      ASSERT_LE(angle_between(exact_normal, round_normal), 2.0 * std::numbers::pi / segments);
    }
  }
  EXPECT_GT(compared, size * size / 4);
}

// A constant normal texture on a plane facing the camera: the normal pass is the texel's normal in the plane's frame
// (T = +x, B = +y or -y by the texture's UV origin), in both engines.
TEST(Passes, NormalPassFollowsTheNormalTexture) {
  const int size = 32;
  Scene scene = square_view(size);
  scene.lights.push_back(ambient_only_light());
  const glm::dvec3 m = glm::normalize(glm::dvec3(0.3, 0.2, 0.9));
  const glm::vec4 texel(
      glm::vec3(srgb_decode(0.5 + 0.5 * m.x), srgb_decode(0.5 + 0.5 * m.y), srgb_decode(0.5 + 0.5 * m.z)), 1.0f);
  Material material;
  material.normal_texture = TextureBinding{
      add_embedded_texture(scene, texel_image(2, 2, std::vector(4, texel)), nearest_sampler(Wrap::repeat)), 0,
      glm::dmat3(1.0)};
  scene.textures.back().srgb = false;
  add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "bumpy"), scaling(2, 2, 1));
  const RenderSettings settings = pass_settings({PassKind::normal, PassKind::geometric_normal});
  FrameStats stats;
  const FramePasses gl = gl_passes(scene, settings, &stats);
  const ReferenceImage reference = render_reference_exact(scene, reference_settings(settings, stats));
  const double bitangent = scene.textures.back().uv_origin_bottom_left ? 1.0 : -1.0;
  const glm::dvec3 expected = glm::normalize(glm::dvec3(m.x, bitangent * m.y, m.z));
  for (std::size_t pixel = 0; pixel < pixel_index(0, size, size); ++pixel) {
    const glm::dvec3 gl_normal = vector_at(layer_of(gl, PassKind::normal), pixel);
    const glm::dvec3 exact_normal = vector_at(layer_of(reference.passes, PassKind::normal), pixel);
    ASSERT_LE(angle_between(gl_normal, exact_normal), 1e-5) << pixel;
    // The texel holds 8-bit codes: up to half a code, 1/255 of the range, per component.
    ASSERT_LE(angle_between(exact_normal, expected), 0.01) << pixel;
    ASSERT_LE(angle_between(vector_at(layer_of(gl, PassKind::geometric_normal), pixel), glm::dvec3(0, 0, 1)), 1e-6);
  }
  // In view space the camera looks down -z as the world does here: the same vectors.
  RenderSettings view_space = settings;
  view_space.frame.normal_space = NormalSpace::view;
  const FramePasses in_view = gl_passes(scene, view_space);
  EXPECT_NEAR(layer_of(in_view, PassKind::normal).values[0], layer_of(gl, PassKind::normal).values[0], 1e-6);
}

// Overlapping cubes in every orientation: each pixel's IDs are those of the surface at the GL's pass sample, which the
// reference engine finds at the same point; no pixel holds a mixture (docs/passes.md, "Edges").
Scene overlapping_cubes(int instances, int size) {
  Scene scene = perspective_view("cubes", size, 9.0, 40.0);
  const std::size_t cube = add_mesh(scene, make_cube(), "cube");
  const std::size_t sphere = add_mesh(scene, make_sphere(12), "sphere");
  for (int m = 0; m < 3; ++m) {
    Material material;
    material.color = glm::dvec3(0.2 + 0.3 * m);
    add_material(scene, material, "m" + std::to_string(m));
  }
  for (int i = 0; i < instances; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / instances;
    const glm::dvec3 at{1.3 * std::cos(angle), 1.1 * std::sin(angle), -0.4 * i};
    add_instance(scene, i % 3 == 2 ? sphere : cube, static_cast<std::size_t>(i % 3),
                 compose_transform(at, glm::normalize(glm::dvec3(1.0, 0.3 * i, 0.7)), 23.0 * i, glm::dvec3(0.9)));
  }
  return scene;
}

void expect_ids_match_reference(int msaa, int ssaa) {
  const int size = 80, instances = 9;
  const Scene scene = overlapping_cubes(instances, size);
  RenderSettings settings = pass_settings({PassKind::instance_id, PassKind::material_id, PassKind::mesh_id});
  settings.frame.msaa = msaa;
  settings.frame.ssaa = ssaa;
  FrameStats stats;
  const FramePasses gl = gl_passes(scene, settings, &stats);
  const ReferenceImage reference = render_reference_exact(scene, reference_settings(settings, stats));
  std::set<std::uint32_t> seen;
  int mismatches = 0;
  for (std::size_t pixel = 0; pixel < pixel_index(0, size, size); ++pixel) {
    const std::uint32_t id = layer_of(gl, PassKind::instance_id).ids[pixel];
    seen.insert(id);
    ASSERT_LE(id, static_cast<std::uint32_t>(instances)) << "pixel " << pixel << " holds no instance's ID";
    if (id != 0) {
      const Instance& instance = scene.instances[id - 1];
      ASSERT_EQ(layer_of(gl, PassKind::material_id).ids[pixel], instance.material + 1) << pixel;
      ASSERT_EQ(layer_of(gl, PassKind::mesh_id).ids[pixel], instance.mesh + 1) << pixel;
    }
    if (id != layer_of(reference.passes, PassKind::instance_id).ids[pixel]) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0) << "pixels whose instance differs from the reference engine's at the same sample (msaa "
                           << msaa << ", ssaa " << ssaa << ", sample at " << stats.pass_sample_x << ", "
                           << stats.pass_sample_y << ")";
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(instances + 1)) << "every instance and the background are seen";
  // The comparison can tell the point: the reference a quarter of a sub-pixel away (about where the first MSAA sample
  // lies) finds another surface on some edges.
  RenderSettings elsewhere = reference_settings(settings, stats);
  elsewhere.frame.pass_sample_offset =
      glm::dvec2(stats.pass_sample_x - 0.125 / ssaa, stats.pass_sample_y - 0.375 / ssaa);
  const ReferenceImage shifted = render_reference_exact(scene, elsewhere);
  int shifted_mismatches = 0;
  for (std::size_t pixel = 0; pixel < pixel_index(0, size, size); ++pixel) {
    if (layer_of(gl, PassKind::instance_id).ids[pixel] != layer_of(shifted.passes, PassKind::instance_id).ids[pixel])
      ++shifted_mismatches;
  }
  EXPECT_GT(shifted_mismatches, 0) << "the reference elsewhere in the pixel agrees everywhere: the test cannot tell";
}

TEST(Passes, IdsMatchTheReferenceAtTheSameSampleUnderMsaa) {
  expect_ids_match_reference(4, 1);
}

TEST(Passes, IdsMatchTheReferenceAtTheSameSampleUnderSupersampling) {
  expect_ids_match_reference(1, 2);
  expect_ids_match_reference(4, 2);
}

// Every pixel's position, projected through the camera record's K and extrinsics (--camera-json), lands on that
// pixel's centre, in the OpenCV and the OpenGL convention alike.
glm::dmat4 matrix_of(const nlohmann::json& rows) {
  glm::dmat4 m(0.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = rows[r][c].get<double>();
  return m;
}

TEST(Passes, PositionsReprojectOntoTheirPixelCentresThroughTheCameraRecord) {
  const int size = 80;
  const Scene scene = overlapping_cubes(9, size);
  const RenderSettings settings = pass_settings({PassKind::position, PassKind::depth});
  const FramePasses passes = gl_passes(scene, settings);
  const nlohmann::json record = camera_record(scene, settings, passes);
  const nlohmann::json& k = record["intrinsics"]["K"];
  const double fx = k[0][0], fy = k[1][1], cx = k[0][2], cy = k[1][2];
  const glm::dmat4 opencv = matrix_of(record["extrinsics"]["opencv"]["world_to_camera"]);
  const glm::dmat4 opengl = matrix_of(record["extrinsics"]["opengl"]["world_to_camera"]);
  double worst = 0.0;
  int covered = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t pixel = pixel_index(x, y, size);
      if (std::isinf(layer_of(passes, PassKind::depth).values[pixel])) continue;
      ++covered;
      const glm::dvec4 world(vector_at(layer_of(passes, PassKind::position), pixel), 1.0);
      const glm::dvec3 c = glm::dvec3(opencv * world);  // looking down +z, y down
      const glm::dvec3 g = glm::dvec3(opengl * world);  // looking down -z, y up
      const double cv_error = std::hypot(fx * c.x / c.z + cx - x, fy * c.y / c.z + cy - y);
      const double gl_error = std::hypot(cx + fx * g.x / -g.z - x, cy - fy * g.y / -g.z - y);
      worst = std::max({worst, cv_error, gl_error});
      ASSERT_LE(cv_error, 1e-3) << "OpenCV, (" << x << ", " << y << ")";
      ASSERT_LE(gl_error, 1e-3) << "OpenGL, (" << x << ", " << y << ")";
    }
  }
  EXPECT_GT(covered, size * size / 4);
  ::testing::Test::RecordProperty("worst_reprojection_px", std::to_string(worst));
}

// The albedo is the unlit surface colour, composited and filtered as the colour is; the coverage the colour's alpha
// over a transparent background. A blended surface is in those two only: the depth is the opaque one's behind it.
TEST(Passes, AlbedoAndCoverageFilterAsTheColourDoes) {
  const int size = 32;
  Scene scene = square_view(size);
  scene.lights.push_back(ambient_only_light());
  Material opaque;
  opaque.color = {0.8, 0.6, 0.4};
  Material glass;
  glass.color = {0.1, 0.2, 0.9};
  glass.alpha = 0.25;
  glass.alpha_mode = AlphaMode::blend;
  const std::size_t plane = add_mesh(scene, make_plane(), "plane");
  add_instance(scene, plane, add_material(scene, opaque, "opaque"), scaling(0.53, 0.53, 1.0));
  add_instance(scene, plane, add_material(scene, glass, "glass"), translation(0.5, 0.0, 1.0) * scaling(0.5, 0.5, 1.0));
  RenderSettings settings = pass_settings({PassKind::albedo, PassKind::coverage, PassKind::depth});
  settings.frame.msaa = 4;
  settings.frame.transparent = true;
  Renderer& renderer = shared_renderer();
  const Image color = renderer.render(scene, settings);
  const FramePasses passes = renderer.take_passes();
  const PassLayer& coverage = layer_of(passes, PassKind::coverage);
  const PassLayer& albedo = layer_of(passes, PassKind::albedo);
  const PassLayer& depth = layer_of(passes, PassKind::depth);
  int partial = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t pixel = pixel_index(x, y, size);
      ASSERT_NEAR(coverage.values[pixel], color.pixel(x, y)[3], 1e-6) << "(" << x << ", " << y << ")";
      if (coverage.values[pixel] > 0.0f && coverage.values[pixel] < 1.0f) ++partial;
    }
  }
  EXPECT_GT(partial, 0) << "the squares' edges are partly covered";
  const auto at = [&](double wx, double wy) {
    const int x = static_cast<int>((wx + 1.0) / 2.0 * size), y = static_cast<int>((1.0 - wy) / 2.0 * size);
    return pixel_index(x, y, size);
  };
  const std::size_t opaque_only = at(-0.2, 0.2), both = at(0.2, 0.2), glass_only = at(0.8, 0.2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(albedo.values[opaque_only * 3 + c], opaque.color[c], 1e-6);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(albedo.values[both * 3 + c], 0.25 * glass.color[c] + 0.75 * opaque.color[c], 1e-6);
  EXPECT_NEAR(coverage.values[glass_only], 0.25, 1e-6);
  EXPECT_NEAR(coverage.values[both], 1.0, 1e-6);
  EXPECT_NEAR(depth.values[both], 5.0, 1e-5) << "the opaque square behind the glass";
  EXPECT_TRUE(std::isinf(depth.values[glass_only])) << "glass alone hides nothing";
}

TEST(Passes, NoPassesAskedForLeaveNone) {
  Renderer& renderer = shared_renderer();
  RenderSettings settings = exact_settings();
  FrameStats stats;
  renderer.render(overlapping_cubes(3, 16), settings, &stats);
  EXPECT_TRUE(renderer.take_passes().empty());
  for (const ShaderKey& key : stats.variants) {
    for (const std::string_view name : key.feature_names()) EXPECT_EQ(name.find("pass-"), std::string_view::npos);
  }
}

}  // namespace
}  // namespace glint::test
