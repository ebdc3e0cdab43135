#pragma once
// The resolved settings of a render: what the render options table (render_options.h) produces once every
// layer (a scene's render block, the command line, later a batch job) is merged and checked. Split by who
// consumes them: LoadOptions (the loaders), CameraSettings (camera maths), FrameSettings (the GL frame),
// OutputSettings (the encoders) and BackendSettings (context creation). In-class defaults are glint's defaults;
// the --help texts are derived from them.
#include <algorithm>
#include <cstddef>
#include <glm/glm.hpp>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// The largest image side any option, scene or loader may ask for; the GL's own limit is checked by the renderer.
inline constexpr int max_image_size = 65536;

enum class Precision { rgba8, rgba16f, rgba32f };
enum class Transfer { srgb, gamma };
// The tone map of display outputs (PNG, TIFF, JPEG), applied to linear colour before the transfer curve
// (image/tone_map.h); EXR is never tone-mapped.
enum class ToneMap { none, reinhard, aces, khronos_neutral };
enum class ExrType { half, float32 };
enum class BackendKind { automatic, egl_device, egl_surfaceless, egl_pbuffer, osmesa };
// How glTF point and spot lights fall off with distance (see loaders/gltf/gltf_scene.h).
enum class LightFalloff { gltf, phong };
// What --auto-quality aims for: PSNR against the reference engine of at least `bound` dB (psnr:45), or no 8-bit
// level off by more than `bound` (levels:1).
struct QualityTarget {
  enum class Measure { psnr, levels };
  Measure measure = Measure::psnr;
  double bound = 0.0;
};
// "psnr:X" (X > 0) or "levels:N" (N >= 0); nothing for anything else.
std::optional<QualityTarget> parse_quality_target(std::string_view text);

// Which renderer makes the image: the GL rasteriser, or the CPU reference engine (reference/reference_renderer.h).
enum class Engine { gl, reference };
// One texture filter for every texture, replacing each sampler's own (shading/texture_decode.h, effective_sampler).
enum class TextureFilter { nearest, bilinear, trilinear, anisotropic };
// Where the GL engine evaluates the lights: per fragment (Phong shading), or per vertex (Gouraud).
enum class Lighting { fragment, vertex };
// The presets of the quality knobs (render_options.h, preset_settings; docs/quality.md, "Quality presets").
enum class Quality { draft, preview, final, reference };
// The ground-truth passes a frame can hold beside its colour (docs/passes.md): drawn in the same frame, aligned pixel
// for pixel, computed only where asked for.
enum class PassKind {
  depth,
  distance,
  normal,
  geometric_normal,
  position,
  uv,
  instance_id,
  material_id,
  mesh_id,
  albedo,
  coverage
};
// The space the normal passes are written in.
enum class NormalSpace { world, view };

std::string_view to_string(Precision);
std::string_view to_string(Transfer);
std::string_view to_string(ToneMap);
std::string_view to_string(ExrType);
std::string_view to_string(BackendKind);
std::string_view to_string(LightFalloff);
std::string_view to_string(Engine);
std::string_view to_string(TextureFilter);
std::string_view to_string(Lighting);
std::string_view to_string(Quality);
std::string_view to_string(PassKind);
std::string_view to_string(NormalSpace);
std::optional<Precision> parse_precision(std::string_view);
std::optional<Transfer> parse_transfer(std::string_view);
std::optional<ExrType> parse_exr_type(std::string_view);
std::optional<BackendKind> parse_backend(std::string_view);
std::optional<LightFalloff> parse_light_falloff(std::string_view);
std::optional<Engine> parse_engine(std::string_view);
std::optional<TextureFilter> parse_texture_filter(std::string_view);
std::optional<Lighting> parse_lighting(std::string_view);
std::optional<Quality> parse_quality(std::string_view);

