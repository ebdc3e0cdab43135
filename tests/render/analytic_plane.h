#pragma once
// The analytic plane (docs/dev/coding-style.md, "Tests"): a plane facing the camera under one point light, whose value
// at every point has a closed form. The GL engine's test (render/analytic_test.cpp) and the reference engine's
// (unit/reference/reference_renderer_test.cpp) both check against it.
#include <algorithm>
#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/scene/builtin_meshes.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/scene.h"

namespace glint {

struct PlaneSetup {
  double half_size = 3.0;
  glm::dvec3 camera{0.0, 0.0, 5.0};
  double fov_y_deg = 50.0;
  glm::dvec3 light{0.7, 0.4, 1.5};
  glm::dvec3 intensities{1.0, 0.9, 0.8};
  double attenuation = 0.1;
  double ambient = 0.05;
  glm::dvec3 color{0.8, 0.6, 0.4};
  glm::dvec3 specular{0.5, 0.5, 0.5};
  double shininess = 16.0;
  // A spot light instead of the point light: its axis, outer and inner cone half-angles (glTF's smooth falloff).
  std::optional<glm::dvec3> spot_axis;
  double spot_outer_deg = 40.0, spot_inner_deg = 20.0;
};

inline Scene plane_scene(const PlaneSetup& s, int width, int height) {
  Scene scene;
  scene.file = "analytic-plane";
  scene.image.width = width;
  scene.image.height = height;
  scene.camera.position = s.camera;
  scene.camera.fov_y_deg = s.fov_y_deg;
  scene.camera.near_plane = 0.5;
  scene.camera.far_plane = 20.0;
  Mesh plane = make_plane();
  plane.name = "plane";
  scene.meshes.push_back(plane);
  Material material;
  material.name = "flat";
  material.color = s.color;
  material.specular_color = s.specular;
  material.shininess = s.shininess;
  scene.materials.push_back(material);
  Light light;
  light.position = s.light;
  light.intensities = s.intensities;
  light.attenuation = s.attenuation;
  light.ambient_coefficient = s.ambient;
  if (s.spot_axis) {
    light.type = LightType::spot;
    light.direction = *s.spot_axis;
    light.cone_angle_deg = s.spot_outer_deg;
    light.inner_cone_angle_deg = s.spot_inner_deg;
  }
  scene.lights.push_back(light);
  Instance instance;
  instance.world = compose_transform({0, 0, 0}, {0, 0, 1}, 0, {s.half_size, s.half_size, 1});
  scene.instances.push_back(instance);
  return scene;
}

// KHR_lights_punctual's spot falloff at `p` (1 for a point light), as the extension writes it, and the falloff
// before squaring (t), whose float error the GL engine's bound needs.
struct SpotFactor {
  double factor = 1.0, t = 1.0, scale = 0.0;
};
inline SpotFactor spot_factor(const PlaneSetup& s, const glm::dvec3& p) {
  SpotFactor spot;
  if (!s.spot_axis) return spot;
  const double cos_outer = std::cos(glm::radians(s.spot_outer_deg));
  spot.scale = 1.0 / std::max(0.001, std::cos(glm::radians(s.spot_inner_deg)) - cos_outer);
  const double offset = -cos_outer * spot.scale;
  const double cd = glm::dot(glm::normalize(*s.spot_axis), glm::normalize(p - s.light));
  spot.t = std::clamp(cd * spot.scale + offset, 0.0, 1.0);
  spot.factor = spot.t * spot.t;
  return spot;
}

// The Phong model (docs/dev/shading.md, "The Phong model") in double: ambient + attenuation * (diffuse + specular), for
// the point `p` on the plane z = 0 (times the spot falloff, for a spot light).
inline glm::dvec3 expected_radiance(const PlaneSetup& s, const glm::dvec3& p) {
  const glm::dvec3 normal{0, 0, 1};
  const glm::dvec3 to_light = glm::normalize(s.light - p);
  const glm::dvec3 to_camera = glm::normalize(s.camera - p);
  const glm::dvec3 ambient = s.ambient * s.color * s.intensities;
  const double diffuse_coefficient = std::max(0.0, glm::dot(normal, to_light));
  double specular_coefficient = 0.0;
  if (diffuse_coefficient > 0.0) {
    specular_coefficient = std::pow(std::max(0.0, glm::dot(to_camera, glm::reflect(-to_light, normal))), s.shininess);
  }
  const double distance = glm::length(s.light - p);
  const double attenuation = spot_factor(s, p).factor / (1.0 + s.attenuation * distance * distance);
  return ambient + attenuation * (diffuse_coefficient * s.color + specular_coefficient * s.specular) * s.intensities;
}

// The point of the plane z = 0 that the ray through pixel (x, y)'s centre meets (the image's top row is y = 0).
inline glm::dvec3 plane_point_at_pixel(const PlaneSetup& s, int width, int height, double x, double y) {
  const double tan_half = std::tan(glm::radians(s.fov_y_deg) / 2.0);
  const double aspect = static_cast<double>(width) / height;
  const double ndc_x = (2.0 * x / width - 1.0) * tan_half * aspect;
  const double ndc_y = (1.0 - 2.0 * y / height) * tan_half;
  return s.camera + glm::dvec3{ndc_x, ndc_y, -1.0} * s.camera.z;
}

// The analytic plane with a glTF-style occlusion-roughness-metallic texture (R occlusion, G roughness, B metallic;
// data, not colour) of 2 x 2 texels, nearest-sampled: each texel's shininess, specular colour and ambient factor come
// from the mapping of the constant factors (docs/gltf.md, "From PBR to Phong"), written out below from its formulas.
// Both engines' tests check against it (render/analytic_test.cpp, unit/reference/reference_renderer_test.cpp).
struct OrmPlane {
  // Top row first, as 8-bit codes: (occlusion, roughness, metallic).
  std::array<glm::ivec3, 4> codes = {glm::ivec3{255, 51, 0}, {128, 153, 255}, {64, 102, 128}, {200, 230, 64}};
  double metallic_factor = 0.8, roughness_factor = 0.9, occlusion_strength = 0.7;
};

// A data texture (codes are values) of `png`'s bytes, nearest-sampled without mipmaps, clamped; its UV origin at
// the picture's bottom-left corner (JSON's) or, with `bottom_left_origin` false, at its top-left (glTF's).
inline void add_nearest_data_texture(Scene& scene, const std::string& name, std::vector<unsigned char> png,
                                     bool bottom_left_origin) {
  Texture texture;
  texture.name = name;
  texture.source_path = "/textures/" + name;
  texture.encoded = std::move(png);
  texture.mime_type = "image/png";
  texture.sampler.mag = texture.sampler.min = Filter::nearest;
  texture.sampler.mipmaps = false;
  texture.sampler.wrap_s = texture.sampler.wrap_t = Wrap::clamp_to_edge;
  texture.srgb = false;
  texture.uv_origin_bottom_left = bottom_left_origin;
  scene.textures.push_back(std::move(texture));
}

// `png` holds the texels as an 8-bit PNG (orm_texels gives them as linear values for glint's PNG writer).
inline Scene orm_plane_scene(const PlaneSetup& s, const OrmPlane& orm, int width, int height,
                             std::vector<unsigned char> png) {
  Scene scene = plane_scene(s, width, height);
  add_nearest_data_texture(scene, "orm", std::move(png), true);
  Material& material = scene.materials[0];
  material.metallic_factor = orm.metallic_factor;
  material.roughness_factor = orm.roughness_factor;
  material.occlusion_strength = orm.occlusion_strength;
  material.metallic_roughness_texture = TextureBinding{0, 0, glm::dmat3(1.0)};
  material.occlusion_texture = TextureBinding{0, 0, glm::dmat3(1.0)};
  return scene;
}

// The texels as linear values whose sRGB encoding is each code: what makes a linear-to-sRGB PNG writer store it.
inline std::vector<glm::dvec4> orm_texels(const OrmPlane& orm) {
  const auto decode = [](int code) {
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  std::vector<glm::dvec4> texels;
  for (const glm::ivec3& code : orm.codes) texels.emplace_back(decode(code.x), decode(code.y), decode(code.z), 1.0);
  return texels;
}

struct OrmExpectation {
  glm::dvec3 radiance{0.0};
  glm::dvec3 highlight{0.0};  // the specular part of `radiance`
  double shininess = 0.0;
};

// The texel's code at pixel (x, y)'s centre, or nothing within `margin_px` pixels of the plane's edges or of the
// texels' boundary. The texture's UV origin is its bottom-left corner (Texture's default), so t >= 0.5 is the top row.
inline std::optional<glm::ivec3> orm_code_at(const PlaneSetup& s, const OrmPlane& orm, int width, int height, int x,
                                             int y, double margin_px) {
  const glm::dvec3 p = plane_point_at_pixel(s, width, height, x + 0.5, y + 0.5);
  const double pixel_in_uv =
      2.0 * s.camera.z * std::tan(glm::radians(s.fov_y_deg) / 2.0) / height / (2.0 * s.half_size);
  const double margin = margin_px * pixel_in_uv;
  const double u = (p.x / s.half_size + 1.0) / 2.0, v = (p.y / s.half_size + 1.0) / 2.0;
  if (u < margin || u > 1 - margin || v < margin || v > 1 - margin) return std::nullopt;
  if (std::abs(u - 0.5) < margin || std::abs(v - 0.5) < margin) return std::nullopt;
  const std::size_t row = v >= 0.5 ? 0 : 1, column = u >= 0.5 ? 1 : 0;
  return orm.codes[row * 2 + column];
}

inline OrmExpectation expected_orm_radiance(const PlaneSetup& s, const OrmPlane& orm, const glm::dvec3& p,
                                            const glm::ivec3& code) {
  const double occlusion = 1.0 + orm.occlusion_strength * (code.x / 255.0 - 1.0);
  const double roughness = orm.roughness_factor * code.y / 255.0, metallic = orm.metallic_factor * code.z / 255.0;
  const double alpha = std::max(roughness * roughness, std::sqrt(2.0 / (1e6 + 2.0)));
  OrmExpectation expected;
  expected.shininess = std::max(0.0, 2.0 / (alpha * alpha) - 2.0);
  const glm::dvec3 specular = glm::mix(glm::dvec3(0.04), s.color, metallic) * (1.0 - roughness);
  const glm::dvec3 normal{0, 0, 1};
  const glm::dvec3 to_light = glm::normalize(s.light - p), to_camera = glm::normalize(s.camera - p);
  const double diffuse = std::max(0.0, glm::dot(normal, to_light));
  const double lobe =
      diffuse > 0.0 ? std::pow(std::max(0.0, glm::dot(to_camera, glm::reflect(-to_light, normal))), expected.shininess)
                    : 0.0;
  const double distance = glm::length(s.light - p);
  const double attenuation = 1.0 / (1.0 + s.attenuation * distance * distance);
  expected.highlight = attenuation * lobe * specular * s.intensities;
  expected.radiance = s.ambient * occlusion * s.color * s.intensities +
                      attenuation * diffuse * s.color * s.intensities + expected.highlight;
  return expected;
}

// The analytic plane with a constant normal texture (glTF's convention: UV origin at the image's top-left, green up
// the image): every texel stores one tangent-space normal, so the whole plane lights as if its normal were
// T m.x s + B m.y s + N m.z, normalized, with T = +x (dp/du of make_plane's UVs), N = +z and B = -y, the side up the
// image (make_plane's v runs along +y, so up the image is -v). A file tangent (1, 0, 0, w) gives B = w y instead.
struct NormalMappedPlane {
  glm::ivec3 code{221, 167, 208};  // about 35 degrees from N, 60 degrees round from T
  double scale = 1.0;
  std::optional<double> tangent_w;  // the mesh's TANGENT (1, 0, 0, w); none: the frame from derivatives
  bool mirrored_u = false;          // UVs mirrored in u (a texture transform u -> 1 - u): T = -x from derivatives
  // The plane turned 180 degrees about y, so the camera sees its back, double-sided with glTF's flipped back
  // normals: the front's mapped normal, now T = -x, B = -y, N = -z, reversed.
  bool back_face = false;
};

inline Scene normal_mapped_plane_scene(const PlaneSetup& s, const NormalMappedPlane& plane, int width, int height,
                                       std::vector<unsigned char> png) {
  Scene scene = plane_scene(s, width, height);
  add_nearest_data_texture(scene, "normal", std::move(png), false);
  Material& material = scene.materials[0];
  material.normal_texture = TextureBinding{0, 0, glm::dmat3(1.0)};
  if (plane.mirrored_u) material.normal_texture->uv_transform = glm::dmat3(-1, 0, 0, 0, 1, 0, 1, 0, 1);
  if (plane.back_face) {
    material.double_sided = true;
    material.flip_back_face_normals = true;
    scene.instances[0].world = compose_transform({0, 0, 0}, {0, 1, 0}, 180, {s.half_size, s.half_size, 1});
  }
  material.normal_scale = plane.scale;
  if (plane.tangent_w) {
    scene.meshes[0].tangents.assign(scene.meshes[0].vertices.size(),
                                    glm::vec4(1.0f, 0.0f, 0.0f, static_cast<float>(*plane.tangent_w)));
  }
  return scene;
}

// The texel as the linear value whose sRGB encoding is its code (for a linear-to-sRGB PNG writer).
inline glm::dvec4 normal_texel_value(const NormalMappedPlane& plane) {
  const auto decode = [](int code) {
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  return {decode(plane.code.x), decode(plane.code.y), decode(plane.code.z), 1.0};
}

// The unit normal the plane lights with, from the texel's code as glTF defines it (2 code / 255 - 1).
inline glm::dvec3 mapped_plane_normal(const NormalMappedPlane& plane) {
  const glm::dvec3 m = glm::dvec3(plane.code) / 255.0 * 2.0 - 1.0;
  const glm::dvec3 bitangent = plane.tangent_w ? glm::dvec3(0, *plane.tangent_w, 0) : glm::dvec3(0, -1, 0);
  const glm::dvec3 tangent(plane.mirrored_u && !plane.tangent_w ? -1 : 1, 0, 0);
  const glm::dvec3 front =
      glm::normalize(tangent * (m.x * plane.scale) + bitangent * (m.y * plane.scale) + glm::dvec3(0, 0, 1) * m.z);
  // Turned about y: x and z change sign, and the back face lights with the result reversed.
  return plane.back_face ? -glm::dvec3(-front.x, front.y, -front.z) : front;
}

struct PhongExpectation {
  glm::dvec3 radiance{0.0};
  glm::dvec3 highlight{0.0};  // the specular part of `radiance`
};

// The Phong model at `p` on the plane with normal `normal`.
inline PhongExpectation expected_radiance_with_normal(const PlaneSetup& s, const glm::dvec3& p,
                                                      const glm::dvec3& normal) {
  const glm::dvec3 to_light = glm::normalize(s.light - p), to_camera = glm::normalize(s.camera - p);
  const double diffuse = std::max(0.0, glm::dot(normal, to_light));
  const double lobe =
      diffuse > 0.0 ? std::pow(std::max(0.0, glm::dot(to_camera, glm::reflect(-to_light, normal))), s.shininess) : 0.0;
  const double distance = glm::length(s.light - p);
  const double attenuation = 1.0 / (1.0 + s.attenuation * distance * distance);
  PhongExpectation expected;
  expected.highlight = attenuation * lobe * s.specular * s.intensities;
  expected.radiance =
      s.ambient * s.color * s.intensities + attenuation * diffuse * s.color * s.intensities + expected.highlight;
  return expected;
}

}  // namespace glint
