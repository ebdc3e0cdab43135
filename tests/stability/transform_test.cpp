// Scale and position (cases 4-7 of the stability suite; docs/dev/numerics.md, "Testing at the edges"): the whole scene
// translated far from the origin or scaled down, extreme and degenerate instance scales, mirrored instances. Each
// render must match another one that is the same picture (<= 1 level, no coverage change) or the double evaluation of
// the Phong model (docs/dev/shading.md, "The Phong model").
#include <cstdio>

#include "renderer/loaders/json_scene.h"
#include "renderer/scene/builtin_meshes.h"
#include "tests/stability/stability_support.h"

namespace glint::stability {
namespace {

constexpr int size = 96;

// A sphere on a floor beside a tilted cube under a point light with attenuation and specular highlights,
// from a look-at camera: nothing in it is aligned with the axes or symmetric. Coordinates are dyadic
// fractions, so translating by integers is exact in double.
Scene composite_scene(Projection projection) {
  Scene scene;
  scene.file = "composite";
  scene.image.width = scene.image.height = size;
  scene.image.background = {0.125, 0.25, 0.5, 1.0};
  scene.camera.position = {2.5, 1.75, 6.0};
  scene.camera.look_at = glm::dvec3(0.25, -0.25, 0.0);
  scene.camera.projection = projection;
  scene.camera.fov_y_deg = 45.0;
  scene.camera.ortho_height = 5.0;
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 50.0;
  add_point_light(scene, {-2.0, 3.0, 3.0}, 0.0625, 0.0625).intensities = {1.5, 1.375, 1.25};
  Material shiny;
  shiny.color = {0.75, 0.375, 0.25};
  shiny.specular_color = glm::dvec3(0.5);
  shiny.shininess = 32.0;
  Material matte;
  matte.color = {0.5, 0.625, 0.375};
  const std::size_t sphere = add_mesh(scene, make_sphere(48), "sphere");
  const std::size_t cube = add_mesh(scene, make_cube(), "cube");
  const std::size_t plane = add_mesh(scene, make_plane(), "plane");
  const std::size_t shiny_index = add_material(scene, shiny, "shiny");
  const std::size_t matte_index = add_material(scene, matte, "matte");
  add_instance(scene, sphere, shiny_index, translation(0.5, 0.0, 0.25));
  add_instance(scene, cube, matte_index,
               compose_transform({-1.25, -0.375, -0.5}, {1, 2, 0.5}, 35.0, glm::dvec3(0.625)));
  add_instance(scene, plane, matte_index, compose_transform({0, -1, 0}, {1, 0, 0}, -90.0, glm::dvec3(4.0)));
  return scene;
}

Scene translated(Scene scene, const glm::dvec3& offset) {
  scene.file = fmt::format("translated-{}", offset.x);
  scene.camera.position += offset;
  if (scene.camera.look_at) *scene.camera.look_at += offset;
  for (Light& light : scene.lights) light.position += offset;
  for (Instance& instance : scene.instances)
    instance.world = translation(offset.x, offset.y, offset.z) * instance.world;
  return scene;
}

// Every length times s: positions, instance transforms (translation and scale), the camera's clip planes and
// ortho height, light positions; k / s^2 keeps k d^2, so the picture is the same.
Scene scaled(Scene scene, double s) {
  scene.file = fmt::format("scaled-{}", s);
  scene.camera.position *= s;
  if (scene.camera.look_at) *scene.camera.look_at *= s;
  scene.camera.near_plane *= s;
  scene.camera.far_plane *= s;
  scene.camera.ortho_height *= s;
  for (Light& light : scene.lights) {
    light.position *= s;
    light.attenuation /= s * s;
  }
  for (Instance& instance : scene.instances) instance.world = scaling(s, s, s) * instance.world;
  return scene;
}

void expect_same_picture(const Image& reference, const Image& image, const Scene& scene, const char* what) {
  const ImageDifference difference = compare_levels(reference, image, scene.image.background);
  EXPECT_LE(difference.max_levels, 1.0) << scene.file << ": worst at pixel (" << difference.worst_x << ", "
                                        << difference.worst_y << ")";
  EXPECT_EQ(difference.coverage_changes, 0) << scene.file;
  std::printf("%s %s: %.3g levels, %d coverage changes\n", what, scene.file.c_str(), difference.max_levels,
              difference.coverage_changes);
}

// Case 4: model-view is composed in double and lighting happens in view space, so moving everything 1e7 away
// from the origin changes nothing visible (docs/dev/numerics.md, "Scale and position": with float world coordinates it
// was 34-171 levels and 628 pixels of coverage at 1e6).
TEST(Stability, TheSceneTranslatedUpTo1e7MatchesTheUntranslatedRender) {
  for (Projection projection : {Projection::perspective, Projection::orthographic}) {
    const Scene scene = composite_scene(projection);
    const Image reference = through_float_exr(render_checked(scene));
    for (double distance : {1e3, 1e5, 1e6, 1e7}) {
      const Scene moved = translated(scene, distance * glm::dvec3(1.0, 0.5, -0.75));
      expect_same_picture(reference, render_checked(moved), moved, "translation");
    }
  }
}

// Case 5: the scene scaled by 1e-6 and 1e-20. At 1e-20 view-space lengths are ~1e-20 and d^2 ~1e-40 is a
// float denormal (flushed to zero by llvmpipe) while k / s^2 ~ 6e38 overflows float: the renderer has to
// rescale view space on the CPU (by a power of two near the camera's scale, attenuation compensated).
// needs the view-space rescale (the 1e-20 case; being added in main).
TEST(Stability, TheSceneScaledDownTo1em20MatchesScaleOne) {
  for (Projection projection : {Projection::perspective, Projection::orthographic}) {
    const Scene scene = composite_scene(projection);
    const Image reference = render_checked(scene);
    for (double s : {1e-6, 1e-20}) {
      const Scene small = scaled(scene, s);
      expect_same_picture(reference, render_checked(small), small, "scale");
    }
  }
}

// Case 6: uniform instance scales 1e-13 and 1e13 (with the camera and light scaled to match, so the picture
// is the same). The CPU's rescaled cofactor normal matrix is exact here, where transpose(inverse(M)) in the
// shader gives NaN (docs/dev/numerics.md, "Normal matrix").
TEST(Stability, UniformInstanceScalesOf1e13AndItsInverseShadeAsScaleOne) {
  for (Projection projection : {Projection::perspective, Projection::orthographic}) {
    Scene scene = composite_scene(projection);
    scene.instances.resize(1);  // the sphere alone, so that its own scale is what changes
    const Image reference = render_checked(scene);
    for (double s : {1e-13, 1e13}) {
      const Scene other = scaled(scene, s);
      expect_same_picture(reference, render_checked(other), other, "instance scale");
    }
  }
}

// Every pixel of a flattened sphere or cube (an orthographic view down -z of half-height `half_height`, the
// shape's outline of radius or half-width `extent_limit`) inside the outline is shaded exactly as a plane facing
// +z, and every pixel outside is background.
void expect_flat_projection(const Scene& scene, const Material& material, const Image& image, bool sphere,
                            double half_height, double extent_limit) {
  const int n = scene.image.width;
  const glm::dvec3 flat = spec_radiance(scene, material, {}, {0, 0, 1}, {0, 0, 1});
  const double pixel = 2.0 * half_height / n;
  int inside = 0, failures = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double px = half_height * (2.0 * (x + 0.5) / n - 1.0), py = half_height * (1.0 - 2.0 * (y + 0.5) / n);
      // The disc's outline is a 64-gon: inside radius cos(pi / 64) > 0.998.
      const double extent = sphere ? std::hypot(px, py) : std::max(std::abs(px), std::abs(py));
      const float* p = image.pixel(x, y);
      if (extent < 0.998 * extent_limit - pixel) {
        ++inside;
        for (int c = 0; c < 3; ++c) {
          if (std::abs(p[c] - flat[c]) > 1e-5 * flat[c] && ++failures <= 5) {
            ADD_FAILURE() << scene.file << ": pixel (" << x << ", " << y << ") channel " << c << ": expected "
                          << flat[c] << ", rendered " << p[c];
          }
        }
      } else if (extent > extent_limit + pixel) {
        EXPECT_TRUE(is_background(p, scene.image.background))
            << scene.file << ": pixel (" << x << ", " << y << ") lies outside the projection";
      }
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(inside, n * n / 5);
}

// Case 6: a flattening scale (1, 1, 0). The cofactor normal of the flattened sphere or cube is +z on the
// half facing the camera (the other half is back-facing once flattened and the material is single-sided), so
// each renders as its projection, a disc or a square, shaded exactly as a plane facing +z.
TEST(Stability, AFlatteningScaleRendersTheProjectionWithTheCofactorNormal) {
  constexpr int n = 64;
  for (const char* shape : {"sphere", "cube"}) {
    Scene scene = square_view(n);
    scene.file = fmt::format("flattened-{}", shape);
    scene.camera.ortho_height = 3.0;
    add_directional_light(scene, glm::normalize(glm::dvec3(-0.3, -0.4, -0.866)), 0.125);
    Material material;
    material.color = {0.75, 0.5, 0.25};
    material.specular_color = glm::dvec3(0.25);
    material.shininess = 8.0;
    material.double_sided = false;
    const bool sphere = std::string(shape) == "sphere";
    add_instance(scene, add_mesh(scene, sphere ? make_sphere(64) : make_cube(), shape),
                 add_material(scene, material, "flat"), scaling(1.0, 1.0, 0.0));
    expect_flat_projection(scene, material, render_checked(scene), sphere, 1.5, 1.0);
  }
}

// The same through a JSON scene, which glTF's meaning of a zero scale now holds for too (issue 15.5): the
// instance scale [0.4, 0.4, 0] of a double-sided sphere is a disc of radius 0.4, both of its flattened halves
// facing the camera with the cofactor normal +z.
TEST(Stability, AJsonInstanceWithAZeroScaleIsTheDiscItFlattensTo) {
  const std::string text = R"({
    "glint": 1,
    "image": {"width": 64, "height": 64, "background": [0, 0, 0, 1]},
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "projection": "orthographic", "height": 1,
               "near": 0.5, "far": 20},
    "materials": {"flat": {"color": [0.75, 0.5, 0.25], "specular_color": [0.25, 0.25, 0.25], "shininess": 8}},
    "meshes": {"sphere": {"builtin": "sphere", "segments": 64}},
    "lights": [{"type": "directional", "direction": [-0.3, -0.4, -0.866], "ambient_coefficient": 0.125}],
    "instances": [{"mesh": "sphere", "material": "flat", "scale": [0.4, 0.4, 0]}]
  })";
  const Scene scene = load_json_scene_text(text, "flattened.json", ".");
  ASSERT_EQ(scene.materials.size(), 1u);
  expect_flat_projection(scene, scene.materials[0], render_checked(scene), true, 0.5, 0.4);
}

