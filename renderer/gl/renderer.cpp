// glint::Renderer on OpenGL 3.3 core (4.5 features where present). The only file that turns a Scene into
// GL calls; every state change goes through gl::State.
#include "renderer/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <unordered_map>

#include "renderer/camera.h"
#include "renderer/color.h"
#include "renderer/content_hash.h"
#include "renderer/crate_texture.h"
#include "renderer/errors.h"
#include "renderer/gl/context.h"
#include "renderer/gl/objects.h"
#include "renderer/gl/program.h"
#include "renderer/gl/state.h"
#include "renderer/image_io.h"
#include "renderer/mipmap.h"
#include "renderer/uniform_blocks.h"

namespace glint {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

struct GpuMesh {
  gl::VertexArray vertex_array;
  gl::Buffer vertices, indices;
  GLsizei count = 0;
  bool indexed = false;
  GLenum mode = GL_TRIANGLES;
};

// The off-screen framebuffer of one size, precision and sample count. With MSAA, `multisampled` is drawn
// into and resolved into `resolved`; without it `resolved` is drawn into directly and no MSAA storage
// exists at all.
struct RenderTarget {
  int width = 0, height = 0;
  int requested_samples = 1;  // the cache key
  int samples = 1;            // what the GL allocated (GL_RENDERBUFFER_SAMPLES)
  Precision precision = Precision::rgba32f;
  gl::Framebuffer multisampled, resolved;
  gl::Renderbuffer multisampled_color, multisampled_depth, resolved_color, resolved_depth;
};

GLenum color_format(Precision precision) {
  switch (precision) {
    case Precision::rgba8: return GL_SRGB8_ALPHA8;
    case Precision::rgba16f: return GL_RGBA16F;
    case Precision::rgba32f: return GL_RGBA32F;
  }
  return GL_RGBA32F;
}

GLenum gl_mode(PrimitiveMode mode) {
  switch (mode) {
    case PrimitiveMode::triangles: return GL_TRIANGLES;
    case PrimitiveMode::lines: return GL_LINES;
    case PrimitiveMode::points: return GL_POINTS;
  }
  return GL_TRIANGLES;
}

glm::vec4 to_vec4(const glm::dvec3& v, double w = 0.0) { return glm::vec4(glm::dvec4(v, w)); }

std::uint64_t mesh_key(const Mesh& mesh) {
  ContentHash hash;
  hash.add_values(std::span<const Vertex>(mesh.vertices));
  hash.add("|indices|");
  hash.add_values(std::span<const std::uint32_t>(mesh.indices));
  hash.add(fmt::format("|mode {}", static_cast<int>(mesh.mode)));
  return hash.value();
}

}  // namespace

struct Renderer::Impl {
  Impl(BackendKind backend, int device) : context(gl::create_context(backend, device)), api(context->api()), state(api) {
    if (context->info().clip_control) api.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    GLint alignment = 256;
    api.GetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &alignment);
    object_stride = (sizeof(ObjectBlock) + static_cast<std::size_t>(alignment) - 1) /
                    static_cast<std::size_t>(alignment) * static_cast<std::size_t>(alignment);
    frame_buffer = gl::Buffer(api);
    object_buffer = gl::Buffer(api);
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

  Image render(const Scene& scene, const RenderSettings& settings, FrameStats& stats);

  const gl::Program& program_for(const ShaderKey& key, FrameStats& stats);
  const GpuMesh& mesh_for(const Mesh& mesh, FrameStats& stats);
  GLuint texture_for(const Scene& scene, const Texture& texture, FrameStats& stats);
  RenderTarget& target_for(int width, int height, Precision precision, int samples);
  void upload_lights(const Scene& scene, const glm::dmat4& view);
  Image read_back(RenderTarget& target);

  std::unique_ptr<gl::Context> context;  // declared first: destroyed after every GL object below
  const gl::Api& api;
  gl::State state;
  std::unordered_map<std::uint32_t, gl::Program> programs;
  std::unordered_map<std::uint64_t, GpuMesh> meshes;
  std::unordered_map<std::uint64_t, gl::Texture> textures;
  std::unique_ptr<RenderTarget> target;
  gl::Buffer frame_buffer, object_buffer, light_buffer;
  std::size_t object_stride = 256;
};

