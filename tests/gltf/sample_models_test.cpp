// The Khronos sample models of ../shared/assets (gltf/ and glb/): each must load and render a framed,
// non-blank image, and the models with a known look must look that way. Skips where the assets are absent.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/scene/camera.h"
#include "tests/gltf/assets_support.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> sample_models() {
  std::vector<fs::path> models = files_under(assets_dir() / "gltf", {".gltf", ".glb"});
  for (const fs::path& file : files_under(assets_dir() / "glb", {".gltf", ".glb"})) models.push_back(file);
  return models;
}

struct Coverage {
  long pixels = 0;
  int borders_touched = 0;
  bool finite = true;
};

// Which pixels differ from the (black) background, and how many image borders they touch.
Coverage coverage(const Image& image) {
  Coverage result;
  bool top = false, bottom = false, left = false, right = false;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      for (int c = 0; c < 4; ++c) result.finite &= std::isfinite(p[c]);
      if (p[0] + p[1] + p[2] <= 1e-4f) continue;
      ++result.pixels;
      top |= y == 0;
      bottom |= y == image.height - 1;
      left |= x == 0;
      right |= x == image.width - 1;
    }
  }
  result.borders_touched = top + bottom + left + right;
  return result;
}

TEST(SharedAssets, EverySampleModelRendersFramedAndNotBlank) {
  SKIP_WITHOUT_ASSETS();
  const auto models = sample_models();
  ASSERT_GE(models.size(), 19u) << "expected the 10 + 9 sample models of assets/README.md";
  for (const fs::path& model : models) {
    SCOPED_TRACE(model.string());
    Image image;
    ASSERT_NO_THROW(image = render_model(model));
    const Coverage c = coverage(image);
    EXPECT_TRUE(c.finite);
    EXPECT_GT(c.pixels, test_width * test_height / 50) << "blank or nearly blank image";
    EXPECT_LE(c.borders_touched, 2) << "the object is not framed";
  }
}

// A glTF's embedded and binary forms of the same content must render the same pixels.
TEST(SharedAssets, BoxTexturedRendersTheSameFromDataUrisAndFromAGlb) {
  SKIP_WITHOUT_ASSETS();
  const Image embedded = render_model(assets_dir() / "gltf" / "BoxTextured.gltf");
  const Image binary = render_model(assets_dir() / "glb" / "BoxTexturedNonPowerOfTwo.glb");
  ASSERT_EQ(embedded.rgba.size(), binary.rgba.size());
  EXPECT_EQ(embedded.rgba, binary.rgba);
}

TEST(SharedAssets, CamerasAreSelectableByIndexAndAFileWithoutCameraIsFramed) {
  SKIP_WITHOUT_ASSETS();
  const fs::path cameras = assets_dir() / "gltf" / "Cameras.gltf";
  LoadOptions orthographic;
  orthographic.camera = "1";
  const Scene by_index = load_scene(cameras, orthographic);
  EXPECT_EQ(by_index.camera.projection, Projection::orthographic);
  EXPECT_EQ(load_scene(cameras, LoadOptions{}).camera.projection, Projection::perspective);  // the first camera
  orthographic.camera = "7";
  EXPECT_THROW(load_scene(cameras, orthographic), UsageError);
  const Scene duck = load_scene(assets_dir() / "glb" / "Avocado" / "Avocado.gltf", LoadOptions{});
  ASSERT_TRUE(duck.camera.look_at.has_value()) << "no camera in the file: auto-framed";
  EXPECT_TRUE(duck.lights.at(0).headlight) << "no light in the file: a headlight";
}

