// Which faces are drawn and how they light (culling, mirrored instances, glTF's double-sided rule), and the
// points and lines primitive modes.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/render/feature_scenes.h"

namespace glint::test {
namespace {

constexpr int size = 32;

// The analytic test's error budget for float lighting against the same equations evaluated otherwise
// (analytic_test.cpp explains it): here two renders of the same surface reached through different
// transforms and triangulations.
constexpr double lighting_tolerance = 5e-5;

void expect_same_lighting(const glm::vec4& actual, const glm::vec4& expected, int x, int y) {
  for (int c = 0; c < 4; ++c) {
    ASSERT_NEAR(actual[c], expected[c], lighting_tolerance * std::max(1.0f, std::abs(expected[c])))
        << "pixel (" << x << ", " << y << ") channel " << c;
  }
}

// A diagonal (rotation by 180 degrees about y): the plane then faces -z, away from the camera, with det +1.
const glm::dmat4 turned_around = scaling(-1.0, 1.0, -1.0);
const glm::dmat4 mirrored_in_x = scaling(-1.0, 1.0, 1.0);

// A point light off-centre in y, with specular and attenuation so that the normal and position matter.
Scene lit_plane(const Material& material, const glm::dmat4& world, double light_x = 0.3) {
  Scene scene = square_view(size);
  Light light;
  light.position = {light_x, 0.2, 1.5};
  light.attenuation = 0.25;
  light.ambient_coefficient = 0.0625;
  scene.lights.push_back(light);
  add_instance(scene, add_mesh(scene, make_plane(), "plane"), add_material(scene, material, "surface"), world);
  return scene;
}

Material shiny(bool double_sided) {
  Material material;
  material.color = {0.75, 0.5, 0.25};
  material.specular_color = glm::dvec3(0.5);
  material.shininess = 8.0;
  material.double_sided = double_sided;
  return material;
}

bool all_background(const Image& image) {
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (pixel(image, x, y) != glm::vec4(0, 0, 0, 1)) return false;
    }
  }
  return true;
}

// The square [-1,1]^2 as an n x n grid of quads (2 n^2 triangles), indexed or not.
Mesh grid_plane(int n, bool indexed) {
  Mesh mesh;
  const auto corner = [n](int i, int j) {
    Vertex vertex;
    vertex.position = {-1.0f + 2.0f * static_cast<float>(i) / static_cast<float>(n),
                       -1.0f + 2.0f * static_cast<float>(j) / static_cast<float>(n), 0.0f};
    return vertex;
  };
  if (indexed) {
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) mesh.vertices.push_back(corner(i, j));
    }
  }
  const auto index = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      for (const auto& [a, b] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}) {
        if (indexed) {
          mesh.indices.push_back(index(i + a, j + b));
        } else {
          mesh.vertices.push_back(corner(i + a, j + b));
        }
      }
    }
  }
  return mesh;
}

// Meshes above 65536 triangles are drawn in pieces (docs/dev/architecture.md, "Large draws"): a 200x200 grid (80 000
// triangles, two pieces) still covers every pixel of the view, each with the plane's colour, indexed or not.
TEST(LargeDraws, AMeshDrawnInPiecesCoversEveryPixel) {
  for (bool indexed : {true, false}) {
    Scene scene = square_view(size);
    scene.lights.push_back(ambient_only_light());
    Material material;
    material.color = {0.5, 0.25, 0.125};
    add_instance(scene, add_mesh(scene, grid_plane(200, indexed), "grid"), add_material(scene, material, "flat"));
    const Image image = shared_renderer().render(scene, exact_settings());
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        ASSERT_EQ(pixel(image, x, y), glm::vec4(0.5f, 0.25f, 0.125f, 1.0f))
            << "pixel (" << x << ", " << y << ")" << (indexed ? " indexed" : " not indexed");
      }
    }
  }
}