const gl::Program& Renderer::Impl::program_for(const ShaderKey& key, FrameStats& stats) {
  auto found = programs.find(key.packed());
  if (found != programs.end()) {
    ++stats.programs_reused;
    return found->second;
  }
  const auto start = Clock::now();
  gl::Program program =
      gl::build_program(api, shader_source(key, false), shader_source(key, true), key.describe());
  stats.compile_ms += elapsed_ms(start);
  ++stats.programs_compiled;
  return programs.emplace(key.packed(), std::move(program)).first->second;
}

const GpuMesh& Renderer::Impl::mesh_for(const Mesh& mesh, FrameStats& stats) {
  const std::uint64_t key = mesh_key(mesh);
  auto found = meshes.find(key);
  if (found != meshes.end()) {
    ++stats.meshes_reused;
    return found->second;
  }
  const auto start = Clock::now();
  GpuMesh gpu;
  gpu.vertex_array = gl::VertexArray(api);
  gpu.vertices = gl::Buffer(api);
  state.bind_vertex_array(gpu.vertex_array.id());
  state.bind_buffer(GL_ARRAY_BUFFER, gpu.vertices.id());
  api.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
  const auto attribute = [this](GLuint location, GLint components, std::size_t offset) {
    api.EnableVertexAttribArray(location);
    api.VertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                            reinterpret_cast<const void*>(offset));
  };
  attribute(0, 3, offsetof(Vertex, position));
  attribute(1, 3, offsetof(Vertex, normal));
  attribute(2, 2, offsetof(Vertex, uv));
  gpu.indexed = !mesh.indices.empty();
  if (gpu.indexed) {
    gpu.indices = gl::Buffer(api);
    // The element buffer binding is part of the vertex array's state, bound while it is.
    api.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices.id());
    api.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                   mesh.indices.data(), GL_STATIC_DRAW);
  }
  state.bind_vertex_array(0);
  gpu.count = static_cast<GLsizei>(gpu.indexed ? mesh.indices.size() : mesh.vertices.size());
  gpu.mode = gl_mode(mesh.mode);
  stats.upload_ms += elapsed_ms(start);
  ++stats.meshes_uploaded;
  return meshes.emplace(key, std::move(gpu)).first->second;
}

GLuint Renderer::Impl::texture_for(const Scene& scene, const Texture& texture, FrameStats& stats) {
  const auto start = Clock::now();
  ContentHash hash;
  std::string file_bytes;
  if (texture.builtin_crate) {
    hash.add("builtin:crate");
  } else {
    std::ifstream in(texture.file, std::ios::binary);
    file_bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      throw InputError(scene.file, texture.source_path + "/file", "cannot read " + texture.file.string());
    }
    if (!std::filesystem::is_regular_file(texture.file)) {
      throw InputError(scene.file, texture.source_path + "/file", "no such file: " + texture.file.string());
    }
    hash.add("file:");
    hash.add(file_bytes);
  }
  auto found = textures.find(hash.value());
  if (found != textures.end()) {
    ++stats.textures_reused;
    return found->second.id();
  }
  Rgba8Image pixels;
  if (texture.builtin_crate) {
    pixels = make_crate_texture();
  } else {
    try {
      pixels = read_texture_rgba8(texture.file);
    } catch (const InputError& failure) {
      throw InputError(scene.file, texture.source_path + "/file", failure.message());
    }
  }
  const GlInfo& info = context->info();
  if (pixels.width > info.max_texture_size || pixels.height > info.max_texture_size) {
    throw BackendError(fmt::format("{}: {}: texture {}x{} exceeds GL_MAX_TEXTURE_SIZE {}", scene.file,
                                   texture.source_path, pixels.width, pixels.height, info.max_texture_size));
  }
  gl::Texture gpu(api);
  state.bind_texture_2d(0, gpu.id());
  api.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const std::vector<Rgba8Image> chain = build_mip_chain(pixels);
  std::vector<unsigned char> bottom_up;
  for (std::size_t level = 0; level < chain.size(); ++level) {
    // Image rows are top first; GL's t = 0 is the first row uploaded. JSON scenes follow the tutorial:
    // UV (0,0) is the picture's bottom-left corner, so the rows go up bottom first.
    const Rgba8Image& image = chain[level];
    const std::size_t row = static_cast<std::size_t>(image.width) * 4;
    bottom_up.resize(image.rgba.size());
    for (int y = 0; y < image.height; ++y) {
      std::copy_n(image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(image.height - 1 - y)), row,
                  bottom_up.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
    }
    api.TexImage2D(GL_TEXTURE_2D, static_cast<GLint>(level), GL_SRGB8_ALPHA8, image.width, image.height, 0, GL_RGBA,
                   GL_UNSIGNED_BYTE, bottom_up.data());
  }
  api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(chain.size() - 1));
  api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  stats.upload_ms += elapsed_ms(start);
  ++stats.textures_uploaded;
  return textures.emplace(hash.value(), std::move(gpu)).first->second.id();
}