// Every spelling of an enum, in declaration order: the table derives its help texts and messages from these.
std::vector<std::string_view> spellings(Precision);
std::vector<std::string_view> spellings(Transfer);
std::vector<std::string_view> spellings(ToneMap);
std::vector<std::string_view> spellings(ExrType);
std::vector<std::string_view> spellings(BackendKind);
std::vector<std::string_view> spellings(LightFalloff);
std::vector<std::string_view> spellings(Engine);
std::vector<std::string_view> spellings(TextureFilter);
std::vector<std::string_view> spellings(Lighting);
std::vector<std::string_view> spellings(Quality);
std::vector<std::string_view> spellings(PassKind);
std::vector<std::string_view> spellings(NormalSpace);

// The most pixels a texture may have before it is refused, undecoded (docs/robustness.md, "Bad and hostile files"):
// 8192 x 8192, 256 MiB as RGBA8 and 341 MiB with its mip chain.
inline constexpr int default_max_texture_pixels = 8192 * 8192;
inline constexpr int largest_max_texture_pixels = 1 << 30;

// The most elements one glTF accessor may have, and the most instances a scene may place, before the file is refused
// (docs/robustness.md, "Bad and hostile files"): an accessor without a bufferView costs memory its file never paid for
// (a 1 KB file declaring 2^26 elements took 6 GB), so its count is checked before anything is allocated. 2^24: 16.7
// million vertices, 400 MB as three floats each.
inline constexpr int default_max_vertices = 1 << 24;
inline constexpr int largest_max_vertices = std::numeric_limits<int>::max();

// The longest string or number a JSON scene or a batch manifest line may hold, as written: their strings are names,
// paths and keywords, and a longer token is refused before it is parsed (docs/robustness.md, "Bad and hostile files").
// glTF files, whose data: URIs are legitimately hundreds of megabytes, have no such limit.
inline constexpr std::size_t max_json_token_bytes = std::size_t{1} << 20;

// What a scene file yields: given to the loaders before the scene (and so its render block) exists.
struct LoadOptions {
  std::vector<std::string> set_overrides;               // --set PATH=VALUE (JSON scenes and the built-in scene)
  std::optional<int> scene_index;                       // --scene N (glTF: which of `scenes`; default: `scene`, else 0)
  std::optional<std::string> camera;                    // --camera NAME|INDEX (glTF: default the first camera)
  bool allow_external = false;                          // --allow-external: let a scene's files leave its folder
  LightFalloff light_falloff = LightFalloff::gltf;      // --light-falloff (glTF point and spot lights)
  std::optional<double> time;                           // --time T: glTF animations sampled at T seconds
  std::optional<std::string> animation;                 // --animation NAME|INDEX: only that one (default: all)
  std::optional<int> sphere_segments;                   // --segments N: every built-in sphere's (JSON scenes)
  int max_texture_pixels = default_max_texture_pixels;  // --max-texture-pixels N: larger textures are refused
  int max_vertices = default_max_vertices;              // --max-vertices N: larger accessors and instance lists too
};

// Overrides of the scene's camera; unset members keep the scene's.
struct CameraSettings {
  std::optional<glm::dvec3> look_from, look_at, up;
  std::optional<double> fov;
};

