#include "renderer/render/gpu_caches.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "renderer/base/errors.h"
#include "renderer/base/stopwatch.h"
#include "renderer/render/texture_levels.h"
#include "renderer/shading/texture_decode.h"

namespace glint {
namespace {

// The finest chain levels no pixel of the frame samples (docs/dev/architecture.md, "Texture footprint"): those below
// floor(lambda) - 1, lambda the least biased level of detail the footprint allows. Only for power-of-two sizes,
// where the remaining levels uploaded as a texture 2^k times smaller give the GL a level of detail smaller by
// exactly k (a power-of-two scale of the derivatives, an exponent shift in the logarithm): the same levels and
// weights are sampled, and the image does not change.
int skippable_levels(double least_uv_lod, float lod_bias, int width, int height, std::size_t levels) {
  const auto power_of_two = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  if (!power_of_two(width) || !power_of_two(height) || levels < 2) return 0;
  // Levels stop halving both ways past the smaller side's 1.
  const double exact_levels = std::log2(static_cast<double>(std::min(width, height)));
  const double least_lod = least_uv_lod + exact_levels + lod_bias;
  if (!(least_lod >= 2.0)) return 0;  // and -infinity: no bound
  return static_cast<int>(std::min({std::floor(least_lod) - 1.0, exact_levels, static_cast<double>(levels - 1)}));
}

// Points are one pixel and lines one pixel wide: GL's default sizes, which nothing changes (and
// GL_PROGRAM_POINT_SIZE stays off, so no shader sets its own).
GLenum gl_mode(PrimitiveMode mode) {
  switch (mode) {
    case PrimitiveMode::triangles:
      return GL_TRIANGLES;
    case PrimitiveMode::lines:
      return GL_LINES;
    case PrimitiveMode::points:
      return GL_POINTS;
  }
  return GL_TRIANGLES;
}

void bound_box(const Mesh& mesh, GpuMesh& gpu) {
  gpu.empty = mesh.vertices.empty();
  if (gpu.empty) return;
  glm::dvec3 low(mesh.vertices.front().position), high = low;
  for (const Vertex& vertex : mesh.vertices) {
    low = glm::min(low, glm::dvec3(vertex.position));
    high = glm::max(high, glm::dvec3(vertex.position));
  }
  gpu.box_low = low;
  gpu.box_high = high;
}

GLenum gl_wrap(Wrap wrap) {
  switch (wrap) {
    case Wrap::repeat:
      return GL_REPEAT;
    case Wrap::clamp_to_edge:
      return GL_CLAMP_TO_EDGE;
    case Wrap::mirrored_repeat:
      return GL_MIRRORED_REPEAT;
  }
  return GL_REPEAT;
}

GLenum gl_filter(Filter filter) {
  return filter == Filter::nearest ? GL_NEAREST : GL_LINEAR;
}

GLenum gl_min_filter(const Sampler& sampler) {
  if (!sampler.mipmaps) return gl_filter(sampler.min);
  if (sampler.min == Filter::nearest) {
    return sampler.mip_filter == Filter::nearest ? GL_NEAREST_MIPMAP_NEAREST : GL_NEAREST_MIPMAP_LINEAR;
  }
  return sampler.mip_filter == Filter::nearest ? GL_LINEAR_MIPMAP_NEAREST : GL_LINEAR_MIPMAP_LINEAR;
}

std::uint32_t sampler_key(const Sampler& sampler) {
  const auto field = [](auto value, int position) { return static_cast<std::uint32_t>(value) << position; };
  return field(sampler.wrap_s, 0) | field(sampler.wrap_t, 4) | field(sampler.mag, 8) | field(sampler.min, 12) |
         field(sampler.mipmaps, 16) | field(sampler.mip_filter, 20) | field(sampler.max_anisotropy > 1.0, 24);
}

}  // namespace

const gl::Program& GpuCaches::program_for(const ShaderKey& key, FrameStats& stats) {
  auto found = programs_.find(key.packed());
  if (found != programs_.end()) {
    ++stats.programs_reused;
    return found->second;
  }
  const auto start = Clock::now();
  gl::Program program =
      gl::build_program(api_, state_, shader_source(key, false), shader_source(key, true), key.describe());
  stats.compile_ms += elapsed_ms(start);
  ++stats.programs_compiled;
  return programs_.emplace(key.packed(), std::move(program)).first->second;
}

const GpuMesh& GpuCaches::mesh_for(const Mesh& mesh, std::uint64_t key, FrameStats& stats) {
  auto found = meshes_.find(key);
  if (found != meshes_.end()) {
    ++stats.meshes_reused;
    return found->second;
  }
  const auto start = Clock::now();
  GpuMesh gpu;
  gpu.vertex_array = gl::VertexArray(api_);
  gpu.vertices = gl::Buffer(api_);
  state_.bind_vertex_array(gpu.vertex_array.id());
  state_.bind_buffer(GL_ARRAY_BUFFER, gpu.vertices.id());
  api_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(),
                  GL_STATIC_DRAW);
  const auto attribute = [this](GLuint location, GLint components, std::size_t offset) {
    api_.EnableVertexAttribArray(location);
    // GL takes an offset into the bound buffer as a pointer.
    api_.VertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                             reinterpret_cast<const void*>(offset));  // NOLINT(performance-no-int-to-ptr)
  };
  attribute(0, 3, offsetof(Vertex, position));
  attribute(1, 3, offsetof(Vertex, normal));
  attribute(2, 2, offsetof(Vertex, uv));
  attribute(3, 2, offsetof(Vertex, uv1));
  attribute(4, 4, offsetof(Vertex, color));
  if (!mesh.tangents.empty()) {
    gpu.tangents = gl::Buffer(api_);
    state_.bind_buffer(GL_ARRAY_BUFFER, gpu.tangents.id());
    api_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.tangents.size() * sizeof(glm::vec4)),
                    mesh.tangents.data(), GL_STATIC_DRAW);
    api_.EnableVertexAttribArray(5);
    api_.VertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, sizeof(glm::vec4), nullptr);
  }
  // The instance transforms, one per instance; where in the instance buffer each draw's begin is set as it draws.
  for (GLuint location = first_instance_location; location < end_instance_location; ++location) {
    api_.EnableVertexAttribArray(location);
    api_.VertexAttribDivisor(location, 1);
  }
  // The instance IDs of the ID passes (shaders/phong.vert, in_ids): pointed at the frame's IDs where it has them, and
  // else at the transforms, which no program then reads.
  api_.EnableVertexAttribArray(instance_ids_location);
  api_.VertexAttribDivisor(instance_ids_location, 1);
  gpu.indexed = !mesh.indices.empty();
  if (gpu.indexed) {
    gpu.indices = gl::Buffer(api_);
    state_.bind_element_buffer(gpu.indices.id());  // part of the vertex array's state, bound while it is
    api_.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                    mesh.indices.data(), GL_STATIC_DRAW);
  }
  state_.bind_vertex_array(0);
  gpu.count = static_cast<GLsizei>(gpu.indexed ? mesh.indices.size() : mesh.vertices.size());
  gpu.mode = gl_mode(mesh.mode);
  bound_box(mesh, gpu);
  stats.upload_ms += elapsed_ms(start);
  ++stats.meshes_uploaded;
  return meshes_.emplace(key, std::move(gpu)).first->second;
}