RenderTarget& Renderer::Impl::target_for(int width, int height, Precision precision, int samples) {
  if (target && target->width == width && target->height == height && target->precision == precision &&
      target->requested_samples == samples) {
    return *target;
  }
  target.reset();  // frees the old storage before allocating the new
  auto made = std::make_unique<RenderTarget>();
  made->width = width;
  made->height = height;
  made->precision = precision;
  const GLenum format = color_format(precision);
  const auto storage = [this](gl::Renderbuffer& buffer, GLenum internal_format, int sample_count, int w, int h) {
    buffer = gl::Renderbuffer(api);
    state.bind_renderbuffer(buffer.id());
    if (sample_count > 1) {
      api.RenderbufferStorageMultisample(GL_RENDERBUFFER, sample_count, internal_format, w, h);
    } else {
      api.RenderbufferStorage(GL_RENDERBUFFER, internal_format, w, h);
    }
  };
  const auto attach = [this](gl::Framebuffer& framebuffer, const gl::Renderbuffer& color,
                             const gl::Renderbuffer* depth) {
    framebuffer = gl::Framebuffer(api);
    state.bind_framebuffer(GL_DRAW_FRAMEBUFFER, framebuffer.id());
    api.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color.id());
    if (depth) api.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth->id());
    const GLenum status = api.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw BackendError(fmt::format("framebuffer incomplete (status 0x{:x})", status));
    }
  };
  if (samples > 1) {
    storage(made->multisampled_color, format, samples, width, height);
    GLint allocated = samples;
    api.GetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &allocated);
    made->samples = std::max(1, static_cast<int>(allocated));
    storage(made->multisampled_depth, GL_DEPTH_COMPONENT32F, samples, width, height);
    attach(made->multisampled, made->multisampled_color, &made->multisampled_depth);
    storage(made->resolved_color, format, 1, width, height);
    attach(made->resolved, made->resolved_color, nullptr);
  } else {
    storage(made->resolved_color, format, 1, width, height);
    storage(made->resolved_depth, GL_DEPTH_COMPONENT32F, 1, width, height);
    attach(made->resolved, made->resolved_color, &made->resolved_depth);
  }
  made->requested_samples = samples;
  target = std::move(made);
  return *target;
}

void Renderer::Impl::upload_lights(const Scene& scene, const glm::dmat4& view) {
  std::vector<LightUniform> ordered;
  const glm::dmat3 rotation(view);
  for (LightType type : {LightType::point, LightType::directional, LightType::spot}) {
    for (const Light& light : scene.lights) {
      if (light.type != type) continue;
      LightUniform uniform;
      // Positions move to view space in double, so far-away scenes lose nothing before the float rounding.
      uniform.position = glm::vec4(glm::dvec4(glm::dvec3(view * glm::dvec4(light.position, 1.0)), 1.0));
      uniform.intensities = to_vec4(light.intensities);
      uniform.params = glm::vec4(static_cast<float>(light.attenuation), static_cast<float>(light.ambient_coefficient), 0, 0);
      if (type == LightType::directional) {
        uniform.direction = to_vec4(glm::normalize(rotation * -light.direction));
      } else if (type == LightType::spot) {
        uniform.direction = to_vec4(glm::normalize(rotation * light.direction), std::cos(glm::radians(light.cone_angle_deg)));
      }
      ordered.push_back(uniform);
    }
  }
  ordered.emplace_back();  // the block's padding member
  state.bind_buffer(GL_UNIFORM_BUFFER, light_buffer.id());
  api.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(ordered.size() * sizeof(LightUniform)), ordered.data(),
                 GL_DYNAMIC_DRAW);
}

