// glint::Renderer on OpenGL 3.3 core (4.5 features where present). The only file that turns a Scene into
// GL calls; every state change goes through gl::State.
#include "renderer/render/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>

#include "renderer/base/errors.h"
#include "renderer/base/stopwatch.h"
#include "renderer/gl/context.h"
#include "renderer/gl/objects.h"
#include "renderer/gl/program.h"
#include "renderer/gl/state.h"
#include "renderer/gl/uniform_blocks.h"
#include "renderer/image/color.h"
#include "renderer/image/resample.h"
#include "renderer/render/covered_pixels.h"
#include "renderer/render/frame_plan.h"
#include "renderer/render/full_screen_draws.h"
#include "renderer/render/gpu_caches.h"
#include "renderer/render/pass_readback.h"
#include "renderer/render/render_target.h"
#include "renderer/render/shader_key.h"
#include "renderer/render/texture_footprint.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/phong_mapping.h"
#include "renderer/shading/pass_samples.h"
#include "renderer/shading/texture_decode.h"
#include "renderer/shading/view_space.h"

namespace glint {
namespace {

// One instanced draw: consecutive instances (in drawing order) of one mesh, material and GL state, whose
// transforms are `count` consecutive InstanceTransforms of the instance buffer from `first`. Prepared per instance,
// then merged with its predecessor where nothing but the transform differs (docs/dev/architecture.md, "Instanced
// draws").
struct Draw {
  const gl::Program* program = nullptr;
  // Under MSAA with point-sampled passes, the program of their single-sample draw (attachments.h); none for a
  // blended draw, which is in no such pass.
  const gl::Program* pass_program = nullptr;
  const GpuMesh* mesh = nullptr;
  gl::PerTextureSlot<BoundTexture> textures;  // by gl::TextureSlot; none (0) where the draw samples nothing there
  std::size_t material = 0;                   // the MaterialBlock in the material buffer: the scene's material index
  bool cull_back_faces = false;
  bool mirrored = false;  // negative determinant: its front faces wind clockwise on screen
  bool blended = false;
  std::size_t first = 0, count = 1;  // the instance transforms drawn
  std::size_t instance = 0;          // before merging: the scene's instance
  double view_depth = 0.0;  // before merging: z of the mesh's box centre in view space (the camera looks down -z)
  PixelRect reached;        // the pixels its samples can cover (covered_pixels.h)

  // Everything but the transform is the same: one instanced draw draws both.
  bool draws_like(const Draw& other) const {
    return program == other.program && mesh == other.mesh && textures == other.textures && material == other.material &&
           cull_back_faces == other.cull_back_faces && mirrored == other.mirrored && blended == other.blended;
  }
};

// Vertices (indices) of one piece of a large draw: 65536 triangles, and a whole number of lines too.
constexpr GLsizei draw_piece_vertices = 3 * 65536;
// Vertices of one piece of an instanced draw of a mesh no larger than a piece: whole instances, up to 2^18
// triangles. Measured (docs/dev/architecture.md, "Instanced draws"): finishing every 65536 triangles of 10^6 cubes cost
// 0.6 s of a 2.6 s draw, finishing never held 1.35 GB of bins.
constexpr GLsizei instanced_piece_vertices = 3 * 262144;

// double -> float for a uniform: values below the smallest normal float become 0 (llvmpipe flushes float
// denormals in shaders, softpipe does not: flushing here gives every back-end the same input), and values
// beyond the float range saturate instead of becoming Inf.
float to_gpu_float(double value) {
  const double magnitude = std::abs(value);
  if (!(magnitude >= static_cast<double>(std::numeric_limits<float>::min()))) return 0.0f;
  const double largest = static_cast<double>(std::numeric_limits<float>::max());
  return static_cast<float>(magnitude > largest ? std::copysign(largest, value) : value);
}

glm::vec4 to_vec4(const glm::dvec3& v, double w = 0.0) {
  return {to_gpu_float(v.x), to_gpu_float(v.y), to_gpu_float(v.z), to_gpu_float(w)};
}

UvTransform uv_transform_columns(const glm::dmat3& transform) {
  UvTransform columns;
  for (int c = 0; c < 3; ++c) columns.columns[c] = to_vec4(transform[c]);
  return columns;
}

MaterialBlock material_block(const Scene& scene, const Material& material) {
  MaterialBlock block;
  block.base_color = to_vec4(material.color, material.alpha);
  block.specular = to_vec4(material.specular_color, material.shininess);
  block.emissive = to_vec4(material.emissive);
  block.base_uv_transform = uv_transform_columns(material.texture_uv_transform);
  if (material.emissive_texture)
    block.emissive_uv_transform = uv_transform_columns(material.emissive_texture->uv_transform);
  if (material.metallic_roughness_texture) {
    block.metallic_roughness_uv_transform = uv_transform_columns(material.metallic_roughness_texture->uv_transform);
  }
  if (material.occlusion_texture)
    block.occlusion_uv_transform = uv_transform_columns(material.occlusion_texture->uv_transform);
  if (material.normal_texture) {
    block.normal_uv_transform = uv_transform_columns(material.normal_texture->uv_transform);
    block.normal_params.x = to_gpu_float(material.normal_scale);
    block.normal_params.y = scene.textures.at(material.normal_texture->texture).uv_origin_bottom_left ? 1.0f : -1.0f;
  }
  block.pbr_params = glm::vec4(to_gpu_float(material.metallic_factor), to_gpu_float(material.roughness_factor),
                               to_gpu_float(material.occlusion_strength), static_cast<float>(least_mapped_alpha()));
  block.material_params.x = to_gpu_float(material.alpha_cutoff);
  block.material_params.y = to_gpu_float(material.ambient_coefficient.value_or(-1.0));
  return block;
}

// The blended draws, drawn after every opaque and masked one, from the farthest to the nearest, so each is
// composited over everything behind it (ties keep scene order).
void order_for_blending(std::vector<Draw>& blended) {
  std::stable_sort(blended.begin(), blended.end(),
                   [](const Draw& a, const Draw& b) { return a.view_depth < b.view_depth; });
}

}  // namespace

struct Renderer::Impl {
  Impl(BackendKind backend, int device)
      : context(gl::create_context(backend, device)),
        api(context->api()),
        state(api),
        caches(api, state, context->info()),
        targets(api, state),
        full_screen(api, state) {
    if (context->info().clip_control) api.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    GLint alignment = 256;
    api.GetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &alignment);
    material_stride = (sizeof(MaterialBlock) + static_cast<std::size_t>(alignment) - 1) /
                      static_cast<std::size_t>(alignment) * static_cast<std::size_t>(alignment);
    frame_buffer = gl::Buffer(api);
    material_buffer = gl::Buffer(api);
    instance_buffer = gl::Buffer(api);
    instance_id_buffer = gl::Buffer(api);
    light_buffer = gl::Buffer(api);
  }

