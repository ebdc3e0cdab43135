#pragma once
// Helpers of the stability suite: renders checked for NaN/Inf, 8-bit sRGB "levels", a float-EXR round trip,
// and a double-precision evaluation of the Phong model (docs/dev/shading.md, "The Phong model": ambient + attenuation x
// (diffuse + specular)) that shares no code with the renderer or its shaders.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/image/color.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/scene.h"
#include "renderer/scene/scene_validate.h"
#include "tests/render/feature_scenes.h"
#include "tests/render/test_support.h"

namespace glint::stability {

using test::add_instance;
using test::add_material;
using test::add_mesh;
using test::exact_settings;
using test::scaling;
using test::shared_renderer;
using test::square_view;
using test::translation;

// The scene's first light (the validator's messages point at /lights/0): a point light, or a directional one
// travelling along `direction`. The returned reference is for the few cases that also set intensities.
inline Light& add_point_light(Scene& scene, const glm::dvec3& position, double attenuation, double ambient) {
  Light& light = scene.lights.emplace_back();
  light.position = position;
  light.attenuation = attenuation;
  light.ambient_coefficient = ambient;
  light.source_path = "/lights/0";
  return light;
}

inline Light& add_directional_light(Scene& scene, const glm::dvec3& direction, double ambient) {
  Light& light = scene.lights.emplace_back();
  light.type = LightType::directional;
  light.direction = direction;
  light.ambient_coefficient = ambient;
  light.source_path = "/lights/0";
  return light;
}

// The number of pixels with a NaN or infinite channel, all four channels counted.
inline int non_finite_pixels(const Image& image) {
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]))) ++count;
    }
  }
  return count;
}

// Every case renders through here: the scene must pass the validator first (the renderer may assume what it
// checks), and no pixel of the frame may be NaN or infinite, whatever else the case expects.
inline Image render_checked(const Scene& scene, const RenderSettings& settings = exact_settings()) {
  validate_scene(scene);
  Image image = shared_renderer().render(scene, settings);
  EXPECT_EQ(non_finite_pixels(image), 0) << scene.file << ": NaN or Inf in the frame";
  return image;
}

// The frame written as a float32 EXR and read back: the representative cases check the file, not only the
// readback, and the round trip itself must be exact.
inline Image through_float_exr(const Image& image) {
  const TempFolder folder;
  const std::filesystem::path file = folder.path() / "frame.exr";
  EncodeOptions options;
  options.exr_type = ExrType::float32;
  write_image(image, file, ImageFormat::exr, options);
  Image read = read_image(file);
  EXPECT_EQ(read.width, image.width);
  EXPECT_EQ(read.height, image.height);
  EXPECT_TRUE(read.rgba.size() == image.rgba.size() &&
              std::memcmp(read.rgba.data(), image.rgba.data(), image.rgba.size() * sizeof(float)) == 0)
      << "a float32 EXR must hold the frame bit for bit";
  EXPECT_EQ(non_finite_pixels(read), 0);
  return read;
}

// One 8-bit sRGB level is the unit of "looks the same": values are sRGB-encoded, clamped to [0,1], x 255.
inline double level(double linear) {
  return srgb_encode(std::clamp(linear, 0.0, 1.0)) * 255.0;
}

struct ImageDifference {
  double max_levels = 0.0;
  int coverage_changes = 0;  // pixels that are background in one image and not in the other
  int worst_x = -1, worst_y = -1;
};

inline bool is_background(const float* p, const glm::dvec4& background) {
  return p[0] == static_cast<float>(background.x) && p[1] == static_cast<float>(background.y) &&
         p[2] == static_cast<float>(background.z);
}

// `b` against `a`; with `mirror_b` the columns of b are read right to left.
inline ImageDifference compare_levels(const Image& a, const Image& b, const glm::dvec4& background,
                                      bool mirror_b = false) {
  ImageDifference difference;
  if (a.width != b.width || a.height != b.height) {
    ADD_FAILURE() << "the images differ in size";
    difference.max_levels = 255;
    return difference;
  }
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const float* p = a.pixel(x, y);
      const float* q = b.pixel(mirror_b ? b.width - 1 - x : x, y);
      if (is_background(p, background) != is_background(q, background)) ++difference.coverage_changes;
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(level(p[c]) - level(q[c]));
        if (d > difference.max_levels) {
          difference.max_levels = d;
          difference.worst_x = x;
          difference.worst_y = y;
        }
      }
    }
  }
  return difference;
}