// Case 6: the non-uniform scale (1e-6, 1, 1e6) on a plane turned 30 degrees about y. The surface ends up
// almost exactly in the y-z plane, 2e-6 thick and 1e6 wide, with the normal S^-1 R n ~ (1, 0, 1.7e-12):
// seen along -x by an orthographic camera it fills the view and must be shaded with that normal. (The
// naive M n would be ~+z: 0.48 instead of 0.8 for N.L here.)
TEST(Stability, ANonUniformScaleOf1e6ShadesWithTheInverseTransposeNormal) {
  constexpr int n = 48;
  Scene scene = square_view(n);
  scene.file = "non-uniform-1e-6-1-1e6";
  scene.camera.position = {5.0, 0.0, 0.0};
  scene.camera.look_at = glm::dvec3(0.0);
  scene.camera.ortho_height = 1.5;
  add_directional_light(scene, -glm::dvec3(0.8, 0.36, 0.48), 0.0625);
  Material material;
  material.color = {0.75, 0.5, 0.25};
  material.specular_color = glm::dvec3(0.5);
  material.shininess = 4.0;
  const glm::dmat4 world = scaling(1e-6, 1.0, 1e6) * compose_transform({0, 0, 0}, {0, 1, 0}, 30.0, glm::dvec3(1.0));
  add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "plane"), world);
  const Image image = through_float_exr(render_checked(scene));
  const glm::dvec3 normal = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(world))) * glm::dvec3(0, 0, 1));
  const glm::dvec3 expected = spec_radiance(scene, material, {}, normal, {1, 0, 0});
  double worst = 0.0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      for (int c = 0; c < 3; ++c) {
        const double error = std::abs(image.pixel(x, y)[c] - expected[c]) / expected[c];
        worst = std::max(worst, error);
      }
    }
  }
  // Shading is the same at every pixel: float rounding of the normal matrix (~6e-8) and of the unit vectors.
  EXPECT_LE(worst, 1e-5) << "expected " << expected.x << ", " << expected.y << ", " << expected.z << "; pixel (0,0) "
                         << image.pixel(0, 0)[0] << ", " << image.pixel(0, 0)[1] << ", " << image.pixel(0, 0)[2];
  std::printf("non-uniform scale: worst relative error %.3g\n", worst);
}