// Box.gltf has no camera: its auto-framed near and far must follow the eye that --look-from moves (docs/cli.md, "Camera
// overrides"). At every distance the box (0.5 on a side around the origin) covers the pixel at the centre of the view,
// and nothing is clipped; from inside its bounding sphere (radius 0.87), 0.25 in front of a face, too.
TEST(SharedAssets, ACameraOverrideNeverLosesTheModel) {
  SKIP_WITHOUT_ASSETS();
  const Scene box = load_scene(assets_dir() / "gltf" / "Box.gltf", LoadOptions{});
  ASSERT_EQ(box.camera.derived_clip, Camera::DerivedClip::near_and_far);
  const double framing = glm::length(box.camera.position - *box.camera.look_at);
  std::vector<glm::dvec3> eyes;
  for (const double times : {1.0, 2.0, 10.0, 100.0}) eyes.emplace_back(0.0, 0.0, framing * times);
  eyes.emplace_back(0.0, 0.0, 0.75);
  eyes.emplace_back(0.3, 0.6, -0.75);  // from behind, off axis
  for (const glm::dvec3& eye : eyes) {
    SCOPED_TRACE(testing::Message() << "look-from " << eye.x << "," << eye.y << "," << eye.z);
    RenderSettings settings;
    settings.frame.width = 33;
    settings.frame.height = 33;
    settings.frame.msaa = 1;
    settings.frame.transparent = true;
    settings.camera.look_from = eye;
    settings.camera.look_at = glm::dvec3(0.0);
    const Image image = shared_renderer().render(box, settings);
    EXPECT_EQ(image.pixel(16, 16)[3], 1.0f) << "the box is not drawn at the centre of the view";
    const Camera camera = effective_camera(box.camera, settings.camera);
    const double distance = glm::length(eye);
    // Outside the sphere, near stops short of it; inside, short of the face 0.25 away.
    const double nearest_surface = distance > 0.87 ? distance - 0.87 : 0.25;
    EXPECT_LT(camera.near_plane, nearest_surface) << "near cuts into the model";
    EXPECT_GT(camera.far_plane, distance + 0.87) << "far cuts into the bounding sphere";
  }
}

TEST(SharedAssets, EachImageIsDecodedOncePerUse) {
  SKIP_WITHOUT_ASSETS();
  // WaterBottle samples all four of its images: base colour and emissive as colour, the normal map and the
  // occlusion/roughness/metallic image as data, the latter once for both of its uses. (An image no rendered material
  // samples is never decoded: GltfSceneTest.ATextureWithoutItsUvSetIsDroppedWithAWarning.)
  const Scene scene = load_scene(assets_dir() / "glb" / "WaterBottle" / "WaterBottle.gltf", LoadOptions{});
  ASSERT_FALSE(scene.load_report.empty());
  EXPECT_EQ(scene.load_report.front(), "images: 4 in the file, 4 used by rendered materials, 0 never decoded");
  EXPECT_EQ(scene.textures.size(), 4u);
}

TEST(SharedAssets, TangentsAreReadForNormalTextures) {
  SKIP_WITHOUT_ASSETS();
  // Avocado ships MikkTSpace tangents with its normal texture: they are kept, one per vertex, with w = +-1.
  const Scene scene = load_scene(assets_dir() / "glb" / "Avocado" / "Avocado.gltf", LoadOptions{});
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  ASSERT_EQ(mesh.tangents.size(), mesh.vertices.size());
  for (const glm::vec4& tangent : mesh.tangents) {
    ASSERT_NEAR(glm::length(glm::vec3(tangent)), 1.0f, 0.01f);
    ASSERT_EQ(std::abs(tangent.w), 1.0f);
  }
  ASSERT_TRUE(scene.materials.at(scene.instances.at(0).material).normal_texture);
}

glm::dvec3 world_centroid(const Scene& scene, const Instance& instance) {
  glm::dvec3 sum(0.0);
  const auto& vertices = scene.meshes[instance.mesh].vertices;
  for (const Vertex& v : vertices) sum += glm::dvec3(instance.world * glm::dvec4(glm::dvec3(v.position), 1.0));
  return sum / static_cast<double>(vertices.size());
}