// The camera ray through the centre of pixel (x, y), top row 0, built from the Camera fields directly.
struct Ray {
  glm::dvec3 origin, direction;
};

inline Ray pixel_ray(const Camera& camera, int width, int height, int x, int y) {
  glm::dvec3 forward{0, 0, -1}, right{1, 0, 0}, up{0, 1, 0};
  if (camera.look_at) {
    forward = glm::normalize(*camera.look_at - camera.position);
    right = glm::normalize(glm::cross(forward, camera.up));
    up = glm::cross(right, forward);
  } else if (camera.yaw_deg != 0.0 || camera.pitch_deg != 0.0) {
    ADD_FAILURE() << "pixel_ray handles look_at cameras and unrotated ones only";
  }
  const double aspect = static_cast<double>(width) / height;
  const double sx = 2.0 * (x + 0.5) / width - 1.0;
  const double sy = 1.0 - 2.0 * (y + 0.5) / height;
  if (camera.projection == Projection::orthographic) {
    const double half = camera.ortho_height / 2.0;
    return {camera.position + right * (sx * half * aspect) + up * (sy * half), forward};
  }
  const double t = std::tan(camera.fov_y_deg * 3.14159265358979323846 / 360.0);
  return {camera.position, glm::normalize(forward + right * (sx * t * aspect) + up * (sy * t))};
}

// Where the ray meets the plane through `point` with normal `normal` (nothing when parallel or behind).
inline std::optional<glm::dvec3> hit_plane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal) {
  const double denominator = glm::dot(ray.direction, normal);
  if (denominator == 0.0) return std::nullopt;
  const double t = glm::dot(point - ray.origin, normal) / denominator;
  if (!(t > 0.0)) return std::nullopt;
  return ray.origin + t * ray.direction;
}

// The Phong model in double at the surface point p with unit normal n, seen along `to_camera` (unit), for the
// scene's point and directional lights: sum of a C L s_a + att (max(0, N.L) C + [N.L > 0] max(0, V.R)^s S) L,
// x^0 = 1 where lit, att = 1 / (1 + k d^2) for point lights.
inline glm::dvec3 spec_radiance(const Scene& scene, const Material& material, const glm::dvec3& p, const glm::dvec3& n,
                                const glm::dvec3& to_camera) {
  glm::dvec3 total(0.0);
  for (const Light& light : scene.lights) {
    const double a = material.ambient_coefficient.value_or(light.ambient_coefficient);
    total += a * light.ambient_scale * material.color * light.intensities;
    glm::dvec3 to_light;
    double attenuation = 1.0;
    if (light.type == LightType::directional) {
      to_light = glm::normalize(-light.direction);
    } else if (light.type == LightType::point) {
      const glm::dvec3 d = light.position - p;
      const double distance = glm::length(d);
      if (!(distance > 0.0)) continue;  // on the surface point itself: ambient only
      to_light = d / distance;
      attenuation = 1.0 / (1.0 + light.attenuation * distance * distance);
    } else {
      ADD_FAILURE() << "spec_radiance: spot lights are not modelled here";
      continue;
    }
    const double diffuse = std::max(0.0, glm::dot(n, to_light));
    if (!(diffuse > 0.0)) continue;
    double lobe = 1.0;
    if (material.shininess != 0.0) {
      const glm::dvec3 reflected = glm::reflect(-to_light, n);
      lobe = std::pow(std::max(0.0, glm::dot(to_camera, reflected)), material.shininess);
    }
    total += attenuation * (diffuse * material.color + lobe * material.specular_color) * light.intensities;
  }
  return total;
}

inline glm::dvec3 to_camera_at(const Camera& camera, const Ray& ray, const glm::dvec3& p) {
  if (camera.projection == Projection::orthographic) return -ray.direction;
  return glm::normalize(camera.position - p);
}

}  // namespace glint::stability