  // The GL objects below are deleted after this body runs, so their context must be the current one.
  ~Impl() {
    try {
      context->make_current();
    } catch (const Error&) {
      // Nothing sensible is left to do in a destructor; the context's own teardown frees the objects.
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  Image render(const PreparedScene& prepared, const RenderSettings& settings, FrameStats& stats,
               const RowsFinal* rows_final);

  std::vector<Draw> prepare_draws(const PreparedScene& prepared, const FrameView& view, FrameStats& stats);
  void upload_frame_blocks(const Scene& scene, const FrameView& view);
  bool draw_frame(const std::vector<Draw>& draws, const Scene& scene, const RenderSettings& settings,
                  const FrameView& view, const RenderTarget& render_target, const BandLayout& layout, Image& image,
                  double& readback_ms, const RowsFinal* rows_final);

  std::vector<double> least_uv_lods(const PreparedScene& prepared, const FrameView& view, bool skip_levels) const;
  Draw prepare_draw(const PreparedScene& prepared, std::size_t instance, const glm::dmat4& model_view,
                    const FrameView& view, const std::vector<double>& least_lods, FrameStats& stats);
  void upload_lights(const Scene& scene, const glm::dmat4& view, double view_unit);
  void reset_draw_state();
  void execute(const Draw& draw, bool point_passes = false);
  void draw_point_passes(const std::vector<Draw>& draws, const FrameView& view, const RenderTarget& render_target,
                         int first_row, float clear_depth);
  void point_instance_attributes(std::size_t first_instance);
  void read_rows(const RenderTarget& target, int first_row, int rows, Image& image);
  FramePasses passes;        // the last frame's, until take_passes
  FramePasses spare_passes;  // a finished frame's passes, given back by recycle()

  std::unique_ptr<gl::Context> context;  // declared first: destroyed after every GL object below
  const gl::Api& api;
  gl::State state;
  GpuCaches caches;  // programs, meshes, textures, samplers: kept from frame to frame
  RenderTargets targets;
  gl::Buffer frame_buffer, material_buffer, light_buffer;
  gl::Buffer instance_buffer;     // the frame's InstanceTransforms, in drawing order: per-instance vertex attributes
  gl::Buffer instance_id_buffer;  // with the ID passes: three uint32 per instance transform (InstanceIds)
  bool ids_uploaded = false;      // this frame's draws read instance_id_buffer
  PassReadback pass_readback;     // the frame's pass attachments as read back
  std::vector<gl::Query> drawn_queries;  // per band, GL_ANY_SAMPLES_PASSED over its draws: was anything drawn
  std::vector<float> spare_pixels;       // a finished frame's buffer, given back by recycle()
  FullScreenDraws full_screen;           // the MSAA resolve and the multisample clear
  std::size_t material_stride = 256;
};

void Renderer::Impl::upload_lights(const Scene& scene, const glm::dmat4& view, double view_unit) {
  std::vector<LightUniform> ordered;
  for (const ViewSpaceLight& light : view_space_lights(scene, view, view_unit)) {
    LightUniform uniform;
    uniform.position = to_vec4(light.position, 1.0);
    uniform.intensities = to_vec4(light.intensities);
    uniform.params = glm::vec4(to_gpu_float(light.attenuation), to_gpu_float(light.ambient_coefficient),
                               to_gpu_float(light.ambient_scale), 0.0f);
    if (light.type == LightType::directional) uniform.direction = to_vec4(light.direction);
    if (light.type == LightType::spot) {
      uniform.direction = to_vec4(light.direction, light.cos_cone);
      uniform.params.w = static_cast<float>(light.cone_falloff_scale);
    }
    ordered.push_back(uniform);
  }
  ordered.emplace_back();  // the block's padding member
  state.bind_buffer(GL_UNIFORM_BUFFER, light_buffer.id());
  api.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(ordered.size() * sizeof(LightUniform)), ordered.data(),
                 GL_DYNAMIC_DRAW);
}

// Under MSAA, the point-sampled passes of the band whose first row is GL row `first_row`: every opaque and masked
// draw again, into the resolved band at one sample per pixel, its centre, against its own depth, writing those passes
// only (docs/passes.md, "Edges"). The resolve before has given them the background.
void Renderer::Impl::draw_point_passes(const std::vector<Draw>& draws, const FrameView& view,
                                       const RenderTarget& render_target, int first_row, float clear_depth) {
  state.bind_framebuffer(GL_DRAW_FRAMEBUFFER, render_target.resolved.id());
  state.viewport(0, -first_row, view.width, view.height);
  reset_draw_state();
  state.enable(GL_DEPTH_TEST, true);
  api.ClearBufferfv(GL_DEPTH, 0, &clear_depth);
  for (const Draw& draw : draws) {
    if (draw.pass_program) execute(draw, true);
  }
  reset_draw_state();
}

// GL rows [0, rows) of `resolved` into GL rows [first_row, first_row + rows) of `image`, counted from the bottom as
// the GL does, which are the image's rows from height - first_row - rows down: read into them, then turned the
// right way up. Straight into the image: a second frame-sized buffer would cost its page faults.
void Renderer::Impl::read_rows(const RenderTarget& render_target, int first_row, int rows, Image& image) {
  const int width = render_target.width;
  state.bind_framebuffer(GL_READ_FRAMEBUFFER, render_target.resolved.id());
  api.ReadBuffer(GL_COLOR_ATTACHMENT0);
  api.PixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row_floats = static_cast<std::size_t>(width) * 4;
  const int top_row = image.height - first_row - rows;  // of the band, in the image
  float* destination = image.rgba.data() + row_floats * static_cast<std::size_t>(top_row);
  if (render_target.precision == Precision::rgba8) {
    std::vector<unsigned char> bytes(row_floats * static_cast<std::size_t>(rows));
    api.ReadPixels(0, 0, width, rows, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    const std::array<float, 256>& decode = srgb_decode_table8();
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      destination[i] = (i % 4 == 3) ? static_cast<float>(bytes[i]) / 255.0f : decode[bytes[i]];
    }
  } else {
    api.ReadPixels(0, 0, width, rows, GL_RGBA, GL_FLOAT, destination);
  }
  for (int top = 0, bottom = rows - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(destination + row_floats * static_cast<std::size_t>(top),
                     destination + row_floats * static_cast<std::size_t>(top + 1),
                     destination + row_floats * static_cast<std::size_t>(bottom));
  }
  const GLenum error = api.GetError();
  if (error == GL_CONTEXT_LOST) {
    throw ContextLostError("the GL context was lost while rendering (GL_CONTEXT_LOST: the GPU or its driver reset)",
                           "render again: a new context starts clean");
  }
  if (error != GL_NO_ERROR) throw BackendError(fmt::format("GL error 0x{:x} while rendering", error));
}

Draw Renderer::Impl::prepare_draw(const PreparedScene& prepared, std::size_t index, const glm::dmat4& model_view,
                                  const FrameView& view, const std::vector<double>& least_lods, FrameStats& stats) {
  const TextureSampling& sampling = view.sampling;
  const Scene& scene = *prepared.scene;
  const Instance& instance = scene.instances[index];
  const Material& material = scene.materials.at(instance.material);
  ShaderKey key = prepared.shader_keys.at(index);
  if (view.vertex_lighting && !key.has(ShaderFeature::unlit)) {
    // Lit per vertex, a material has its constant Phong values: the data textures are per-pixel quantities
    // (docs/dev/shading.md, "Vertex lighting").
    key.set(ShaderFeature::vertex_lighting);
    key.set(ShaderFeature::metallic_roughness_textured, false).set(ShaderFeature::metallic_roughness_uv1, false);
    key.set(ShaderFeature::occlusion_textured, false).set(ShaderFeature::occlusion_uv1, false);
  }
  // Under MSAA the point-sampled passes have their own draw (attachments.h).
  const bool point_draw = view.samples > 1 && has_point_sampled(view.attachments);
  const ShaderKey surface_key = key;
  key = with_pass_outputs(key, view.samples > 1 ? multisampled_part(view.attachments) : view.attachments);
  const auto variant = [&stats](const ShaderKey& used) {
    if (std::find(stats.variants.begin(), stats.variants.end(), used) == stats.variants.end())
      stats.variants.push_back(used);
  };
  variant(key);
  Draw draw;
  draw.program = &caches.program_for(key, stats);
  if (point_draw && material.alpha_mode != AlphaMode::blend) {
    const ShaderKey points = point_pass_key(surface_key, view.attachments);
    variant(points);
    draw.pass_program = &caches.program_for(points, stats);
  }
  draw.mesh = &caches.mesh_for(scene.meshes.at(instance.mesh), prepared.mesh_keys.at(instance.mesh), stats);
  const MaterialTextures sampled = sampled_textures(material, key);
  for (const gl::TextureSlot slot : gl::texture_slots) {
    if (const std::optional<TextureBinding>& binding = sampled[slot]) {
      draw.textures[gl::slot_index(slot)] =
          caches.bound_texture(prepared, binding->texture, least_lods[binding->texture], sampling, stats);
    }
  }
  draw.material = instance.material;
  draw.instance = index;
  draw.cull_back_faces = !material.double_sided;
  draw.mirrored = glm::determinant(glm::dmat3(model_view)) < 0.0;
  draw.blended = material.alpha_mode == AlphaMode::blend;
  draw.view_depth = (model_view * glm::dvec4(draw.mesh->box_centre(), 1.0)).z;
  if (!draw.mesh->empty) {
    draw.reached =
        pixels_reached(draw.mesh->box_low, draw.mesh->box_high, view.projection * model_view, view.width, view.height);
  }
  return draw;
}

// Everything a draw may change, back to GL's defaults. GL keeps state across frames while gl::State forgets
// it at invalidate(), so this runs before the clears (a depth mask left off would stop the depth clear) and
// after the last draw: no frame leaks state into the next. Culling, when on, removes GL_BACK faces, GL's
// default, which nothing changes.
void Renderer::Impl::reset_draw_state() {
  state.enable(GL_BLEND, false);
  state.depth_mask(true);
  for (int i = 0; i < attachment_count; ++i) state.color_mask(static_cast<GLuint>(i), true);
  state.enable(GL_CULL_FACE, false);  // the tutorial draws both sides; lighting decides what a back face shows
  state.front_face(GL_CCW);
}

// `point_passes`: the draw of the point-sampled passes (draw_point_passes), which writes those passes and nothing else.
void Renderer::Impl::execute(const Draw& draw, bool point_passes) {
  state.enable(GL_BLEND, draw.blended);
  // A blended surface hides nothing: what lies behind it and is drawn later must still be composited.
  state.depth_mask(!draw.blended);
  // Nor is it in the passes of the surface behind it, only in the albedo and coverage (docs/passes.md, "Blending").
  for (int i = 1; i < static_cast<int>(Attachment::albedo); ++i)
    state.color_mask(static_cast<GLuint>(i), !draw.blended);
  if (point_passes) {
    state.color_mask(static_cast<GLuint>(Attachment::color), false);
    state.color_mask(static_cast<GLuint>(Attachment::albedo), false);
  }
  state.enable(GL_CULL_FACE, draw.cull_back_faces);
  state.front_face(draw.mirrored ? GL_CW : GL_CCW);
  state.use_program((point_passes ? draw.pass_program : draw.program)->id());
  state.bind_buffer_range(GL_UNIFORM_BUFFER, static_cast<GLuint>(BlockBinding::material), material_buffer.id(),
                          static_cast<GLintptr>(draw.material * material_stride), sizeof(MaterialBlock));
  for (const gl::TextureSlot slot : gl::texture_slots) {
    const BoundTexture& bound = draw.textures[gl::slot_index(slot)];
    if (!bound.texture) continue;
    const auto unit = static_cast<GLuint>(gl::texture_unit(slot));
    state.bind_texture_2d(unit, bound.texture);
    state.bind_sampler(unit, bound.sampler);
  }
  state.bind_vertex_array(draw.mesh->vertex_array.id());
  const GLsizei corners = draw.mesh->count;
  if (corners == 0) return;
  // Large draws in pieces of at most draw_piece_vertices corners, each finished before the next is set up
  // (docs/dev/architecture.md, "Large draws"): llvmpipe bins a whole draw before its threads rasterise it, and 1M
  // triangles in one draw binned ~100 MB. A piece is several whole instances of a small mesh, or a part of one
  // instance of a large one. GL 3.3 has no base instance: each piece points the instance attributes at its first.
  const std::size_t per_piece =
      corners > draw_piece_vertices ? 1 : static_cast<std::size_t>(instanced_piece_vertices / corners);
  const bool in_pieces = corners > draw_piece_vertices || draw.count > per_piece;
  for (std::size_t done = 0; done < draw.count; done += per_piece) {
    const auto instances = static_cast<GLsizei>(std::min(per_piece, draw.count - done));
    point_instance_attributes(draw.first + done);
    for (GLsizei first = 0; first < corners; first += draw_piece_vertices) {
      const GLsizei count = std::min(draw_piece_vertices, corners - first);
      if (draw.mesh->indexed) {
        // GL takes the offset into the element buffer as a pointer.
        const std::uintptr_t offset = static_cast<std::uintptr_t>(first) * sizeof(GLuint);
        api.DrawElementsInstanced(draw.mesh->mode, count, GL_UNSIGNED_INT,
                                  reinterpret_cast<const void*>(offset),  // NOLINT(performance-no-int-to-ptr)
                                  instances);
      } else {
        api.DrawArraysInstanced(draw.mesh->mode, first, count, instances);
      }
      if (in_pieces) api.Finish();
    }
  }
}

// The instance attributes (shaders/phong.vert, locations 6 to 12) of the bound vertex array, from this instance on.
void Renderer::Impl::point_instance_attributes(std::size_t first_instance) {
  state.bind_buffer(GL_ARRAY_BUFFER, instance_buffer.id());
  const std::size_t base = first_instance * sizeof(InstanceTransform);
  const auto attribute = [this, base](GLuint location, GLint components, std::size_t offset) {
    // GL takes an offset into the bound buffer as a pointer.
    api.VertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, sizeof(InstanceTransform),
                            reinterpret_cast<const void*>(base + offset));  // NOLINT(performance-no-int-to-ptr)
  };
  for (GLuint column = 0; column < 4; ++column) {
    attribute(first_instance_location + column, 4,
              offsetof(InstanceTransform, model_view) + column * sizeof(glm::vec4));
  }
  for (GLuint column = 0; column < 3; ++column) {
    attribute(first_instance_location + 4 + column, 3,
              offsetof(InstanceTransform, normal_matrix) + column * sizeof(glm::vec3));
  }
  // The IDs where this frame has them; else the transforms, smaller per instance than they are, which no program of
  // the frame reads.
  if (ids_uploaded) state.bind_buffer(GL_ARRAY_BUFFER, instance_id_buffer.id());
  const std::size_t ids_base = ids_uploaded ? first_instance * sizeof(InstanceIds) : base;
  api.VertexAttribIPointer(instance_ids_location, 3, GL_UNSIGNED_INT, sizeof(InstanceIds),
                           reinterpret_cast<const void*>(ids_base));  // NOLINT(performance-no-int-to-ptr)
}

