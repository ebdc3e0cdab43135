#include "renderer/reference/reference_renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <system_error>
#include <thread>

#include "renderer/base/stopwatch.h"
#include "renderer/base/threads.h"
#include "renderer/reference/bvh.h"
#include "renderer/reference/texture_sampler.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/phong_mapping.h"
#include "renderer/shading/pass_samples.h"
#include "renderer/shading/texture_decode.h"
#include "renderer/shading/view_space.h"

namespace glint {
namespace {

using reference::Bvh;
using reference::BvhTriangle;
using reference::Hit;
using reference::Ray;
using reference::TextureSampler;

// The largest value a sample holds, as the GL engine's fragments (shaders/common.glsl, largest_output): the two
// engines saturate at the same place.
constexpr double largest_output = static_cast<double>(std::numeric_limits<float>::max()) / 16.0;

// One instance as the rays see it: its vertices in view space and what its material samples.
struct ReferenceDraw {
  const Mesh* mesh = nullptr;
  const Material* material = nullptr;
  std::size_t instance = 0;                        // index into Scene::instances
  std::size_t material_index = 0, mesh_index = 0;  // into Scene::materials and Scene::meshes
  std::vector<glm::dvec3> positions;               // per vertex, in view space
  std::vector<glm::dvec3> normals;                 // per vertex: the normal matrix times the vertex normal (not unit)
  bool mirrored = false;                           // det(model-view) < 0: the GL flips its front face
  bool flattened = false;  // scene/camera.h, flattens: back faces light with the normal reversed
  const TextureSampler* base = nullptr;
  const TextureSampler* emissive = nullptr;
  const TextureSampler* metallic_roughness = nullptr;
  const TextureSampler* occlusion = nullptr;
  const TextureSampler* normal = nullptr;
  // With a normal texture and the mesh's tangents: per vertex, in view space, the tangent and w (N x T), each moved
  // by the model-view matrix as the vectors along the surface they are.
  std::vector<glm::dvec3> tangents, bitangent_sides;
  // Which side of +v the normal texture's green channel points to: -1 for glTF's UVs (green up the image, whose top
  // row is v = 0), +1 for a texture whose UV origin is its bottom-left corner.
  double normal_v_side = -1.0;
};

// Where a triangle of the BVH comes from.
struct TriangleSource {
  std::uint32_t draw = 0;
  std::uint32_t first_corner = 0;  // the triangle's corners are first_corner .. first_corner + 2
};

// How a ray's origin and direction change per sample step along the image's x and y axes: the footprint that
// texture lookups take their level of detail from.
struct RayDifferentials {
  glm::dvec3 origin_dx{0.0}, origin_dy{0.0}, direction_dx{0.0}, direction_dy{0.0};
};

// What the surface is at a hit: everything shading reads.
struct SurfacePoint {
  glm::dvec3 position{0.0};
  glm::dvec3 interpolated_normal{0.0};
  glm::dvec3 face_normal{0.0};  // the geometric normal, oriented towards the camera
  glm::dvec4 color{1.0};        // straight linear RGBA: base colour x texture x vertex colour
  glm::dvec3 emitted{0.0};
  bool front_facing = true;
  bool flip_back_normal = false;  // a double-sided back face lights with the normal reversed (glTF, or flattened)
  // The Phong values to light with: the material's, or mapped from its metallic-roughness texture here; and the
  // ambient occlusion factor (1, or from its occlusion texture).
  glm::dvec3 specular_color{0.0};
  double shininess = 0.0;
  double occlusion = 1.0;
  // A normal texture's texel (0.5 + 0.5 n) and the tangent frame to read it in: dp/du (the file's tangent where the
  // mesh has them), and a vector on the bitangent's side; `mapped` says whether there is a normal texture.
  bool mapped = false;
  glm::dvec3 normal_texel{0.5, 0.5, 1.0};
  glm::dvec3 along_u{0.0}, bitangent_side{0.0};
  glm::dvec2 uv0{0.0};  // TEXCOORD_0 as the mesh has it (the uv pass)
};

// Writes the unit vector of v and returns true, or false when v has no usable direction (zero, NaN or Inf).
bool safe_normalize(const glm::dvec3& v, glm::dvec3& unit) {
  const double largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(largest > 1e-300) || std::isinf(largest)) {
    unit = glm::dvec3(0.0);
    return false;
  }
  const glm::dvec3 scaled = v / largest;
  unit = scaled / std::sqrt(glm::dot(scaled, scaled));
  return true;
}

// max(0, R.V)^s for unit R and V, x^0 := 1: the same evaluation as shaders/phong.frag's specular_lobe, in double.
double specular_lobe(const glm::dvec3& reflected, const glm::dvec3& to_camera, double shininess) {
  if (shininess == 0.0) return 1.0;
  const glm::dvec3 difference = reflected - to_camera;
  const double one_minus_cos = 0.5 * glm::dot(difference, difference);
  if (one_minus_cos >= 1.0) return 0.0;
  return std::exp(shininess * std::log1p(-one_minus_cos));
}

class Tracer {
 public:
  Tracer(const Scene& scene, const RenderSettings& settings, ReferenceStats& stats);
  // The premultiplied linear RGBA of pixel (x, y), y counted from the top as the image stores it.
  // `albedo_coverage`, where given, gets the pixel's albedo and coverage, filtered as its colour is.
  glm::dvec4 pixel(int x, int y, ReferenceSurface& first, glm::dvec4* albedo_coverage = nullptr) const;
  // The pixel's surface for the unfiltered passes (shading/pass_samples.h), at its pass sample.
  PassSample pass_sample(int x, int y) const;
  const FrameCamera& camera() const { return camera_; }