BoundTexture GpuCaches::bound_texture(const PreparedScene& prepared, std::size_t index, double least_uv_lod,
                                      const TextureSampling& sampling, FrameStats& stats) {
  const Texture& texture = prepared.scene->textures.at(index);
  const Sampler sampler = effective_sampler(texture.sampler, sampling.filter);
  return {
      texture_for(prepared, texture, sampler, prepared.texture_keys.at(index), least_uv_lod, sampling.lod_bias, stats),
      sampler_for(sampler, sampling.lod_bias)};
}

GLuint GpuCaches::texture_for(const PreparedScene& prepared, const Texture& texture, const Sampler& sampler,
                              std::uint64_t key, double least_uv_lod, float lod_bias, FrameStats& stats) {
  const auto start = Clock::now();
  const Scene& scene = *prepared.scene;
  const bool needs_mipmaps = sampler.mipmaps;
  auto found = textures_.find(key);
  if (found != textures_.end()) {
    const GpuTexture& gpu = found->second;
    // A texture uploaded from a coarser level than this frame may sample is uploaded again; a sampler without
    // mipmaps samples level 0 only.
    const bool fine_enough =
        gpu.first_level == 0 ||
        (needs_mipmaps && skippable_levels(least_uv_lod, lod_bias, gpu.width, gpu.height,
                                           static_cast<std::size_t>(gpu.first_level) + 1) >= gpu.first_level);
    if ((gpu.mipmapped || !needs_mipmaps) && fine_enough) {
      ++stats.textures_reused;
      return gpu.texture.id();
    }
  }
  // Decoded ahead with a chain when any of the key's samplers uses mipmaps; so without one only when none does.
  std::optional<std::vector<Rgba8Image>> ahead;
  if (prepared.decoded_ahead) ahead = prepared.decoded_ahead->take(key);
  // Decoded ahead for other settings (a --texture-filter that asks for mipmaps the file's samplers do not): again.
  if (ahead && needs_mipmaps && ahead->size() == 1 && (ahead->front().width > 1 || ahead->front().height > 1))
    ahead.reset();
  const std::vector<Rgba8Image> levels =
      ahead ? std::move(*ahead) : decode_texture_levels(scene, texture, needs_mipmaps);
  const Rgba8Image& base = levels.front();
  const GlInfo& info = info_;
  if (base.width > info.max_texture_size || base.height > info.max_texture_size) {
    throw BackendError(fmt::format("{}: {}: texture {}x{} exceeds GL_MAX_TEXTURE_SIZE {}", scene.file,
                                   texture.source_path, base.width, base.height, info.max_texture_size));
  }
  const int first_level =
      needs_mipmaps ? skippable_levels(least_uv_lod, lod_bias, base.width, base.height, levels.size()) : 0;
  // A texture first drawn without mipmaps keeps its level 0 and gets the rest of the chain added.
  const bool upgrade = found != textures_.end() && found->second.first_level == 0 && first_level == 0;
  if (!upgrade) {
    found = textures_.insert_or_assign(key, GpuTexture{gl::Texture(api_), false, first_level, base.width, base.height})
                .first;
  }
  GpuTexture& gpu = found->second;
  state_.bind_texture_2d(0, gpu.texture.id());
  upload_texture_levels(levels, static_cast<std::size_t>(first_level), upgrade ? 1 : 0, texture.srgb);
  api_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(levels.size()) - 1 - first_level);
  gpu.mipmapped = levels.size() > 1 || (base.width == 1 && base.height == 1);
  stats.texture_levels_skipped += first_level;
  stats.upload_ms += elapsed_ms(start);
  ++stats.textures_uploaded;
  return gpu.texture.id();
}