// Per texture, texture_footprint.h's bound over every use of its content in the frame. All uses of one content key
// must agree on the first level uploaded, or a later use would replace the texture that an earlier draw of the same
// frame holds: the least bound over the key's uses, and none (-infinity) where one samples it without mipmaps.
std::vector<double> Renderer::Impl::least_uv_lods(const PreparedScene& prepared, const FrameView& view,
                                                  bool skip_levels) const {
  const Scene& scene = *prepared.scene;
  constexpr double no_bound = -std::numeric_limits<double>::infinity();
  std::vector<double> none(scene.textures.size(), no_bound);  // returned whole where there is no bound
  if (!skip_levels) return none;
  std::unordered_map<std::uint64_t, double> least_of_key;
  // The bound visits every textured triangle of every instance: above footprint_triangle_limit in all, it would
  // cost more than it can save.
  std::size_t textured_triangles = 0;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    const Material& material = scene.materials.at(instance.material);
    const MaterialTextures sampled = sampled_textures(material, prepared.shader_keys.at(i));
    if (!sampled.any()) continue;
    textured_triangles += scene.meshes.at(instance.mesh).corner_count() / 3;
    if (textured_triangles > footprint_triangle_limit) return none;
    const glm::dmat4 clip_from_model = view.projection * view.view * instance.world;
    for (const std::optional<TextureBinding>& binding : sampled.slots) {
      if (!binding) continue;
      const double least = effective_sampler(scene.textures.at(binding->texture).sampler, view.sampling.filter).mipmaps
                               ? least_uv_lod(scene.meshes.at(instance.mesh), clip_from_model, view.width, view.height,
                                              binding->uv_set, binding->uv_transform)
                               : no_bound;
      const auto [found, added] = least_of_key.emplace(prepared.texture_keys.at(binding->texture), least);
      if (!added) found->second = std::min(found->second, least);
    }
  }
  std::vector<double> least = none;
  for (std::size_t texture = 0; texture < least.size(); ++texture) {
    const auto found = least_of_key.find(prepared.texture_keys[texture]);
    if (found != least_of_key.end()) least[texture] = found->second;
  }
  return least;
}