 private:
  // Window coordinates: GL's, y up. `albedo_coverage`, where given, gets the sample's (premultiplied, composited as
  // the colour is).
  glm::dvec4 sample(double window_x, double window_y, ReferenceSurface* first,
                    glm::dvec4* albedo_coverage = nullptr) const;
  glm::dvec3 shading_normal(const SurfacePoint& point, const Material& material) const;
  Ray camera_ray(double window_x, double window_y, RayDifferentials& differentials) const;
  SurfacePoint surface(const Ray& ray, const RayDifferentials& differentials, const Hit& hit) const;
  glm::dvec3 shade(const SurfacePoint& point, const Material& material) const;

  int width_ = 0, height_ = 0;
  int samples_ = 1;
  bool jitter_ = false;
  glm::dvec2 pass_sample_offset_{0.5, 0.5};
  FrameCamera camera_;
  std::vector<ViewSpaceLight> lights_;
  std::vector<std::unique_ptr<TextureSampler>> samplers_;  // per Scene::textures; null where nothing samples it
  std::vector<ReferenceDraw> draws_;
  std::vector<TriangleSource> sources_;
  std::unique_ptr<Bvh> bvh_;
  glm::dvec4 background_{0.0};  // premultiplied
};

Tracer::Tracer(const Scene& scene, const RenderSettings& settings, ReferenceStats& stats) {
  const FrameSettings& frame = settings.frame;
  const glm::ivec2 size = frame_size(scene.image, frame);
  width_ = size.x;
  height_ = size.y;
  samples_ = frame.reference_samples;
  jitter_ = frame.reference_jitter;
  pass_sample_offset_ = frame.pass_sample_offset.value_or(glm::dvec2(0.5));
  camera_ = frame_camera(scene, settings.camera, static_cast<double>(width_) / height_);
  lights_ = view_space_lights(scene, camera_.view, camera_.unit);

  const glm::dvec4 straight = frame.background.value_or(scene.image.background);
  const double alpha = frame.transparent ? 0.0 : straight.w;
  background_ = glm::dvec4(glm::min(glm::dvec3(straight) * alpha, glm::dvec3(largest_output)), alpha);

  // Each sampled texture decoded once, with its chain where its sampler has mipmaps.
  samplers_.resize(scene.textures.size());
  const auto sampler_for = [&](std::size_t index) {
    if (!samplers_[index]) {
      const Texture& texture = scene.textures.at(index);
      // Anisotropic filtering is left to the implementation by the GL specification: the reference samples it as
      // trilinear, and its many samples per pixel integrate the footprint instead (docs/dev/reference.md, "Textures").
      const Sampler sampler = effective_sampler(texture.sampler, frame.texture_filter);
      samplers_[index] = std::make_unique<TextureSampler>(decode_texture_levels(scene, texture, sampler.mipmaps),
                                                          sampler, frame.texture_lod_bias, texture.srgb);
    }
    return samplers_[index].get();
  };

  std::vector<BvhTriangle> triangles;
  std::map<std::size_t, bool> warned;
  for (std::size_t instance_index = 0; instance_index < scene.instances.size(); ++instance_index) {
    const Instance& instance = scene.instances[instance_index];
    const Mesh& mesh = scene.meshes.at(instance.mesh);
    if (mesh.mode != PrimitiveMode::triangles) {
      if (!warned[instance.mesh]) {
        stats.warnings.push_back(fmt::format("{}: {}: the reference engine leaves out {}, which have no area",
                                             scene.file, mesh.source_path,
                                             mesh.mode == PrimitiveMode::points ? "points" : "lines"));
      }
      warned[instance.mesh] = true;
      continue;
    }
    const Material& material = scene.materials.at(instance.material);
    ReferenceDraw draw;
    draw.mesh = &mesh;
    draw.material = &material;
    draw.instance = instance_index;
    draw.material_index = instance.material;
    draw.mesh_index = instance.mesh;
    const glm::dmat4 model_view = camera_.view * instance.world;  // in double, as the GL engine composes it
    const glm::dmat3 normals = normal_matrix(glm::dmat3(model_view));
    draw.mirrored = glm::determinant(glm::dmat3(model_view)) < 0.0;
    draw.flattened = flattens(instance.world);
    draw.positions.reserve(mesh.vertices.size());
    draw.normals.reserve(mesh.vertices.size());
    for (const Vertex& vertex : mesh.vertices) {
      draw.positions.emplace_back(model_view * glm::dvec4(glm::dvec3(vertex.position), 1.0));
      draw.normals.push_back(normals * glm::dvec3(vertex.normal));
    }
    if (material.texture) draw.base = sampler_for(*material.texture);
    // A black emissive colour adds nothing, so its texture is never read (as the GL engine's shader key decides).
    if (material.emissive_texture && material.emissive != glm::dvec3(0.0))
      draw.emissive = sampler_for(material.emissive_texture->texture);
    if (material.metallic_roughness_texture)
      draw.metallic_roughness = sampler_for(material.metallic_roughness_texture->texture);
    if (material.occlusion_texture && material.occlusion_strength > 0.0)
      draw.occlusion = sampler_for(material.occlusion_texture->texture);
    if (material.normal_texture && mesh.has_normals) {
      draw.normal = sampler_for(material.normal_texture->texture);
      draw.normal_v_side = scene.textures.at(material.normal_texture->texture).uv_origin_bottom_left ? 1.0 : -1.0;
      const glm::dmat3 along(model_view);
      for (std::size_t v = 0; v < mesh.tangents.size(); ++v) {
        const glm::dvec4 tangent(mesh.tangents[v]);
        draw.tangents.push_back(along * glm::dvec3(tangent));
        draw.bitangent_sides.push_back(
            along * (tangent.w * glm::cross(glm::dvec3(mesh.vertices[v].normal), glm::dvec3(tangent))));
      }
    }
    const auto draw_index = static_cast<std::uint32_t>(draws_.size());
    const std::size_t corners = mesh.corner_count() / 3 * 3;
    for (std::size_t corner = 0; corner < corners; corner += 3) {
      const auto vertex = [&](std::size_t c) { return draw.positions[mesh.indices.empty() ? c : mesh.indices[c]]; };
      triangles.push_back({vertex(corner), vertex(corner + 1), vertex(corner + 2)});
      sources_.push_back({draw_index, static_cast<std::uint32_t>(corner)});
    }
    draws_.push_back(std::move(draw));
  }
  stats.triangles = triangles.size();
  bvh_ = std::make_unique<Bvh>(std::move(triangles));
}

// A ray through window point (x, y): from the eye (perspective) or from the near plane's point (orthographic),
// in view space, with t = -z_view for a perspective ray, so [near, far] is exactly the GL's clip range.
Ray Tracer::camera_ray(double window_x, double window_y, RayDifferentials& differentials) const {
  const Camera& camera = camera_.camera;
  const double ndc_x = 2.0 * window_x / width_ - 1.0;
  const double ndc_y = 2.0 * window_y / height_ - 1.0;
  // Per sample step: one sub-pixel, 1/S of a pixel.
  const double step_x = 2.0 / (static_cast<double>(width_) * samples_);
  const double step_y = 2.0 / (static_cast<double>(height_) * samples_);
  Ray ray;
  ray.t_min = camera.near_plane;
  ray.t_max = camera.far_plane;
  if (camera.projection == Projection::orthographic) {
    const double half_height = camera.ortho_height / 2.0;
    const double half_width = half_height * camera_.aspect;
    ray.origin = {ndc_x * half_width, ndc_y * half_height, 0.0};
    ray.direction = {0.0, 0.0, -1.0};
    differentials.origin_dx = {step_x * half_width, 0.0, 0.0};
    differentials.origin_dy = {0.0, step_y * half_height, 0.0};
  } else {
    const double tan_half = std::tan(glm::radians(camera.fov_y_deg) / 2.0);
    ray.origin = glm::dvec3(0.0);
    ray.direction = {ndc_x * tan_half * camera_.aspect, ndc_y * tan_half, -1.0};
    differentials.direction_dx = {step_x * tan_half * camera_.aspect, 0.0, 0.0};
    differentials.direction_dy = {0.0, step_y * tan_half, 0.0};
  }
  return ray;
}

SurfacePoint Tracer::surface(const Ray& ray, const RayDifferentials& differentials, const Hit& hit) const {
  const TriangleSource& source = sources_[hit.triangle];
  const ReferenceDraw& draw = draws_[source.draw];
  const Mesh& mesh = *draw.mesh;
  const Material& material = *draw.material;
  std::size_t vertex[3];
  for (int k = 0; k < 3; ++k) {
    const std::size_t corner = source.first_corner + static_cast<std::size_t>(k);
    vertex[k] = mesh.indices.empty() ? corner : mesh.indices[corner];
  }
  const double weight[3] = {1.0 - hit.b1 - hit.b2, hit.b1, hit.b2};
  SurfacePoint point;
  point.position = ray.origin + hit.t * ray.direction;
  point.front_facing = hit.front_facing != draw.mirrored;
  point.flip_back_normal = draw.material->double_sided && (draw.material->flip_back_face_normals || draw.flattened);
  for (int k = 0; k < 3; ++k) point.interpolated_normal += weight[k] * draw.normals[vertex[k]];

  const glm::dvec3 p0 = draw.positions[vertex[0]];
  const glm::dvec3 e1 = draw.positions[vertex[1]] - p0;
  const glm::dvec3 e2 = draw.positions[vertex[2]] - p0;
  const glm::dvec3 normal = glm::cross(e1, e2);
  const glm::dvec3 to_eye =
      camera_.camera.projection == Projection::orthographic ? glm::dvec3(0, 0, 1) : -point.position;
  point.face_normal = glm::dot(normal, to_eye) < 0.0 ? -normal : normal;

  // Barycentric derivatives per sample step, from the ray differentials: where the neighbouring rays meet the
  // triangle's plane (the exact form of what the GL's screen-space derivatives approximate).
  const double area2 = glm::dot(normal, normal);
  const glm::dvec3 dual1 = glm::cross(e2, normal) / area2;
  const glm::dvec3 dual2 = glm::cross(normal, e1) / area2;
  const double facing = glm::dot(normal, ray.direction);
  const auto barycentric_step = [&](const glm::dvec3& origin_step, const glm::dvec3& direction_step) {
    const glm::dvec3 moved = origin_step + hit.t * direction_step;
    const double dt = -glm::dot(normal, moved) / facing;
    const glm::dvec3 dp = moved + dt * ray.direction;
    return glm::dvec2(glm::dot(dp, dual1), glm::dot(dp, dual2));
  };
  const glm::dvec2 db_dx = barycentric_step(differentials.origin_dx, differentials.direction_dx);
  const glm::dvec2 db_dy = barycentric_step(differentials.origin_dy, differentials.direction_dy);

  // A texture lookup: the UV set's interpolated coordinates and their derivatives, through KHR_texture_transform's
  // matrix (affine, so transforming the interpolated value equals interpolating the transformed ones).
  const auto lookup = [&](const TextureSampler& sampler, int uv_set, const glm::dmat3& transform) {
    glm::dvec2 uv_at[3];
    for (int k = 0; k < 3; ++k) {
      const Vertex& v = mesh.vertices[vertex[k]];
      uv_at[k] = glm::dvec2(uv_set == 1 ? v.uv1 : v.uv);
    }
    const glm::dvec2 uv = weight[0] * uv_at[0] + weight[1] * uv_at[1] + weight[2] * uv_at[2];
    const glm::dvec2 du1 = uv_at[1] - uv_at[0], du2 = uv_at[2] - uv_at[0];
    const glm::dmat2 linear{glm::dvec2(transform[0]), glm::dvec2(transform[1])};
    const glm::dvec2 transformed = glm::dvec2(transform * glm::dvec3(uv, 1.0));
    return sampler.sample(transformed, linear * (db_dx.x * du1 + db_dx.y * du2),
                          linear * (db_dy.x * du1 + db_dy.y * du2));
  };
  for (int k = 0; k < 3; ++k) point.uv0 += weight[k] * glm::dvec2(mesh.vertices[vertex[k]].uv);
  point.color = glm::dvec4(material.color, material.alpha);
  if (draw.base) point.color *= lookup(*draw.base, material.texture_uv_set, material.texture_uv_transform);
  if (mesh.has_vertex_colors) {
    glm::dvec4 color(0.0);
    for (int k = 0; k < 3; ++k) color += weight[k] * glm::dvec4(mesh.vertices[vertex[k]].color);
    point.color *= color;
  }
  point.emitted = material.emissive;
  if (draw.emissive) {
    const TextureBinding& binding = *material.emissive_texture;
    point.emitted *= glm::dvec3(lookup(*draw.emissive, binding.uv_set, binding.uv_transform));
  }
  point.specular_color = material.specular_color;
  point.shininess = material.shininess;
  if (draw.metallic_roughness) {
    // The constant factors' mapping (scene/phong_mapping.h) on the factors times the texture's B and G.
    const TextureBinding& binding = *material.metallic_roughness_texture;
    const glm::dvec4 texel = lookup(*draw.metallic_roughness, binding.uv_set, binding.uv_transform);
    const double metallic = std::clamp(material.metallic_factor * texel.z, 0.0, 1.0);
    const double roughness = std::clamp(material.roughness_factor * texel.y, 0.0, 1.0);
    point.specular_color = specular_from_pbr(material.color, metallic, roughness);
    point.shininess = shininess_from_roughness(roughness);
  }
  if (draw.normal) {
    const TextureBinding& binding = *material.normal_texture;
    point.mapped = true;
    point.normal_texel = glm::dvec3(lookup(*draw.normal, binding.uv_set, binding.uv_transform));
    if (!draw.tangents.empty()) {
      for (int k = 0; k < 3; ++k) {
        point.along_u += weight[k] * draw.tangents[vertex[k]];
        point.bitangent_side += weight[k] * draw.bitangent_sides[vertex[k]];
      }
    } else {
      // The triangle's own dp/du and dp/dv, from its corners' transformed UVs (what the GL's derivatives estimate).
      glm::dvec2 uv_at[3];
      for (int k = 0; k < 3; ++k) {
        const Vertex& v = mesh.vertices[vertex[k]];
        uv_at[k] = glm::dvec2(binding.uv_transform * glm::dvec3(glm::dvec2(binding.uv_set == 1 ? v.uv1 : v.uv), 1.0));
      }
      const glm::dvec2 duv1 = uv_at[1] - uv_at[0], duv2 = uv_at[2] - uv_at[0];
      const double determinant = duv1.x * duv2.y - duv2.x * duv1.y;
      if (determinant != 0.0) {
        point.along_u = (e1 * duv2.y - e2 * duv1.y) / determinant;
        point.bitangent_side = draw.normal_v_side * (e2 * duv1.x - e1 * duv2.x) / determinant;
      }
    }
  }
  if (draw.occlusion) {
    const TextureBinding& binding = *material.occlusion_texture;
    point.occlusion =
        1.0 + material.occlusion_strength * (lookup(*draw.occlusion, binding.uv_set, binding.uv_transform).x - 1.0);
  }
  return point;
}

// a C L, the material's coefficient where it replaces the lights' (extras.glint.phong), times the light's ambient
// scale and the surface's occlusion.
glm::dvec3 ambient_term(const ViewSpaceLight& light, const glm::dvec3& color, const Material& material,
                        const SurfacePoint& point) {
  const double coefficient = material.ambient_coefficient.value_or(light.ambient_coefficient);
  return coefficient * light.ambient_scale * point.occlusion * color * light.intensities;
}

// A spot light's factor at `cosine` from its axis: glTF's smooth falloff (KHR_lights_punctual) where the light has
// one, else the tutorial's hard edge.
double spot_cone_factor(const ViewSpaceLight& light, double cosine) {
  if (light.cone_falloff_scale > 0.0) {
    const double falloff = std::clamp((cosine - light.cos_cone) * light.cone_falloff_scale, 0.0, 1.0);
    return falloff * falloff;
  }
  return cosine >= light.cos_cone ? 1.0 : 0.0;
}

// One light's contribution; distance_factor (attenuation, 0 outside a spot's cone) scales diffuse and specular only.
glm::dvec3 light_term(const ViewSpaceLight& light, const glm::dvec3& to_light, double distance_factor,
                      const glm::dvec3& normal, const glm::dvec3& to_camera, const glm::dvec3& color,
                      const Material& material, const SurfacePoint& point) {
  const glm::dvec3 ambient = ambient_term(light, color, material, point);
  const double diffuse_coefficient = std::max(0.0, glm::dot(normal, to_light));
  if (!(diffuse_coefficient > 0.0)) return ambient;
  const glm::dvec3 lit =
      diffuse_coefficient * color +
      specular_lobe(glm::reflect(-to_light, normal), to_camera, point.shininess) * point.specular_color;
  return ambient + distance_factor * lit * light.intensities;
}

// A normal texture's normal about the unit `normal` (docs/dev/shading.md, "Normal maps"), as the GL engine's
// mapped_normal takes it: the tangent made orthogonal to the normal, the bitangent normal x tangent on the side of
// the file's bitangent or of the UVs' (up the image), the texel's x and y times `scale`.
glm::dvec3 mapped_normal(const SurfacePoint& point, const glm::dvec3& normal, double scale) {
  glm::dvec3 tangent;
  if (!safe_normalize(point.along_u - normal * glm::dot(normal, point.along_u), tangent)) return normal;
  glm::dvec3 bitangent = glm::cross(normal, tangent);
  if (glm::dot(bitangent, point.bitangent_side) < 0.0) bitangent = -bitangent;
  const glm::dvec3 m = point.normal_texel * 2.0 - 1.0;
  glm::dvec3 mapped;
  if (!safe_normalize(tangent * (m.x * scale) + bitangent * (m.y * scale) + normal * m.z, mapped)) return normal;
  return mapped;
}

// docs/dev/shading.md, "The Phong model": the sum over lights plus emissive, with the GL engine's fallbacks (a zero
// normal lights with the face normal, a light on the surface adds its ambient term only).
glm::dvec3 Tracer::shading_normal(const SurfacePoint& point, const Material& material) const {
  glm::dvec3 normal;
  if (safe_normalize(point.interpolated_normal, normal)) {
    if (point.mapped) normal = mapped_normal(point, normal, material.normal_scale);
    if (!point.front_facing && point.flip_back_normal) normal = -normal;
  } else if (!safe_normalize(point.face_normal, normal)) {
    normal = {0.0, 0.0, 1.0};
  }
  return normal;
}

glm::dvec3 Tracer::shade(const SurfacePoint& point, const Material& material) const {
  const glm::dvec3 normal = shading_normal(point, material);
  glm::dvec3 to_camera(0.0, 0.0, 1.0);
  if (camera_.camera.projection != Projection::orthographic && !safe_normalize(-point.position, to_camera))
    to_camera = {0.0, 0.0, 1.0};
  const glm::dvec3 color(point.color);
  glm::dvec3 linear(0.0);
  for (const ViewSpaceLight& light : lights_) {
    if (light.type == LightType::directional) {
      linear += light_term(light, light.direction, 1.0, normal, to_camera, color, material, point);
      continue;
    }
    const glm::dvec3 surface_to_light = light.position - point.position;
    glm::dvec3 to_light;
    if (!safe_normalize(surface_to_light, to_light)) {
      linear += ambient_term(light, color, material, point);  // the light on the surface: ambient only
      continue;
    }
    double factor =
        light.attenuation > 0.0 ? 1.0 / (1.0 + light.attenuation * glm::dot(surface_to_light, surface_to_light)) : 1.0;
    if (light.type == LightType::spot) factor *= spot_cone_factor(light, glm::dot(-to_light, light.direction));
    linear += light_term(light, to_light, factor, normal, to_camera, color, material, point);
  }
  return glm::min(linear + point.emitted, glm::dvec3(largest_output));
}

glm::dvec4 Tracer::sample(double window_x, double window_y, ReferenceSurface* first,
                          glm::dvec4* albedo_coverage) const {
  RayDifferentials differentials;
  const Ray ray = camera_ray(window_x, window_y, differentials);
  // Surfaces along the ray, nearest first: masked ones below their cutoff are passed through, blended ones are
  // kept, and the first opaque one ends the walk.
  std::vector<glm::dvec4> blended;  // straight colour and alpha, nearest first
  std::vector<glm::dvec4> blended_albedo;
  glm::dvec4 behind = background_;
  glm::dvec4 albedo_behind(0.0);  // nothing: no albedo, no coverage
  const auto accept = [&](const Hit& hit) {
    const ReferenceDraw& draw = draws_[sources_[hit.triangle].draw];
    if (!draw.material->double_sided && hit.front_facing == draw.mirrored) return false;  // a culled back face
    return true;
  };
  std::optional<Hit> hit = bvh_->next_hit(ray, nullptr, accept);
  if (hit && first) {
    const BvhTriangle& triangle = bvh_->triangle(hit->triangle);
    first->instance = draws_[sources_[hit->triangle].draw].instance;
    first->face_normal = glm::normalize(glm::cross(triangle.p1 - triangle.p0, triangle.p2 - triangle.p0));
  }
  while (hit) {
    const ReferenceDraw& draw = draws_[sources_[hit->triangle].draw];
    const SurfacePoint point = surface(ray, differentials, *hit);
    const AlphaMode mode = draw.material->alpha_mode;
    if (mode == AlphaMode::mask && point.color.w < draw.material->alpha_cutoff) {
      // discarded
    } else if (mode == AlphaMode::blend) {
      blended.emplace_back(shade(point, *draw.material), point.color.w);
      blended_albedo.push_back(point.color);
    } else {
      behind = glm::dvec4(shade(point, *draw.material), 1.0);
      albedo_behind = glm::dvec4(glm::dvec3(point.color), 1.0);
      break;
    }
    hit = bvh_->next_hit(ray, &*hit, accept);
  }
  // Composited "over", farthest first, in premultiplied colour as the GL's blend equation writes it.
  const auto over = [](const glm::dvec4& layer, const glm::dvec4& under) {
    const double a = layer.w;
    return glm::dvec4(glm::dvec3(layer) * a + glm::dvec3(under) * (1.0 - a), a + under.w * (1.0 - a));
  };
  for (auto layer = blended.rbegin(); layer != blended.rend(); ++layer) behind = over(*layer, behind);
  if (albedo_coverage) {
    for (auto layer = blended_albedo.rbegin(); layer != blended_albedo.rend(); ++layer)
      albedo_behind = over(*layer, albedo_behind);
    *albedo_coverage = albedo_behind;
  }
  return behind;
}

PassSample Tracer::pass_sample(int x, int y) const {
  RayDifferentials differentials;
  const Ray ray = camera_ray(x + pass_sample_offset_.x, (height_ - 1 - y) + pass_sample_offset_.y, differentials);
  const auto accept = [&](const Hit& hit) {
    const ReferenceDraw& draw = draws_[sources_[hit.triangle].draw];
    return draw.material->double_sided || hit.front_facing != draw.mirrored;  // not a culled back face
  };
  PassSample pass;
  // The first surface that is neither discarded by its mask nor blended: blended surfaces hide nothing here.
  for (std::optional<Hit> hit = bvh_->next_hit(ray, nullptr, accept); hit; hit = bvh_->next_hit(ray, &*hit, accept)) {
    const ReferenceDraw& draw = draws_[sources_[hit->triangle].draw];
    const SurfacePoint point = surface(ray, differentials, *hit);
    const AlphaMode mode = draw.material->alpha_mode;
    if (mode == AlphaMode::blend || (mode == AlphaMode::mask && point.color.w < draw.material->alpha_cutoff)) continue;
    pass.covered = true;
    pass.view_position = point.position;
    pass.normal = shading_normal(point, *draw.material);
    safe_normalize(point.face_normal, pass.geometric_normal);
    pass.uv = point.uv0;
    pass.instance_id = static_cast<std::uint32_t>(draw.instance + 1);
    pass.material_id = static_cast<std::uint32_t>(draw.material_index + 1);
    pass.mesh_id = static_cast<std::uint32_t>(draw.mesh_index + 1);
    break;
  }
  return pass;
}

// A fixed hash of the sample's integer coordinates (splitmix64's finaliser), for jitter that is the same on
// every run and every thread count.
double unit_hash(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

glm::dvec4 Tracer::pixel(int x, int y, ReferenceSurface& first, glm::dvec4* albedo_coverage) const {
  const int gl_row = height_ - 1 - y;
  glm::dvec4 sum(0.0), albedo_sum(0.0);
  for (int b = 0; b < samples_; ++b) {
    for (int a = 0; a < samples_; ++a) {
      double offset_x = 0.5, offset_y = 0.5;
      if (jitter_) {
        const std::uint64_t key = (((static_cast<std::uint64_t>(y) * 65536u + static_cast<std::uint64_t>(x)) * 64u +
                                    static_cast<std::uint64_t>(b)) *
                                       64u +
                                   static_cast<std::uint64_t>(a)) *
                                  2u;
        offset_x = unit_hash(key);
        offset_y = unit_hash(key + 1);
      }
      glm::dvec4 albedo(0.0);
      sum += sample(x + (a + offset_x) / samples_, gl_row + (b + offset_y) / samples_,
                    a == 0 && b == 0 ? &first : nullptr, albedo_coverage ? &albedo : nullptr);
      albedo_sum += albedo;
    }
  }
  if (albedo_coverage) *albedo_coverage = albedo_sum / static_cast<double>(samples_ * samples_);
  return sum / static_cast<double>(samples_ * samples_);
}

}  // namespace

ReferenceImage render_reference_exact(const Scene& scene, const RenderSettings& settings, ReferenceStats* stats,
                                      const std::function<void(double)>& progress) {
  ReferenceStats local;
  ReferenceStats& out = stats ? *stats : local;
  const auto build_start = Clock::now();
  const Tracer tracer(scene, settings, out);
  out.build_ms = elapsed_ms(build_start);

  ReferenceImage image;
  const glm::ivec2 size = frame_size(scene.image, settings.frame);
  image.width = size.x;
  image.height = size.y;
  const std::size_t pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  image.pixels.resize(pixels);
  image.surfaces.resize(pixels);
  const double depth_background = settings.frame.depth_background.value_or(std::numeric_limits<double>::infinity());
  image.passes = FramePasses(image.width, image.height, settings.frame.passes, depth_background);
  // Each row writes its own pixels of the passes: the writer holds no state of its own per pixel.
  const PassWriter pass_writer(image.passes, tracer.camera().view, tracer.camera().unit, settings.frame.normal_space,
                               depth_background);
  const unsigned threads = worker_threads(settings.backend.threads);
  std::atomic<int> next_row{0}, rows_done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  const auto trace_start = Clock::now();
  // Rows handed out one at a time: each pixel's value depends on nothing but its coordinates, so the image is the
  // same for every thread count.
  const auto work = [&] {
    try {
      for (int y = next_row++; y < image.height && !failed; y = next_row++) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width);
        for (int x = 0; x < image.width; ++x) {
          const std::size_t i = row + static_cast<std::size_t>(x);
          glm::dvec4 albedo_coverage(0.0);
          image.pixels[i] = tracer.pixel(x, y, image.surfaces[i],
                                         pass_writer.wants_albedo_or_coverage() ? &albedo_coverage : nullptr);
          if (pass_writer.wants_albedo_or_coverage()) pass_writer.write_albedo_coverage(i, albedo_coverage);
          if (pass_writer.wants_samples()) pass_writer.write(i, tracer.pass_sample(x, y));
        }
        ++rows_done;
      }
    } catch (...) {
      if (!failed.exchange(true)) failure = std::current_exception();
    }
  };
  std::vector<std::jthread> workers;  // joined however this scope ends
  workers.reserve(threads);
  for (unsigned i = 0; i < threads; ++i) {
    try {
      workers.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads to be had (a pids limit): the rows go to those that started
    }
  }
  if (workers.empty()) work();
  if (progress) {
    while (rows_done < image.height && !failed) {
      progress(static_cast<double>(rows_done) / image.height);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    progress(1.0);
  }
  for (std::jthread& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
  out.trace_ms = elapsed_ms(trace_start);
  out.width = image.width;
  out.height = image.height;
  out.samples_per_axis = settings.frame.reference_samples;
  out.jittered = settings.frame.reference_jitter;
  out.threads = std::max<unsigned>(1, static_cast<unsigned>(workers.size()));  // those that started
  out.anything_drawn = std::any_of(image.surfaces.begin(), image.surfaces.end(),
                                   [](const ReferenceSurface& s) { return s.instance != ReferenceSurface::none; });
  return image;
}

std::vector<bool> edge_pixels(const ReferenceImage& image, int radius, double crease_degrees) {
  const double crease_cos = std::cos(glm::radians(crease_degrees));
  std::vector<bool> edges(image.pixels.size(), false);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const ReferenceSurface& centre = image.surface_at(x, y);
      bool edge = false;
      for (int dy = -radius; dy <= radius && !edge; ++dy) {
        for (int dx = -radius; dx <= radius && !edge; ++dx) {
          const int nx = std::clamp(x + dx, 0, image.width - 1), ny = std::clamp(y + dy, 0, image.height - 1);
          const ReferenceSurface& other = image.surface_at(nx, ny);
          edge = other.instance != centre.instance || (centre.instance != ReferenceSurface::none &&
                                                       glm::dot(other.face_normal, centre.face_normal) < crease_cos);
        }
      }
      edges[image.index(x, y)] = edge;
    }
  }
  return edges;
}

Image rounded_image(const ReferenceImage& exact) {
  Image image(exact.width, exact.height);
  for (std::size_t i = 0; i < exact.pixels.size(); ++i) {
    for (int c = 0; c < 4; ++c)
      image.rgba[i * 4 + static_cast<std::size_t>(c)] = static_cast<float>(exact.pixels[i][c]);
  }
  return image;
}

Image render_reference(const Scene& scene, const RenderSettings& settings, ReferenceStats* stats,
                       const std::function<void(double)>& progress) {
  return rounded_image(render_reference_exact(scene, settings, stats, progress));
}

}  // namespace glint