// Chain level first_level + k becomes GL level k, from GL level first_gl_level on.
void GpuCaches::upload_texture_levels(const std::vector<Rgba8Image>& levels, std::size_t first_level,
                                      std::size_t first_gl_level, bool srgb) {
  api_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (std::size_t gl_level = first_gl_level; first_level + gl_level < levels.size(); ++gl_level) {
    const Rgba8Image& image = levels[first_level + gl_level];
    // Colour textures are decoded from sRGB by the GPU; data textures (metallic-roughness, occlusion) are not.
    api_.TexImage2D(GL_TEXTURE_2D, static_cast<GLint>(gl_level), srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, image.width,
                    image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  }
}

GLuint GpuCaches::sampler_for(const Sampler& sampler, float lod_bias) {
  const std::uint32_t key = sampler_key(sampler);
  auto found = samplers_.find(key);
  if (found == samplers_.end()) found = samplers_.emplace(key, GpuSampler{make_sampler(sampler), 0.0f}).first;
  GpuSampler& gpu = found->second;
  if (gpu.lod_bias != lod_bias) {
    api_.SamplerParameterf(gpu.sampler.id(), GL_TEXTURE_LOD_BIAS, lod_bias);
    gpu.lod_bias = lod_bias;
  }
  return gpu.sampler.id();
}

gl::Sampler GpuCaches::make_sampler(const Sampler& sampler) {
  gl::Sampler gpu(api_);
  api_.SamplerParameteri(gpu.id(), GL_TEXTURE_WRAP_S, static_cast<GLint>(gl_wrap(sampler.wrap_s)));
  api_.SamplerParameteri(gpu.id(), GL_TEXTURE_WRAP_T, static_cast<GLint>(gl_wrap(sampler.wrap_t)));
  api_.SamplerParameteri(gpu.id(), GL_TEXTURE_MAG_FILTER, static_cast<GLint>(gl_filter(sampler.mag)));
  api_.SamplerParameteri(gpu.id(), GL_TEXTURE_MIN_FILTER, static_cast<GLint>(gl_min_filter(sampler)));
  // GL_TEXTURE_MAX_ANISOTROPY (GL 4.6, EXT/ARB_texture_filter_anisotropic), where the GL has it.
  const int max_anisotropy = info_.max_anisotropy;
  if (sampler.max_anisotropy > 1.0 && max_anisotropy > 1) {
    api_.SamplerParameterf(gpu.id(), GL_TEXTURE_MAX_ANISOTROPY,
                           static_cast<float>(std::min<double>(sampler.max_anisotropy, max_anisotropy)));
  }
  return gpu;
}

}  // namespace glint
