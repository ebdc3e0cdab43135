#pragma once
// The GL objects a Renderer keeps from frame to frame: compiled programs, uploaded meshes, textures and samplers,
// each found again by a key of its content (docs/dev/architecture.md, "How it renders"), so that a second frame of
// the same scene compiles and uploads nothing. Used by renderer.cpp alone; its own file so that the frame's passes and
// targets (renderer.cpp) and what they draw with stay apart.
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <unordered_map>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/gl/gl_info.h"
#include "renderer/gl/objects.h"
#include "renderer/gl/program.h"
#include "renderer/gl/state.h"
#include "renderer/image/image.h"
#include "renderer/render/frame_plan.h"
#include "renderer/render/frame_stats.h"
#include "renderer/render/prepared_scene.h"
#include "renderer/render/shader_key.h"
#include "renderer/scene/scene.h"

namespace glint {

// The per-instance vertex attributes (shaders/phong.vert): a mat4 then a mat3, a location per column.
inline constexpr GLuint first_instance_location = 6;
inline constexpr GLuint end_instance_location = first_instance_location + 4 + 3;
inline constexpr GLuint instance_ids_location = end_instance_location;  // 13: three uint32 per instance

struct GpuMesh {
  gl::VertexArray vertex_array;
  gl::Buffer vertices, indices;
  gl::Buffer tangents;  // glTF's TANGENT, attribute 5, where the mesh has them
  GLsizei count = 0;
  bool indexed = false;
  GLenum mode = GL_TRIANGLES;
  glm::dvec3 box_low{0.0}, box_high{0.0};  // the vertices' bounding box
  bool empty = true;                       // no vertices
  glm::dvec3 box_centre() const { return 0.5 * (box_low + box_high); }
};

// A texture as one draw samples it.
struct BoundTexture {
  GLuint texture = 0;
  GLuint sampler = 0;
  bool operator==(const BoundTexture&) const = default;
};

class GpuCaches {
 public:
  // `api`, `state` and `info` are the renderer's, and outlive the caches.
  GpuCaches(const gl::Api& api, gl::State& state, const GlInfo& info) : api_(api), state_(state), info_(info) {}
  GpuCaches(const GpuCaches&) = delete;
  GpuCaches& operator=(const GpuCaches&) = delete;

  const gl::Program& program_for(const ShaderKey& key, FrameStats& stats);
  const GpuMesh& mesh_for(const Mesh& mesh, std::uint64_t key, FrameStats& stats);
  // Texture `texture` of the prepared scene with the sampler this frame samples it with; `least_uv_lod` bounds the
  // finest level any pixel samples (texture_footprint.h), so that the levels below it need not be uploaded.
  BoundTexture bound_texture(const PreparedScene& prepared, std::size_t texture, double least_uv_lod,
                             const TextureSampling& sampling, FrameStats& stats);

 private:
  struct GpuTexture {
    gl::Texture texture;
    bool mipmapped = false;  // the chain is built only once a use samples with mipmaps
    int first_level = 0;     // the chain level uploaded as GL level 0 (docs/dev/architecture.md, "Texture footprint")
    int width = 0, height = 0;  // of the chain's level 0
  };

  struct GpuSampler {
    gl::Sampler sampler;
    float lod_bias = 0.0f;  // GL's initial GL_TEXTURE_LOD_BIAS
  };

  GLuint texture_for(const PreparedScene& prepared, const Texture& texture, const Sampler& sampler, std::uint64_t key,
                     double least_uv_lod, float lod_bias, FrameStats& stats);
  void upload_texture_levels(const std::vector<Rgba8Image>& levels, std::size_t first_level, std::size_t first_gl_level,
                             bool srgb);
  GLuint sampler_for(const Sampler& sampler, float lod_bias);
  gl::Sampler make_sampler(const Sampler& sampler);

  const gl::Api& api_;
  gl::State& state_;
  const GlInfo& info_;
  std::unordered_map<std::uint64_t, gl::Program> programs_;
  std::unordered_map<std::uint64_t, GpuMesh> meshes_;
  std::unordered_map<std::uint64_t, GpuTexture> textures_;
  std::unordered_map<std::uint32_t, GpuSampler> samplers_;
};

}  // namespace glint