// Programs, meshes and textures for what the instances use, nothing else; each material's block; and the instance
// transforms in drawing order, consecutive instances that draw alike merged into one instanced draw.
std::vector<Draw> Renderer::Impl::prepare_draws(const PreparedScene& prepared, const FrameView& view,
                                                FrameStats& stats) {
  const Scene& scene = *prepared.scene;
  const std::vector<double> least_lods = least_uv_lods(prepared, view, view.skip_texture_levels);
  std::vector<InstanceTransform> transforms;
  transforms.reserve(scene.instances.size());
  const auto transform_of = [&](std::size_t index) {
    const glm::dmat4 model_view = view.view * scene.instances[index].world;  // in double: camera-relative, then rounded
    return InstanceTransform{glm::mat4(model_view), glm::mat3(normal_matrix(glm::dmat3(model_view)))};
  };
  std::vector<Draw> draws;
  const bool ids = has_attachment(view.attachments, Attachment::ids);
  std::vector<InstanceIds> instance_id_values;  // with the ID passes, beside each transform
  const auto append = [&](Draw draw) {
    draw.first = transforms.size();
    draw.count = 1;
    transforms.push_back(transform_of(draw.instance));
    if (ids) instance_id_values.push_back(instance_ids(scene, draw.instance));
    if (!draws.empty() && draws.back().draws_like(draw)) {
      ++draws.back().count;
      draws.back().reached = united(draws.back().reached, draw.reached);
    } else {
      draws.push_back(draw);
    }
  };
  // Opaque and masked instances in scene order, merged as they come; the blended ones are ordered first.
  std::vector<Draw> blended;
  std::vector<bool> material_drawn(scene.materials.size(), false);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    Draw draw = prepare_draw(prepared, i, view.view * instance.world, view, least_lods, stats);
    material_drawn.at(instance.material) = true;
    if (draw.blended) {
      blended.push_back(draw);
    } else {
      append(draw);
    }
  }
  order_for_blending(blended);
  for (const Draw& draw : blended) append(draw);
  stats.instances = scene.instances.size();
  stats.draws = draws.size();

  std::vector<std::uint8_t> material_bytes(material_stride * std::max<std::size_t>(1, scene.materials.size()));
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    if (!material_drawn[m]) continue;
    const MaterialBlock block = material_block(scene, scene.materials[m]);
    std::memcpy(material_bytes.data() + m * material_stride, &block, sizeof(block));
  }
  state.bind_buffer(GL_UNIFORM_BUFFER, material_buffer.id());
  api.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(material_bytes.size()), material_bytes.data(),
                 GL_DYNAMIC_DRAW);
  state.bind_buffer(GL_ARRAY_BUFFER, instance_buffer.id());
  api.BufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(std::max<std::size_t>(1, transforms.size()) * sizeof(InstanceTransform)),
                 transforms.empty() ? nullptr : transforms.data(), GL_DYNAMIC_DRAW);
  ids_uploaded = ids;
  if (ids) {
    static_assert(sizeof(InstanceIds) == 3 * sizeof(std::uint32_t));
    state.bind_buffer(GL_ARRAY_BUFFER, instance_id_buffer.id());
    api.BufferData(GL_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(std::max<std::size_t>(1, instance_id_values.size()) * sizeof(InstanceIds)),
                   instance_id_values.empty() ? nullptr : instance_id_values.data(), GL_DYNAMIC_DRAW);
  }
  return draws;
}