// Consecutive instances of one mesh and material are one instanced draw, in pieces of whole instances
// (docs/dev/architecture.md, "Instanced draws"). 144 overlapping cells of a 64x64 grid plane (8192 triangles, so 32
// instances a piece), one mirrored (a draw of its own, between a draw of 100 instances in four pieces and one of 43:
// its faces wind the other way), at depths that order the blended ones, indexed or not, render exactly, bit for
// bit, what one draw per instance renders: the same scene with a copy of the material for each instance, which no
// draw can share.
TEST(InstancedDraws, InstancesSharingAMaterialDrawExactlyWhatOneDrawEachDraws) {
  constexpr int cells = 12;
  constexpr int image_size = 96;
  for (const auto& [mode, indexed] :
       {std::pair{AlphaMode::opaque, true}, std::pair{AlphaMode::blend, true}, std::pair{AlphaMode::opaque, false}}) {
    Scene shared = square_view(image_size);
    Light light;
    light.position = {0.3, 0.2, 1.5};
    light.attenuation = 0.25;
    light.ambient_coefficient = 0.0625;
    shared.lights.push_back(light);
    Material material = shiny(true);
    material.alpha_mode = mode;
    material.alpha = 0.5;
    const std::size_t mesh = add_mesh(shared, grid_plane(64, indexed), "grid");
    const std::size_t surface = add_material(shared, material, "surface");
    std::size_t mirrored = 0;
    for (int i = 0; i < cells * cells; ++i) {
      const int column = i % cells, row = i / cells;
      const double x = -1.0 + (2.0 * column + 1.0) / cells;
      const double y = -1.0 + (2.0 * row + 1.0) / cells;
      const double depth = 0.01 * ((i * 7) % 11);  // overlapping neighbours at different depths
      const bool mirror = i == 100;
      mirrored += mirror ? 1 : 0;
      add_instance(shared, mesh, surface,
                   translation(x, y, depth) * scaling((mirror ? -1.5 : 1.5) / cells, 1.5 / cells, 1.0));
    }
    Scene separate = shared;
    for (std::size_t i = 0; i < separate.instances.size(); ++i) {
      separate.instances[i].material = add_material(separate, material, "surface" + std::to_string(i));
    }
    FrameStats shared_stats, separate_stats;
    const Image instanced = shared_renderer().render(shared, exact_settings(), &shared_stats);
    const Image one_each = shared_renderer().render(separate, exact_settings(), &separate_stats);
    const std::string label =
        std::string(mode == AlphaMode::opaque ? "opaque" : "blended") + (indexed ? ", indexed" : ", not indexed");
    EXPECT_EQ(separate_stats.draws, separate.instances.size()) << label;
    EXPECT_EQ(shared_stats.instances, shared.instances.size()) << label;
    if (mode == AlphaMode::opaque) {
      // The mirrored instance ends the draw before it and is one of its own.
      EXPECT_EQ(shared_stats.draws, 2 * mirrored + 1) << label;
      ASSERT_EQ(mirrored, 1u);
    } else {
      // Ordered far to near, the blended instances still share draws, broken where the mirrored one comes.
      EXPECT_LE(shared_stats.draws, 3u) << label;
    }
    bool any_lit = false;
    for (int y = 0; y < image_size; ++y) {
      for (int x = 0; x < image_size; ++x) {
        ASSERT_EQ(pixel(instanced, x, y), pixel(one_each, x, y)) << label << " pixel (" << x << ", " << y << ")";
        any_lit = any_lit || pixel(instanced, x, y) != glm::vec4(0, 0, 0, 1);
      }
    }
    EXPECT_TRUE(any_lit) << label;
  }
}

TEST(Faces, ASingleSidedPlaneSeenFromBehindIsNotDrawn) {
  EXPECT_TRUE(all_background(shared_renderer().render(lit_plane(shiny(false), turned_around), exact_settings())));
  EXPECT_FALSE(all_background(shared_renderer().render(lit_plane(shiny(true), turned_around), exact_settings())))
      << "a double-sided plane is drawn from behind";
  EXPECT_FALSE(all_background(shared_renderer().render(lit_plane(shiny(false), glm::dmat4(1.0)), exact_settings())));
}

TEST(Faces, AMirroredInstanceRendersTheMirrorImage) {
  // Single-sided, so a mirrored instance whose winding were taken as it comes would be culled entirely; the
  // light sits on the mirror plane x = 0, and the texture tells left from right.
  Scene scene = lit_plane(shiny(false), glm::dmat4(1.0), 0.0);
  scene.materials[0].texture = add_embedded_texture(
      scene, texel_image(2, 2, {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}}), nearest_sampler());
  const Image plain = shared_renderer().render(scene, exact_settings());
  scene.instances[0].world = mirrored_in_x;
  const Image mirrored = shared_renderer().render(scene, exact_settings());
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) expect_same_lighting(pixel(mirrored, x, y), pixel(plain, size - 1 - x, y), x, y);
  }
}

TEST(Faces, ADoubleSidedBackFaceLightsLikeItsFrontWhenTheMaterialAsks) {
  Material material = shiny(true);
  material.flip_back_face_normals = true;
  const Image front = shared_renderer().render(lit_plane(material, glm::dmat4(1.0)), exact_settings());
  const Image back = shared_renderer().render(lit_plane(material, turned_around), exact_settings());
  // Both cover the same square of z = 0 and face the light: the same pixels.
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) expect_same_lighting(pixel(back, x, y), pixel(front, x, y), x, y);
  }
  // The tutorial's rule (JSON; docs/dev/shading.md, "Faces"): the back face keeps its normal, away from the light, and
  // shows ambient only.
  material.flip_back_face_normals = false;
  const Scene tutorial = lit_plane(material, turned_around);
  const Image dark = shared_renderer().render(tutorial, exact_settings());
  const glm::vec3 ambient = glm::vec3(tutorial.lights[0].ambient_coefficient * material.color);
  EXPECT_EQ(glm::vec3(pixel(dark, size / 2, size / 2)), ambient);
}

