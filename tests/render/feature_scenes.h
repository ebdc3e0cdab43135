#pragma once
// Scenes built in code for the tests of the glTF-era Scene fields. Most look at the square [-1,1]^2 in the
// z = 0 plane through an orthographic camera on +z whose view is exactly that square, so every pixel centre
// has a closed-form world position (and UV) and the expected colour of each pixel follows from the shading
// equations: an "ambient only" light shades a surface facing +z with exactly its colour C (a = L = 1, and
// the diffuse term is 0 because the light comes from behind), and without lights a pixel is exactly the
// emissive colour.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <iterator>
#include <string>
#include <vector>

#include "renderer/image/color.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/builtin_meshes.h"
#include "renderer/scene/scene.h"
#include "tests/render/test_support.h"

namespace glint::test {

using glint::shared_renderer;

// One sample per pixel at its centre, float target: pixel values are exactly what the shader wrote.
inline RenderSettings exact_settings() {
  RenderSettings settings;
  settings.frame.msaa = 1;
  settings.frame.precision = Precision::rgba32f;
  return settings;
}

// The orthographic camera on +z whose view is exactly [-1,1]^2; no meshes, materials or lights yet.
inline Scene square_view(int size) {
  Scene scene;
  scene.file = "feature-test";
  scene.image.width = size;
  scene.image.height = size;
  scene.image.background = {0.0, 0.0, 0.0, 1.0};
  scene.camera.position = {0.0, 0.0, 5.0};
  scene.camera.projection = Projection::orthographic;
  scene.camera.ortho_height = 2.0;
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 20.0;
  return scene;
}

// The world x (or y, with the image's rows top first) at the centre of pixel column (or row) i of `size`.
inline double pixel_centre_x(int i, int size) {
  return -1.0 + (2.0 * i + 1.0) / size;
}
inline double pixel_centre_y(int i, int size) {
  return 1.0 - (2.0 * i + 1.0) / size;
}

// Ambient coefficient 1, intensities 1, travelling +z: from behind every surface that faces the camera.
inline Light ambient_only_light() {
  Light light;
  light.type = LightType::directional;
  light.direction = {0.0, 0.0, 1.0};
  light.intensities = glm::dvec3(1.0);
  light.ambient_coefficient = 1.0;
  return light;
}

inline std::size_t add_mesh(Scene& scene, Mesh mesh, const std::string& name) {
  mesh.name = name;
  mesh.source_path = "/meshes/" + name;
  scene.meshes.push_back(std::move(mesh));
  return scene.meshes.size() - 1;
}

inline std::size_t add_material(Scene& scene, Material material, const std::string& name) {
  material.name = name;
  material.source_path = "/materials/" + name;
  scene.materials.push_back(std::move(material));
  return scene.materials.size() - 1;
}

inline void add_instance(Scene& scene, std::size_t mesh, std::size_t material,
                         const glm::dmat4& world = glm::dmat4(1.0)) {
  Instance instance;
  instance.source_path = "/instances/" + std::to_string(scene.instances.size());
  instance.mesh = mesh;
  instance.material = material;
  instance.world = world;
  scene.instances.push_back(instance);
}

inline glm::dmat4 translation(double x, double y, double z) {
  glm::dmat4 world(1.0);
  world[3] = glm::dvec4(x, y, z, 1.0);
  return world;
}

inline glm::dmat4 scaling(double x, double y, double z) {
  return glm::dmat4(glm::dvec4(x, 0, 0, 0), glm::dvec4(0, y, 0, 0), glm::dvec4(0, 0, z, 0), glm::dvec4(0, 0, 0, 1));
}

// The bytes of `image` encoded as `extension` ("png", "jpg") by glint's own writers: 8-bit sRGB, with alpha
// where `alpha` is set.
inline std::vector<unsigned char> encoded_image(const Image& image, const std::string& extension, bool alpha = false) {
  const TempFolder folder;
  const std::filesystem::path file = folder.path() / ("texture." + extension);
  EncodeOptions options;
  options.write_alpha = alpha;
  write_image(image, file, output_format(file), options);
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A texture holding `image` as embedded PNG bytes, sampled with `sampler`.
inline std::size_t add_embedded_texture(Scene& scene, const Image& image, const Sampler& sampler, bool alpha = false) {
  Texture texture;
  texture.name = "embedded" + std::to_string(scene.textures.size());
  texture.source_path = "/images/" + std::to_string(scene.textures.size());
  texture.encoded = encoded_image(image, "png", alpha);
  texture.mime_type = "image/png";
  texture.sampler = sampler;
  scene.textures.push_back(std::move(texture));
  return scene.textures.size() - 1;
}

// A sampler that reproduces texels exactly: no filtering, no mipmaps.
inline Sampler nearest_sampler(Wrap wrap = Wrap::clamp_to_edge) {
  Sampler sampler;
  sampler.wrap_s = sampler.wrap_t = wrap;
  sampler.mag = sampler.min = Filter::nearest;
  sampler.mipmaps = false;
  return sampler;
}

// An image whose texels are exactly 0 or 1 in linear light, so that the 8-bit sRGB file stores codes 0 and
// 255 and the GPU decodes them back to exactly 0 and 1.
inline Image texel_image(int width, int height, const std::vector<glm::vec4>& texels_top_row_first) {
  Image image(width, height);
  std::size_t next = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::vec4& texel = texels_top_row_first[next++];
      float* p = image.pixel(x, y);
      p[0] = texel.x;
      p[1] = texel.y;
      p[2] = texel.z;
      p[3] = texel.w;
    }
  }
  return image;
}

inline glm::vec4 pixel(const Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  return {p[0], p[1], p[2], p[3]};
}

inline int srgb_level(double linear) {
  return static_cast<int>(std::lround(srgb_encode(linear) * 255.0));
}

}  // namespace glint::test