void Renderer::Impl::upload_frame_blocks(const Scene& scene, const FrameView& view) {
  FrameBlock frame_block;
  frame_block.projection = glm::mat4(view.projection);
  state.bind_buffer(GL_UNIFORM_BUFFER, frame_buffer.id());
  api.BufferData(GL_UNIFORM_BUFFER, sizeof(frame_block), &frame_block, GL_DYNAMIC_DRAW);
  upload_lights(scene, view.view, view.unit);
}

// Band by band (one band without MSAA or below the band size): each band's rows are drawn into the multisample
// storage through a viewport shifted down by the band's first row and left by the area's first column, which moves
// every sample by whole pixels and so leaves the rasterisation as it is, resolved into its columns of the
// band-sized single-sample target and read back into its rows of `image` (docs/dev/architecture.md, "MSAA in bands",
// "MSAA only where the geometry is"). The pixels outside the area are the background, cleared once. The bands go
// from the top of the image down and each is turned the right way up as it is read, so that its rows are final at
// once and `rows_final` hears of them (docs/dev/architecture.md, "Encoding while drawing"). readback_ms gets the
// reading's time, the finish before it counted as drawing.
bool Renderer::Impl::draw_frame(const std::vector<Draw>& draws, const Scene& scene, const RenderSettings& settings,
                                const FrameView& view, const RenderTarget& render_target, const BandLayout& layout,
                                Image& image, double& readback_ms, const RowsFinal* rows_final) {
  // The framebuffer holds premultiplied colour (docs/dev/architecture.md, "Alpha"): a fragment's straight colour is
  // multiplied by its alpha and composited "over" what is there, colour and alpha alike, which is what the MSAA
  // resolve's average and OpenEXR expect. The clear colour is the straight background premultiplied.
  const glm::dvec4 straight_background = settings.frame.background.value_or(scene.image.background);
  const double background_alpha = settings.frame.transparent ? 0.0 : straight_background.w;
  // Saturated like every fragment (shaders/common.glsl, largest_output), so that the resolve's sum stays finite.
  constexpr double largest_output = std::numeric_limits<float>::max() / 16.0;
  const glm::dvec3 background =
      glm::min(glm::dvec3(straight_background) * background_alpha, glm::dvec3(largest_output));
  const GLfloat clear_color[4] = {static_cast<float>(background.x), static_cast<float>(background.y),
                                  static_cast<float>(background.z), static_cast<float>(background_alpha)};
  const GLfloat clear_depth = view.depth == DepthConvention::reversed_zero_to_one ? 0.0f : 1.0f;
  const PixelRect& area = layout.area;
  const bool multisampled = render_target.samples > 1;
  while (drawn_queries.size() < static_cast<std::size_t>(layout.bands)) drawn_queries.emplace_back(api);
  // rgba8: the GPU encodes linear fragment values to sRGB on write (and decodes for the MSAA resolve).
  state.enable(GL_FRAMEBUFFER_SRGB, settings.frame.precision == Precision::rgba8);

  const bool whole_frame = area.x0 == 0 && area.y0 == 0 && area.x1 == view.width && area.y1 == view.height;
  if (multisampled && !whole_frame) {
    // The resolve writes the area's columns only: the rest of the single-sample band stays this background, as
    // the rows outside the area are in the image, in the GL's own rounding of the clear colour (read back).
    state.bind_framebuffer(GL_DRAW_FRAMEBUFFER, render_target.resolved.id());
    reset_draw_state();
    api.ClearBufferfv(GL_COLOR, 0, clear_color);
    PassReadback::clear(api, render_target, render_target.attachments);
    if (area.height() < view.height) {
      // One row outside the area, read as any band is, copied to every other row outside it.
      const int outside_row = area.y1 < view.height ? area.y1 : area.y0 - 1;  // GL's
      read_rows(render_target, outside_row, 1, image);
      const int cleared_row = view.height - outside_row - 1;  // the image's
      const auto fill = [&](int first_image_row, int last_image_row) {
        for (int y = first_image_row; y < last_image_row; ++y) {
          if (y != cleared_row) std::copy_n(image.pixel(0, cleared_row), view.width * 4, image.pixel(0, y));
        }
      };
      fill(0, view.height - area.y1);            // above the area
      fill(view.height - area.y0, view.height);  // below it
      if (rows_final) (*rows_final)(image, view.height - area.y1);
    }
  }
  for (int band = layout.bands - 1; band >= 0; --band) {
    const int first_row = area.y0 + band * layout.band_rows;  // GL's rows, from the bottom
    state.bind_framebuffer(GL_DRAW_FRAMEBUFFER,
                           multisampled ? render_target.multisampled.id() : render_target.resolved.id());
    state.viewport(-area.x0, -first_row, view.width, view.height);
    state.enable(GL_DEPTH_TEST, true);
    state.depth_func(view.depth == DepthConvention::reversed_zero_to_one ? GL_GREATER : GL_LESS);
    reset_draw_state();
    state.blend_func_separate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    // Under MSAA the point-sampled passes are not in the storage: the resolve gives them the background.
    const AttachmentSet cleared =
        multisampled ? multisampled_part(render_target.attachments) : render_target.attachments;
    const AttachmentSet by_drawing = cleared_by_drawing(cleared, render_target.precision);
    if (!has_attachment(by_drawing, Attachment::color)) api.ClearBufferfv(GL_COLOR, 0, clear_color);
    PassReadback::clear(api, render_target, static_cast<AttachmentSet>(cleared & ~by_drawing & ~color_only));
    if (by_drawing != 0) {
      full_screen.clear(by_drawing, clear_color);
      state.enable(GL_DEPTH_TEST, true);
    }
    api.ClearBufferfv(GL_DEPTH, 0, &clear_depth);
    state.bind_buffer_range(GL_UNIFORM_BUFFER, static_cast<GLuint>(BlockBinding::frame), frame_buffer.id(), 0,
                            sizeof(FrameBlock));
    state.bind_buffer_range(GL_UNIFORM_BUFFER, static_cast<GLuint>(BlockBinding::lights), light_buffer.id(), 0,
                            static_cast<GLsizeiptr>(sizeof(LightUniform) * (scene.lights.size() + 1)));
    const GLuint query = drawn_queries[static_cast<std::size_t>(band)].id();
    api.BeginQuery(GL_ANY_SAMPLES_PASSED, query);
    for (const Draw& draw : draws) execute(draw);
    api.EndQuery(GL_ANY_SAMPLES_PASSED);
    reset_draw_state();
    const int rows = std::min(layout.band_rows, area.y1 - first_row);
    if (multisampled) {
      full_screen.resolve(render_target, rows, area.x0, area.width());
      if (has_point_sampled(render_target.attachments))
        draw_point_passes(draws, view, render_target, first_row, clear_depth);
    }
    api.Finish();  // so that draw time is the GPU's work, not deferred into the readback
    const auto readback_start = Clock::now();
    // Without MSAA the one band is the whole frame.
    read_rows(render_target, first_row, rows, image);
    if (render_target.attachments != color_only) pass_readback.read_rows(api, render_target, first_row, rows);
    readback_ms += elapsed_ms(readback_start);
    if (rows_final) (*rows_final)(image, view.height - first_row);
  }
  if (rows_final && area.y0 > 0) (*rows_final)(image, view.height);
  bool anything_drawn = false;
  for (int band = 0; band < layout.bands; ++band) {
    GLuint any_sample_drawn = GL_FALSE;
    api.GetQueryObjectuiv(drawn_queries[static_cast<std::size_t>(band)].id(), GL_QUERY_RESULT, &any_sample_drawn);
    anything_drawn = anything_drawn || any_sample_drawn != GL_FALSE;
  }
  return anything_drawn;
}