// The pixel (top row first) a world point lands on.
glm::ivec2 project(const Scene& scene, const RenderSettings& settings, const glm::dvec3& point) {
  const Camera camera = effective_camera(scene.camera, settings.camera);
  const int w = settings.frame.width.value_or(scene.image.width),
            h = settings.frame.height.value_or(scene.image.height);
  const glm::dvec4 clip = projection_matrix(camera, static_cast<double>(w) / h, DepthConvention::standard) *
                          view_matrix(camera) * glm::dvec4(point, 1.0);
  const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
  return {static_cast<int>((ndc.x + 1) / 2 * w), static_cast<int>((1 - ndc.y) / 2 * h)};
}

// The direction an arrow mesh points in its own space: along its longest axis, towards the end farther from
// the node's origin (OrientationTest's arrows run from -1 to 3 along it).
glm::dvec3 local_arrow_axis(const Mesh& mesh) {
  glm::dvec3 low(1e300), high(-1e300);
  for (const Vertex& v : mesh.vertices) {
    low = glm::min(low, glm::dvec3(v.position));
    high = glm::max(high, glm::dvec3(v.position));
  }
  const glm::dvec3 extent = high - low;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  glm::dvec3 direction(0.0);
  direction[axis] = high[axis] + low[axis] > 0 ? 1.0 : -1.0;
  return direction;
}

// OrientationTest (Khronos): six arrows, rotated by quaternions (ArrowX1, Y1, Z1) and matrices (X2, Y2, Z2),
// must each point at the target of their colour: the arrow's axis, taken to world space by its node's
// transform, must aim from the node's origin at the target's centre.
TEST(SharedAssets, OrientationTestArrowsPointAtTheirTargets) {
  SKIP_WITHOUT_ASSETS();
  const Scene scene = load_scene(assets_dir() / "gltf" / "OrientationTest.gltf", LoadOptions{});
  int arrows = 0;
  for (const Instance& arrow : scene.instances) {
    const glm::dvec3 origin(arrow.world[3]);
    if (glm::length(origin) < 1.0) continue;  // the base cube and the targets sit at the origin
    const Instance* target = nullptr;
    for (const Instance& other : scene.instances) {
      if (&other != &arrow && other.material == arrow.material) target = &other;
    }
    ASSERT_NE(target, nullptr) << scene.materials[arrow.material].name;
    const glm::dvec3 pointing = glm::normalize(glm::dmat3(arrow.world) * local_arrow_axis(scene.meshes[arrow.mesh]));
    const glm::dvec3 wanted = glm::normalize(world_centroid(scene, *target) - origin);
    EXPECT_GT(glm::dot(pointing, wanted), std::cos(glm::radians(3.0)))
        << scene.materials[arrow.material].name << " points " << glm::degrees(std::acos(glm::dot(pointing, wanted)))
        << " degrees away from its target";
    ++arrows;
  }
  EXPECT_EQ(arrows, 6);

  // In the image (auto-framed, looking down -Z): between ArrowZ1's origin and its target the pixels are the
  // arrow's blue, not the base cube's light blue behind it.
  RenderSettings settings;
  settings.frame.width = 320;
  settings.frame.height = 240;
  settings.frame.msaa = 1;
  const Image image = shared_renderer().render(scene, settings);
  std::size_t z1 = scene.materials.size();
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    if (scene.materials[m].name == "MatZ1") z1 = m;
  }
  ASSERT_LT(z1, scene.materials.size());
  for (const Instance& arrow : scene.instances) {
    if (arrow.material != z1 || glm::length(glm::dvec3(arrow.world[3])) < 1.0) continue;
    const glm::dvec3 origin(arrow.world[3]);
    for (const Instance& target : scene.instances) {
      if (target.material != z1 || &target == &arrow) continue;
      for (double along : {0.3, 0.5}) {
        const glm::ivec2 pixel = project(scene, settings, origin + along * (world_centroid(scene, target) - origin));
        const float* p = image.pixel(pixel.x, pixel.y);
        EXPECT_TRUE(p[2] > 4 * p[0] && p[2] > 4 * p[1])
            << "pixel " << pixel.x << "," << pixel.y << " is (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
      }
    }
  }
}