// Case 7: a mirrored instance (scale (-1, 1, 1)) is the mirror image of the unmirrored one. The camera looks
// down -z from the y-z plane, so mirroring the instances and the light in x mirrors the picture's columns.
// The materials are single-sided: a mirrored instance whose winding were not flipped would show its inside.
TEST(Stability, AMirroredInstanceIsTheMirrorImage) {
  Scene scene;
  scene.file = "mirror-original";
  scene.image.width = scene.image.height = size;
  scene.image.background = {0.125, 0.25, 0.5, 1.0};
  scene.camera.position = {0.0, 0.5, 6.0};
  scene.camera.fov_y_deg = 45.0;
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 50.0;
  add_point_light(scene, {-1.5, 2.0, 3.0}, 0.0625, 0.0625);
  Material shiny;
  shiny.color = {0.75, 0.375, 0.25};
  shiny.specular_color = glm::dvec3(0.5);
  shiny.shininess = 32.0;
  shiny.double_sided = false;
  Material matte = shiny;
  matte.color = {0.5, 0.625, 0.375};
  matte.specular_color = glm::dvec3(0.0);
  add_instance(scene, add_mesh(scene, make_cube(), "cube"), add_material(scene, shiny, "shiny"),
               compose_transform({-0.875, 0.25, 0.0}, {1, 2, 0.5}, 35.0, {0.75, 0.5, 0.625}));
  add_instance(scene, add_mesh(scene, make_sphere(48), "sphere"), add_material(scene, matte, "matte"),
               compose_transform({1.0, -0.375, -0.5}, {0, 0, 1}, 20.0, {0.75, 0.5, 0.5}));
  Scene mirrored = scene;
  mirrored.file = "mirror-mirrored";
  for (Instance& instance : mirrored.instances) instance.world = scaling(-1.0, 1.0, 1.0) * instance.world;
  mirrored.lights[0].position.x = -scene.lights[0].position.x;
  const Image original = render_checked(scene);
  const Image mirror = through_float_exr(render_checked(mirrored));
  const ImageDifference difference = compare_levels(original, mirror, scene.image.background, true);
  EXPECT_LE(difference.max_levels, 1.0) << "worst at (" << difference.worst_x << ", " << difference.worst_y << ")";
  // Pixel centres exactly on an edge follow the rasteriser's tie rule, which is not mirror-symmetric; the
  // geometry here has no such edge, so coverage must match exactly.
  EXPECT_EQ(difference.coverage_changes, 0);
  // And the picture is not symmetric itself, so the comparison can tell a mirror from a copy.
  EXPECT_GT(compare_levels(original, mirror, scene.image.background, false).max_levels, 20.0);
  std::printf("mirror: %.3g levels, %d coverage changes\n", difference.max_levels, difference.coverage_changes);
}

}  // namespace
}  // namespace glint::stability