Image Renderer::Impl::render(const PreparedScene& prepared, const RenderSettings& settings, FrameStats& stats,
                             const RowsFinal* rows_final) {
  const Scene& scene = *prepared.scene;
  context->make_current();
  state.invalidate();
  const FrameView view = frame_view(scene, settings, context->info());

  const auto upload_start = Clock::now();
  const double nested_before = stats.compile_ms + stats.upload_ms;
  const std::vector<Draw> draws = prepare_draws(prepared, view, stats);
  // Compile and texture/mesh time are measured inside prepare_draws: not counted twice.
  const double nested_ms = stats.compile_ms + stats.upload_ms - nested_before;
  upload_frame_blocks(scene, view);
  std::size_t triangles = 0;
  for (const Draw& draw : draws) triangles += static_cast<std::size_t>(draw.mesh->count) / 3 * draw.count;
  PixelRect reached;
  for (const Draw& draw : draws) reached = united(reached, draw.reached);
  const BandLayout layout = band_layout(reached, view, settings.frame, triangles);
  RenderTarget& render_target =
      targets.target_for(view.width, view.height, settings.frame.precision, view.samples, layout.band_rows,
                         std::max(1, layout.area.width()), view.attachments);
  passes = settings.frame.passes.empty() ? FramePasses{} : std::exchange(spare_passes, FramePasses{});
  pass_readback.start_frame(settings, view, layout.area, passes);
  stats.upload_ms += elapsed_ms(upload_start) - nested_ms;

  const auto draw_start = Clock::now();
  Image image;
  const std::size_t floats = static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height) * 4;
  if (spare_pixels.size() == floats) {
    // draw_frame writes every pixel (each band's rows whole, every other row the background), so a frame given
    // back is drawn over as it is: no allocation, no zeroing (docs/dev/architecture.md, "Frame loop").
    image.width = view.width;
    image.height = view.height;
    image.rgba = std::exchange(spare_pixels, {});
  } else {
    spare_pixels = {};
    image = Image(view.width, view.height);
  }
  double readback_ms = 0.0;
  // Supersampled rows are final only once filtered down: no one hears of them before.
  const RowsFinal* told = view.ssaa > 1 ? nullptr : rows_final;
  try {
    stats.anything_drawn = draw_frame(draws, scene, settings, view, render_target, layout, image, readback_ms, told);
  } catch (...) {
    if (told) (*told)(image, frame_abandoned);
    spare_passes = std::exchange(passes, FramePasses{});  // half drawn: no one takes them, the next frame reuses them
    throw;
  }
  stats.draw_ms += elapsed_ms(draw_start) - readback_ms;

  const auto filter_start = Clock::now();
  if (view.ssaa > 1) image = box_filter_down(image, view.ssaa);
  pass_readback.finish_frame();
  stats.readback_ms += readback_ms + elapsed_ms(filter_start);
  // The pass sample in the final pixel: the middle sub-pixel's centre (s / 2 from the left and the bottom), with MSAA
  // or without.
  const int middle_sub_pixel = view.ssaa / 2;  // whole sub-pixels: the rounding down is meant
  stats.pass_sample_x = (middle_sub_pixel + 0.5) / view.ssaa;
  stats.pass_sample_y = (middle_sub_pixel + 0.5) / view.ssaa;
  stats.width = image.width;
  stats.height = image.height;
  stats.ssaa = view.ssaa;
  stats.samples = render_target.samples;
  stats.bands = layout.bands;
  stats.precision = settings.frame.precision;
  return image;
}