struct FrameSettings {
  std::optional<int> width, height;  // unset: the scene's image size
  // The preset the knobs below started from (preset_settings); the in-class defaults are `final`'s.
  Quality quality = Quality::final;
  // --auto-quality: the CLI chooses the cheapest knobs whose error on a small trial render meets it
  // (cli/auto_quality.h).
  std::optional<std::string> auto_quality;
  Engine engine = Engine::gl;
  // The reference engine: S x S samples per pixel at the centres of an S x S grid of sub-pixels (1: the pixel
  // centre), or with reference_jitter at a seeded random point of each sub-pixel.
  int reference_samples = 8;
  bool reference_jitter = false;
  int msaa = 4;  // GL samples per pixel; 1 = no MSAA target is allocated
  // Supersampling: the frame is rendered ssaa times larger in each axis and box-filtered down in linear float, so
  // that each pixel averages ssaa x ssaa sub-pixel centres (each with its MSAA samples). 1 = off.
  int ssaa = 1;
  Precision precision = Precision::rgba32f;
  Lighting lighting = Lighting::fragment;  // the GL engine's; the reference engine always lights every sample
  // Added to the level of detail of every minified texture lookup: -1 in the final preset, -0.5 in the others, by
  // measurement against the reference engine (docs/quality.md, "Quality presets").
  double texture_lod_bias = -1.0;
  // Unset: each texture is sampled as its sampler says (glTF's samplers; JSON scenes: trilinear).
  std::optional<TextureFilter> texture_filter;
  // Multisample colour and depth storage of one band of rows (docs/dev/architecture.md, "MSAA in bands"). 0, the
  // default, lets the renderer choose by its cost model, at most 6 MiB. A library setting, no render option.
  std::size_t multisample_band_bytes = 0;
  // Leave out the mip levels finer than any pixel samples (docs/dev/architecture.md, "Texture footprint"); the image is
  // the same either way. A library setting, no render option: off, every level is uploaded.
  bool skip_unsampled_texture_levels = true;
  // Draw and resolve the multisample bands only over the pixels the geometry's bounding boxes reach
  // (docs/dev/architecture.md, "MSAA only where the geometry is"); the image is the same either way, up to the rare
  // edge sample that a shifted viewport moves. A library setting, no render option: off, over the whole frame.
  bool multisample_only_where_drawn = true;
  std::optional<glm::dvec4> background;  // unset: the scene's
  bool transparent = false;
  // The passes beside the colour (docs/passes.md), each once, in the order asked for.
  std::vector<PassKind> passes;
  NormalSpace normal_space = NormalSpace::world;
  // The depth and distance passes' value where no surface is: unset, +infinity.
  std::optional<double> depth_background;
  // The reference engine's point in each pixel for the unfiltered passes, GL's window coordinates (x right, y up, 0
  // to 1): unset, the centre. A library setting, no render option: a test sets the GL engine's pass sample
  // (FrameStats::pass_sample_x) here to compare the two at the same point.
  std::optional<glm::dvec2> pass_sample_offset;

  bool wants(PassKind pass) const { return std::find(passes.begin(), passes.end(), pass) != passes.end(); }
};

// How the linear frame becomes file contents (image/image_io.h applies them).
struct OutputSettings {
  Transfer transfer = Transfer::srgb;
  double gamma = 2.2;
  int bit_depth = 8;
  // PNG compression, 0 (stored) to 9: 1 is glint's run-length deflate, 2-9 zlib's levels; 1 by measurement
  // (docs/speed.md, "PNG compression levels"): the built-in scene's 800x600 PNG is 118 KB in ~7 ms at 1, 133 KB in ~26
  // ms at 6 and 130 KB in ~86 ms at 9 (the whole encode).
  int png_level = 1;
  bool dither = true;  // 8-bit outputs: a seeded, deterministic dither (docs/dev/numerics.md, "Dither")
  ExrType exr_type = ExrType::half;
  double exposure = 0.0;             // EV: linear values are scaled by 2^exposure before encoding
  ToneMap tone_map = ToneMap::none;  // display outputs only, after the exposure (image/tone_map.h)
  // A depth or distance pass written as a 16-bit PNG ({pass} templates): NEAR is code 0, FAR 65535 (docs/passes.md,
  // "Files"). Unset: such a PNG is refused, never normalised silently.
  std::optional<glm::dvec2> depth_range;
};

struct BackendSettings {
  BackendKind kind = BackendKind::automatic;
  // An explicit EGL device: only it is tried, so a --device that does not exist is an error rather than a quiet
  // fall back to software rendering (auto then means egl-device). Unset: device 0, and auto goes on to the others.
  std::optional<int> device;
  // Threads for the parallel work (the reference engine, PNG encoding, texture decoding): unset, the CPUs this
  // process may run on (base/threads.h). Never changes a pixel or a byte of an output.
  std::optional<int> threads;
};

struct RenderSettings {
  LoadOptions load;
  CameraSettings camera;
  FrameSettings frame;
  OutputSettings output;
  BackendSettings backend;
};

}  // namespace glint