Image Renderer::Impl::read_back(RenderTarget& render_target) {
  const int width = render_target.width;
  const int height = render_target.height;
  if (render_target.samples > 1) {
    state.bind_framebuffer(GL_READ_FRAMEBUFFER, render_target.multisampled.id());
    state.bind_framebuffer(GL_DRAW_FRAMEBUFFER, render_target.resolved.id());
    api.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  state.bind_framebuffer(GL_READ_FRAMEBUFFER, render_target.resolved.id());
  api.ReadBuffer(GL_COLOR_ATTACHMENT0);
  api.PixelStorei(GL_PACK_ALIGNMENT, 1);
  Image image(width, height);
  const std::size_t row_floats = static_cast<std::size_t>(width) * 4;
  if (render_target.precision == Precision::rgba8) {
    std::vector<unsigned char> bytes(image.rgba.size());
    api.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    float decode[256];
    for (int code = 0; code < 256; ++code) decode[code] = static_cast<float>(srgb_decode(code / 255.0));
    for (int y = 0; y < height; ++y) {
      const unsigned char* source = bytes.data() + row_floats * static_cast<std::size_t>(height - 1 - y);
      float* destination = image.pixel(0, y);
      for (std::size_t i = 0; i < row_floats; ++i) {
        destination[i] = (i % 4 == 3) ? static_cast<float>(source[i]) / 255.0f : decode[source[i]];
      }
    }
  } else {
    std::vector<float> floats(image.rgba.size());
    api.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, floats.data());
    for (int y = 0; y < height; ++y) {
      std::copy_n(floats.data() + row_floats * static_cast<std::size_t>(height - 1 - y), row_floats, image.pixel(0, y));
    }
  }
  const GLenum error = api.GetError();
  if (error != GL_NO_ERROR) throw BackendError(fmt::format("GL error 0x{:x} while rendering", error));
  return image;
}