// TextureCoordinateTest (Khronos): UV (0,0) is the image's top-left corner. Four quads coloured by their
// base colour factor each show their part of one texture: checker marks in the outer corner and a label,
// one line ("Top Left", "Top Right") on the top quads, two ("Bottom / Left") on the bottom ones. So each quad
// must be where its colour says, its marks towards its outer corner, and a top quad's label must have fewer
// text rows than the bottom quad's below it: a V flip swaps the labels (and turns them upside down).
TEST(SharedAssets, TextureCoordinateTestLabelsLandWhereTheySay) {
  SKIP_WITHOUT_ASSETS();
  RenderSettings settings;
  settings.frame.width = 640;  // large enough for the labels' letters
  settings.frame.height = 480;
  settings.frame.msaa = 1;
  const Image image = shared_renderer().render(
      load_scene(assets_dir() / "gltf" / "TextureCoordinateTest.gltf", LoadOptions{}), settings);
  struct Quad {
    const char* name;
    int corner_x, corner_y;  // -1 left/top, +1 right/bottom
    bool (*is)(const float*);
  };
  const Quad quads[] = {
      {"Top Left (yellow)", -1, -1, [](const float* p) { return p[0] > 0.3f && p[1] > 0.3f && p[2] < 0.05f; }},
      {"Top Right (orange)", 1, -1, [](const float* p) { return p[0] > 0.2f && p[0] > 5 * p[1] && p[2] < 0.05f; }},
      {"Bottom Left (blue)", -1, 1, [](const float* p) { return p[2] > 0.3f && p[2] > 3 * p[0] && p[2] > 3 * p[1]; }},
      {"Bottom Right (green)", 1, 1, [](const float* p) { return p[1] > 0.3f && p[1] > 3 * p[0] && p[1] > 3 * p[2]; }},
  };
  glm::dvec2 quad_centers[4];
  int label_rows[4];
  for (int q = 0; q < 4; ++q) {
    SCOPED_TRACE(quads[q].name);
    int left = image.width, right = -1, top = image.height, bottom = -1;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        if (!quads[q].is(image.pixel(x, y))) continue;
        left = std::min(left, x), right = std::max(right, x), top = std::min(top, y), bottom = std::max(bottom, y);
      }
    }
    ASSERT_LT(left, right) << "colour not found";
    glm::dvec2 dark_sum(0.0);
    int dark = 0;
    for (int y = top; y <= bottom; ++y) {
      for (int x = left; x <= right; ++x) {
        const float* p = image.pixel(x, y);
        if (p[0] + p[1] + p[2] < 0.1f) dark_sum += glm::dvec2(x, y), ++dark;
      }
    }
    ASSERT_GT(dark, 20) << "no label texels";
    const glm::dvec2 center((left + right) / 2.0, (top + bottom) / 2.0);
    const glm::dvec2 offset = dark_sum / static_cast<double>(dark) - center;
    EXPECT_GT(offset.x * quads[q].corner_x, 0) << "marks towards the wrong side";
    EXPECT_GT(offset.y * quads[q].corner_y, 0) << "marks towards the wrong edge";
    quad_centers[q] = center;
    // Text rows: rows of the quad's inner part (clear of the checker marks) holding a dark texel.
    const int margin_x = (right - left) / 6, margin_y = (bottom - top) / 6;
    label_rows[q] = 0;
    for (int y = top + margin_y; y <= bottom - margin_y; ++y) {
      bool text = false;
      for (int x = left + margin_x; x <= right - margin_x && !text; ++x) {
        const float* p = image.pixel(x, y);
        text = p[0] + p[1] + p[2] < 0.1f;
      }
      label_rows[q] += text;
    }
  }
  EXPECT_LT(label_rows[0], label_rows[2]) << "\"Top Left\" should be one line, \"Bottom Left\" two";
  EXPECT_LT(label_rows[1], label_rows[3]) << "\"Top Right\" should be one line, \"Bottom Right\" two";
  EXPECT_LT(quad_centers[0].x, quad_centers[1].x);
  EXPECT_LT(quad_centers[0].y, quad_centers[2].y);
  EXPECT_LT(quad_centers[2].x, quad_centers[3].x);
}

}  // namespace
}  // namespace glint