Renderer::Renderer(BackendKind backend, int device) : impl_(std::make_unique<Impl>(backend, device)) {}
Renderer::~Renderer() = default;
const GlInfo& Renderer::gl_info() const {
  return impl_->context->info();
}

Image Renderer::render(const PreparedScene& prepared, const RenderSettings& settings, FrameStats* stats) {
  FrameStats local;
  return impl_->render(prepared, settings, stats ? *stats : local, nullptr);
}

Image Renderer::render(const PreparedScene& prepared, const RenderSettings& settings, FrameStats* stats,
                       const RowsFinal& rows_final) {
  FrameStats local;
  return impl_->render(prepared, settings, stats ? *stats : local, rows_final ? &rows_final : nullptr);
}

FramePasses Renderer::take_passes() {
  return std::exchange(impl_->passes, FramePasses{});
}

void Renderer::recycle(FramePasses&& finished) {
  impl_->spare_passes = std::move(finished);
  finished = FramePasses();
}

void Renderer::recycle(Image&& finished) {
  impl_->spare_pixels = std::move(finished.rgba);
  finished = Image();
}

Image Renderer::render(const Scene& scene, const RenderSettings& settings, FrameStats* stats) {
  return render(prepare_scene(scene), settings, stats);
}

}  // namespace glint