Image Renderer::Impl::render(const Scene& scene, const RenderSettings& settings, FrameStats& stats) {
  context->make_current();
  state.invalidate();
  const GlInfo& info = context->info();
  const int width = settings.width.value_or(scene.image.width);
  const int height = settings.height.value_or(scene.image.height);
  const int limit = std::min({info.max_renderbuffer_size, info.max_viewport_width, info.max_viewport_height});
  if (width > limit || height > limit) {
    throw BackendError(fmt::format("image {}x{} exceeds this GL's limit of {} pixels per side ({})", width,
                                   height, limit, info.renderer),
                       "render smaller, or tile the image");
  }
  for (LightType type : {LightType::point, LightType::directional, LightType::spot}) {
    const auto count = std::count_if(scene.lights.begin(), scene.lights.end(),
                                     [type](const Light& light) { return light.type == type; });
    if (count > max_lights_per_type) {
      throw InputError(scene.file, "/lights",
                       fmt::format("{} lights of one type; glint supports at most {}", count, max_lights_per_type));
    }
  }
  const int samples = settings.msaa > 1 ? std::min(settings.msaa, std::max(1, info.max_samples)) : 1;

  const Camera camera = effective_camera(scene.camera, settings);
  const DepthConvention depth = info.clip_control ? DepthConvention::reversed_zero_to_one : DepthConvention::standard;
  const glm::dmat4 view = view_matrix(camera);
  FrameBlock frame_block;
  frame_block.projection = glm::mat4(projection_matrix(camera, static_cast<double>(width) / height, depth));

  // Programs, meshes and textures for what the instances use, nothing else.
  const auto upload_start = Clock::now();
  std::vector<std::uint8_t> object_bytes(object_stride * scene.instances.size());
  struct Draw {
    const gl::Program* program;
    const GpuMesh* mesh;
    GLuint texture;
  };
  std::vector<Draw> draws;
  double nested_ms = 0;  // compile and texture/mesh time measured inside this loop, not double-counted
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    const Material& material = scene.materials.at(instance.material);
    const ShaderKey key = shader_key(scene, material, camera.projection);
    if (std::find(stats.variants.begin(), stats.variants.end(), key) == stats.variants.end()) stats.variants.push_back(key);
    const double before = stats.compile_ms + stats.upload_ms;
    Draw draw{&program_for(key, stats), &mesh_for(scene.meshes.at(instance.mesh), stats), 0};
    if (material.texture) draw.texture = texture_for(scene, scene.textures.at(*material.texture), stats);
    nested_ms += stats.compile_ms + stats.upload_ms - before;
    draws.push_back(draw);

    ObjectBlock block;
    const glm::dmat4 model_view = view * instance.world;  // in double: camera-relative before rounding
    block.model_view = glm::mat4(model_view);
    block.normal_matrix = glm::mat4(glm::mat3(normal_matrix(glm::dmat3(model_view))));
    block.base_color = to_vec4(material.color, 1.0);
    block.specular = to_vec4(material.specular_color, material.shininess);
    block.emissive = to_vec4(material.emissive);
    std::memcpy(object_bytes.data() + i * object_stride, &block, sizeof(block));
  }
  state.bind_buffer(GL_UNIFORM_BUFFER, frame_buffer.id());
  api.BufferData(GL_UNIFORM_BUFFER, sizeof(frame_block), &frame_block, GL_DYNAMIC_DRAW);
  state.bind_buffer(GL_UNIFORM_BUFFER, object_buffer.id());
  api.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(std::max<std::size_t>(object_bytes.size(), object_stride)),
                 object_bytes.empty() ? nullptr : object_bytes.data(), GL_DYNAMIC_DRAW);
  upload_lights(scene, view);
  RenderTarget& render_target = target_for(width, height, settings.precision, samples);
  stats.upload_ms += elapsed_ms(upload_start) - nested_ms;

  const auto draw_start = Clock::now();
  state.bind_framebuffer(GL_DRAW_FRAMEBUFFER,
                         render_target.samples > 1 ? render_target.multisampled.id() : render_target.resolved.id());
  state.viewport(width, height);
  // rgba8: the GPU encodes linear fragment values to sRGB on write (and decodes for the MSAA resolve).
  state.enable(GL_FRAMEBUFFER_SRGB, settings.precision == Precision::rgba8);
  state.enable(GL_DEPTH_TEST, true);
  state.enable(GL_CULL_FACE, false);  // the tutorial draws both sides; lighting decides what a back face shows
  state.depth_func(depth == DepthConvention::reversed_zero_to_one ? GL_GREATER : GL_LESS);
  api.DepthMask(GL_TRUE);
  const glm::dvec4 background = settings.background.value_or(scene.image.background);
  const GLfloat clear_color[4] = {static_cast<float>(background.x), static_cast<float>(background.y),
                                  static_cast<float>(background.z),
                                  settings.transparent ? 0.0f : static_cast<float>(background.w)};
  const GLfloat clear_depth = depth == DepthConvention::reversed_zero_to_one ? 0.0f : 1.0f;
  api.ClearBufferfv(GL_COLOR, 0, clear_color);
  api.ClearBufferfv(GL_DEPTH, 0, &clear_depth);
  api.BindBufferRange(GL_UNIFORM_BUFFER, static_cast<GLuint>(BlockBinding::frame), frame_buffer.id(), 0, sizeof(FrameBlock));
  api.BindBufferRange(GL_UNIFORM_BUFFER, static_cast<GLuint>(BlockBinding::lights), light_buffer.id(), 0,
                      static_cast<GLsizeiptr>(sizeof(LightUniform) * (scene.lights.size() + 1)));
  for (std::size_t i = 0; i < draws.size(); ++i) {
    const Draw& draw = draws[i];
    state.use_program(draw.program->id());
    api.BindBufferRange(GL_UNIFORM_BUFFER, static_cast<GLuint>(BlockBinding::object), object_buffer.id(),
                        static_cast<GLintptr>(i * object_stride), sizeof(ObjectBlock));
    if (draw.texture) state.bind_texture_2d(0, draw.texture);
    state.bind_vertex_array(draw.mesh->vertex_array.id());
    if (draw.mesh->indexed) {
      api.DrawElements(draw.mesh->mode, draw.mesh->count, GL_UNSIGNED_INT, nullptr);
    } else {
      api.DrawArrays(draw.mesh->mode, 0, draw.mesh->count);
    }
  }
  api.Finish();  // so that draw time is the GPU's work, not deferred into the readback
  stats.draw_ms += elapsed_ms(draw_start);

  const auto readback_start = Clock::now();
  Image image = read_back(render_target);
  stats.readback_ms += elapsed_ms(readback_start);
  stats.width = width;
  stats.height = height;
  stats.samples = render_target.samples;
  stats.precision = settings.precision;
  return image;
}

Renderer::Renderer(BackendKind backend, int device) : impl_(std::make_unique<Impl>(backend, device)) {}
Renderer::~Renderer() = default;
const GlInfo& Renderer::gl_info() const { return impl_->context->info(); }

Image Renderer::render(const Scene& scene, const RenderSettings& settings, FrameStats* stats) {
  FrameStats local;
  return impl_->render(scene, settings, stats ? *stats : local);
}

}  // namespace glint