// A mesh of `mode` through the given points, one colour, no normals unless `normal` is given.
Mesh primitive_mesh(PrimitiveMode mode, const std::vector<glm::vec3>& points, const glm::vec3* normal = nullptr) {
  Mesh mesh;
  mesh.mode = mode;
  for (const glm::vec3& point : points) {
    Vertex vertex;
    vertex.position = point;
    vertex.normal = normal ? *normal : glm::vec3(0.0f);
    mesh.vertices.push_back(vertex);
  }
  mesh.has_normals = normal != nullptr;
  mesh.has_uv = false;
  return mesh;
}

// Unlit, single-sided (lines and points are never culled), with a light that would leave a lit surface black.
Scene primitive_scene(const Mesh& mesh, const glm::dvec3& color) {
  Scene scene = square_view(size);
  Light from_behind = ambient_only_light();
  from_behind.ambient_coefficient = 0.0;
  scene.lights.push_back(from_behind);
  Material material;
  material.color = color;
  material.double_sided = false;
  add_instance(scene, add_mesh(scene, mesh, "primitive"), add_material(scene, material, "ink"));
  return scene;
}

const glm::dvec3 ink{0.25, 0.5, 1.0};

TEST(Lines, ALinesMeshCoversThePixelsAlongEachLine) {
  // x-major, so a one-pixel line has exactly one pixel per column it crosses (the diamond-exit rule).
  const glm::vec3 start{-0.8f, -0.6f, 0.0f}, end{0.8f, 0.6f, 0.0f};
  const Image image = shared_renderer().render(primitive_scene(primitive_mesh(PrimitiveMode::lines, {start, end}), ink),
                                               exact_settings());
  const glm::vec4 drawn{glm::vec3(ink), 1.0f};
  const double pixel_width = 2.0 / size;
  int total = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::vec4 p = pixel(image, x, y);
      if (p == glm::vec4(0, 0, 0, 1)) continue;
      ASSERT_EQ(p, drawn) << x << "," << y << ": unlit, exactly the base colour";
      ++total;
    }
  }
  for (int x = 0; x < size; ++x) {
    const double centre_x = pixel_centre_x(x, size);
    if (centre_x < start.x + pixel_width || centre_x > end.x - pixel_width) continue;  // the ends may go either way
    const double line_y = start.y + (centre_x - start.x) * (end.y - start.y) / (end.x - start.x);
    int covered = 0;
    for (int y = 0; y < size; ++y) {
      if (pixel(image, x, y) != drawn) continue;
      ++covered;
      EXPECT_LE(std::abs(pixel_centre_y(y, size) - line_y), pixel_width) << "column " << x << " row " << y;
    }
    EXPECT_EQ(covered, 1) << "column " << x;
  }
  const int columns_crossed = static_cast<int>(std::round((end.x - start.x) / pixel_width));
  EXPECT_NEAR(total, columns_crossed, 1);
}

TEST(Lines, LinesWithNormalsAreLitByThem) {
  // A directional light from the camera's side with no ambient term: diffuse 1 where the normal faces it
  // (exactly the base colour), nothing where it faces away. Grey background, so that black shows.
  const std::vector<glm::vec3> segment{{-0.5f, 0.03f, 0.0f}, {0.5f, 0.03f, 0.0f}};
  const int row = static_cast<int>((1.0 - segment[0].y) / 2.0 * size);
  std::vector<glm::vec4> centre_pixels;
  for (const glm::vec3 normal : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)}) {
    Scene scene = primitive_scene(primitive_mesh(PrimitiveMode::lines, segment, &normal), ink);
    scene.image.background = {0.5, 0.5, 0.5, 1.0};
    scene.lights[0].direction = {0.0, 0.0, -1.0};
    centre_pixels.push_back(pixel(shared_renderer().render(scene, exact_settings()), size / 2, row));
  }
  EXPECT_EQ(centre_pixels[0], glm::vec4(glm::vec3(ink), 1.0f));
  EXPECT_EQ(centre_pixels[1], glm::vec4(0, 0, 0, 1));
}

TEST(Points, EachPointCoversOnePixel) {
  const std::vector<std::pair<int, int>> at{{3, 4}, {16, 16}, {28, 9}};
  std::vector<glm::vec3> points;
  points.reserve(at.size());
  for (const auto& [x, y] : at) {
    points.emplace_back(static_cast<float>(pixel_centre_x(x, size)), static_cast<float>(pixel_centre_y(y, size)), 0.0f);
  }
  const Image image =
      shared_renderer().render(primitive_scene(primitive_mesh(PrimitiveMode::points, points), ink), exact_settings());
  int covered = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) covered += pixel(image, x, y) != glm::vec4(0, 0, 0, 1);
  }
  EXPECT_EQ(covered, static_cast<int>(at.size()));
  for (const auto& [x, y] : at) EXPECT_EQ(pixel(image, x, y), glm::vec4(glm::vec3(ink), 1.0f)) << x << "," << y;
}

}  // namespace
}  // namespace glint::test
