// The reference engine against the GL engine (docs/dev/reference.md, "Checks"): at one sample per pixel both
// evaluate the same equations at the same pixel centres, so away from geometric edges they may differ only by the GL's
// float arithmetic. The bound is derived from float precision below, not tuned to the result.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/glm.hpp>

#include "renderer/reference/reference_renderer.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/builtin_meshes.h"
#include "renderer/scene/camera.h"

namespace glint {
namespace {

constexpr double float_epsilon = 0x1.0p-24;  // a float's unit roundoff

// A floor, a turned cube and a smooth sphere under a point light with attenuation, a directional light and a wide
// spot light, with three shininesses (0, 16, 64), an ambient term everywhere and one emissive material.
Scene lit_scene(int width, int height) {
  Scene scene;
  scene.file = "agreement";
  scene.image.width = width;
  scene.image.height = height;
  scene.camera.position = {0.5, 2.0, 6.0};
  scene.camera.look_at = glm::dvec3(0.0, 0.3, 0.0);
  scene.camera.fov_y_deg = 45.0;
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 30.0;
  scene.meshes = {make_plane(), make_cube(), make_sphere(64)};
  const auto material = [&](glm::dvec3 color, double shininess, glm::dvec3 specular, glm::dvec3 emissive) {
    Material m;
    m.color = color;
    m.shininess = shininess;
    m.specular_color = specular;
    m.emissive = emissive;
    scene.materials.push_back(m);
  };
  material({0.6, 0.6, 0.55}, 0.0, {0.2, 0.2, 0.2}, {0, 0, 0});
  material({0.8, 0.3, 0.2}, 16.0, {0.5, 0.5, 0.5}, {0.02, 0.0, 0.0});
  material({0.2, 0.4, 0.9}, 64.0, {1.0, 1.0, 1.0}, {0, 0, 0});
  const auto instance = [&](std::size_t mesh, glm::dmat4 world) {
    Instance i;
    i.mesh = mesh;
    i.material = mesh;
    i.world = world;
    scene.instances.push_back(i);
  };
  instance(0, compose_transform({0, -1, 0}, {1, 0, 0}, -90, {4, 4, 1}));
  instance(1, compose_transform({-1.2, -0.4, -0.5}, {0, 1, 0}, 30, {0.6, 0.6, 0.6}));
  instance(2, compose_transform({1.0, 0.0, 0.2}, {0, 1, 0}, 0, {1.0, 1.0, 1.0}));
  Light point;
  point.position = {1.5, 2.5, 2.0};
  point.intensities = {1.0, 0.95, 0.9};
  point.attenuation = 0.05;
  point.ambient_coefficient = 0.03;
  Light directional;
  directional.type = LightType::directional;
  directional.direction = {-0.3, -1.0, -0.4};
  directional.intensities = {0.3, 0.3, 0.35};
  Light spot;
  spot.type = LightType::spot;
  spot.position = {-1.0, 4.0, 3.0};
  spot.direction = glm::dvec3(0.0, -0.3, 0.0) - spot.position;
  spot.cone_angle_deg = 75.0;  // wide enough that its edge falls outside the view
  spot.intensities = {0.4, 0.3, 0.2};
  spot.attenuation = 0.02;
  scene.lights = {point, directional, spot};
  return scene;
}

TEST(ReferenceAgreement, InteriorPixelsAgreeWithTheGlEngineWithinFloatPrecision) {
  const int width = 160, height = 120;
  const Scene scene = lit_scene(width, height);
  RenderSettings settings;
  settings.frame.msaa = 1;
  settings.frame.reference_samples = 1;
  Renderer renderer(BackendKind::automatic, 0);
  const Image gl = renderer.render(scene, settings);
  const ReferenceImage reference = render_reference_exact(scene, settings);
  ASSERT_EQ(gl.width, reference.width);
  // Interior: no other instance, no miss and no crease of more than 10 degrees within 3 pixels (the image border
  // counts as an edge: the loops below leave out its pixels).
  const std::vector<bool> edges = edge_pixels(reference, 3, 10.0);

  // The bound, per channel. (1) Shading in float: the inputs are rounded once (relative eps), and each of the ~30
  // operations from position to colour (transforms, interpolation, normalisations, dots, the attenuation's division)
  // adds at most a rounding of its operands' size: 64 eps of the value with a margin of 2. The specular lobe,
  // exp(s log(cos)), multiplies the error of cos by s: 16 s eps more. (2) Where the pixel centre lies: the GL
  // interpolates in float window coordinates, which hold positions to (width + height) eps of a pixel; a value that
  // changes by g per pixel is off by up to g times that, 4x for the interpolation's few operations. g is the
  // reference's own largest step to a neighbour.
  int compared = 0;
  double worst = 0.0;
  for (int y = 1; y < height - 1; ++y) {
    for (int x = 1; x < width - 1; ++x) {
      const std::size_t instance = reference.surface_at(x, y).instance;
      if (edges[reference.index(x, y)] || instance == ReferenceSurface::none) continue;
      const double shininess = scene.materials[scene.instances[instance].material].shininess;
      for (int c = 0; c < 3; ++c) {
        const double value = reference.at(x, y)[c];
        double gradient = 0.0;
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          gradient = std::max(gradient, std::abs(reference.at(x + dx, y + dy)[c] - value));
        }
        const double bound =
            value * float_epsilon * (64.0 + 16.0 * shininess) + gradient * 4.0 * (width + height) * float_epsilon;
        const double error = std::abs(gl.pixel(x, y)[c] - value);
        worst = std::max(worst, error / bound);
        ASSERT_LE(error, bound) << "pixel (" << x << ", " << y << ") channel " << c << ": reference " << value
                                << ", GL " << gl.pixel(x, y)[c];
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, width * height / 4) << "most of the view is interior";
  std::printf("reference vs GL: %d interior pixels, worst error %.2f of its bound\n", compared, worst);
}

}  // namespace
}  // namespace glint
