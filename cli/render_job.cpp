#include "cli/render_job.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>

#include "cli/auto_quality.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/stopwatch.h"
#include "renderer/base/threads.h"
#include "renderer/image/image_io.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/render/texture_levels.h"
#include "renderer/shading/camera_record.h"
#include "renderer/shading/pass_samples.h"

namespace glint::cli {
namespace {

// The combinations one render cannot honour, refused before any work is done.
void check_outputs(const RenderSettings& settings, const JobOutputs& outputs) {
  const FrameSettings& frame = settings.frame;
  const OutputSettings& output = settings.output;
  if (frame.precision == Precision::rgba16f && output.bit_depth == 16) {
    // docs/dev/numerics.md, "Half floats": a half framebuffer (11 significant bits, rounding toward zero) is off by up
    // to 11 levels of a 16-bit code; 16-bit output must come from float32.
    throw UsageError(
        "--bit-depth 16 needs a float32 framebuffer: --precision rgba16f would cost up to 11 of its levels",
        "use --precision rgba32f (the default)");
  }
  // The same file twice would be written twice and renamed over itself: a mistake, never what was meant.
  std::set<std::filesystem::path> seen;
  for (const auto& [path, format] : outputs) {
    std::error_code ignored;
    const std::filesystem::path file = std::filesystem::weakly_canonical(path, ignored);
    if (!seen.insert(file.empty() ? std::filesystem::path(path) : file).second)
      throw UsageError(fmt::format("-o {} is given twice", path), "give each output file once");
  }
  if (frame.precision != Precision::rgba8) return;
  for (const auto& [path, format] : outputs) {
    if (format == ImageFormat::exr || output.bit_depth != 8 || output.transfer != Transfer::srgb) {
      // The hint offers only what works: 16-bit output needs float32 (a half framebuffer costs 16-bit levels).
      const bool sixteen_bit = format != ImageFormat::exr && output.bit_depth != 8;
      throw UsageError(fmt::format("--precision rgba8 stores sRGB-encoded 8-bit pixels and cannot give {} ({})", path,
                                   format == ImageFormat::exr ? "EXR is linear float"
                                   : sixteen_bit              ? "16-bit output"
                                                              : "--transfer gamma"),
                       sixteen_bit ? "use --precision rgba32f (the default) for 16-bit output"
                                   : "use --precision rgba16f or rgba32f (the default) for EXR or gamma outputs");
    }
  }
}

// Where the passes asked for go (docs/passes.md, "Files"): every EXR output holds them, a {pass} template splits them
// into files of their own, and a PNG, TIFF or JPEG output holds the colour alone; some output must hold them.
void check_pass_outputs(const Scene& scene, const RenderSettings& settings, const JobOutputs& outputs,
                        const std::vector<OutputContent>& contents) {
  const bool passes = !settings.frame.passes.empty();
  bool some_hold_them = false;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [path, format] = outputs[i];
    switch (contents[i].kind) {
      case OutputContent::Kind::everything:
        // A PNG, TIFF or JPEG holds the colour alone; an EXR every pass too.
        some_hold_them = some_hold_them || (passes && format == ImageFormat::exr);
        break;
      case OutputContent::Kind::color:
        break;
      case OutputContent::Kind::pass: {
        const PassKind pass = contents[i].pass;
        some_hold_them = true;
        if (format == ImageFormat::exr) break;
        if (format == ImageFormat::png && is_integer_pass(pass)) {
          // 16-bit: refused before drawing where the scene has more IDs than a PNG holds.
          const std::size_t most = pass == PassKind::instance_id   ? scene.instances.size()
                                   : pass == PassKind::material_id ? scene.materials.size()
                                                                   : scene.meshes.size();
          if (most > 65535) {
            throw UsageError(fmt::format("-o {}: the scene's {} IDs go up to {}, beyond a 16-bit PNG's 65535", path,
                                         to_string(pass), most),
                             "name the {pass} files .exr (UINT channels)");
          }
          break;
        }
        if (format == ImageFormat::png && (pass == PassKind::depth || pass == PassKind::distance)) {
          if (settings.output.depth_range) break;
          throw UsageError(fmt::format("-o {}: a {} PNG needs --depth-range NEAR,FAR: glint never normalises it "
                                       "silently",
                                       path, to_string(pass)),
                           "give --depth-range, or name the {pass} files .exr (float)");
        }
        throw UsageError(
            fmt::format("-o {}: the {} pass is written as float channels, which only EXR holds", path, to_string(pass)),
            "name the {pass} files .exr (16-bit PNGs hold the IDs, and a depth with --depth-range)");
      }
    }
  }
  if (passes && !some_hold_them && !outputs.empty()) {
    throw UsageError(fmt::format("-o {} cannot hold the passes asked for (--pass {}), and no other output does: only "
                                 "an EXR holds layers",
                                 outputs.front().first, to_string(settings.frame.passes.front())),
                     "add an .exr output, or put {pass} in a name for one file per pass");
  }
}

// Which formats a job writes, for the encoding options that apply to some of them only.
struct OutputKinds {
  bool png = false, tiff = false, jpeg = false, exr = false;
  bool depth_png = false;  // a depth or distance pass as a PNG, which --depth-range scales
};

OutputKinds output_kinds(const JobOutputs& outputs, const std::vector<OutputContent>& contents) {
  OutputKinds kinds;
  for (std::size_t i = 0; i < outputs.size() && i < contents.size(); ++i) {
    const OutputContent& content = contents[i];
    kinds.depth_png =
        kinds.depth_png || (outputs[i].second == ImageFormat::png && content.kind == OutputContent::Kind::pass &&
                            (content.pass == PassKind::depth || content.pass == PassKind::distance));
  }
  for (const auto& [path, format] : outputs) {
    kinds.png = kinds.png || format == ImageFormat::png;
    kinds.exr = kinds.exr || format == ImageFormat::exr;
    kinds.jpeg = kinds.jpeg || format == ImageFormat::jpeg;
    kinds.tiff = kinds.tiff || format == ImageFormat::tiff;
  }
  return kinds;
}

// The formats an encoding option applies to, where none of the job's outputs is one of them; nothing where it
// applies (or is no encoding option). EXR is linear: no transfer curve, no quantisation to dither.
std::optional<std::string_view> formats_it_needs(const OptionRow& row, const OutputKinds& kinds) {
  const std::string_view name = row.name;
  if (name == "bit_depth" && !(kinds.png || kinds.tiff)) return "PNG and TIFF";
  if (name == "png_level" && !kinds.png) return "PNG";
  if (name == "exr_type" && !kinds.exr) return "EXR";
  if ((name == "transfer" || name == "gamma" || name == "dither" || name == "tone_map") &&
      !(kinds.png || kinds.tiff || kinds.jpeg))
    return "PNG, TIFF and JPEG";
  return std::nullopt;
}

// Why option `row` cannot change this render's image or files (docs/cli.md, "Options that cannot apply"), with a
// hint; nothing where it can. The one predicate behind both the refusal of such an option and its absence from the
// command an image records.
struct Inapplicable {
  std::string why;
  std::string hint;
};
std::optional<Inapplicable> why_it_cannot_apply(const OptionRow& row, const RenderSettings& settings,
                                                const OutputKinds& kinds) {
  const Engine engine = settings.frame.engine;
  if (engine == Engine::reference && row.gl_engine_only) {
    return Inapplicable{"does nothing with --engine reference, which computes each sample exactly in double precision",
                        "--reference-samples S sets its samples per pixel"};
  }
  if (engine == Engine::gl && row.reference_engine_only)
    return Inapplicable{"applies to the reference engine only, and this render uses the GL engine",
                        "add --engine reference"};
  const FrameSettings& frame = settings.frame;
  if (row.name == "normal_space" && !frame.wants(PassKind::normal) && !frame.wants(PassKind::geometric_normal))
    return Inapplicable{"applies to the normal and geometric-normal passes only, and this render writes neither",
                        "add --pass normal"};
  if (row.name == "depth_range" && !kinds.depth_png)
    return Inapplicable{
        "applies to depth and distance passes written as PNG ({pass} outputs) only, and this render "
        "writes none",
        "add --pass depth and -o 'NAME_{pass}.png'"};
  if (row.name == "depth_background" && !frame.wants(PassKind::depth) && !frame.wants(PassKind::distance))
    return Inapplicable{"applies to the depth and distance passes only, and this render writes neither",
                        "add --pass depth"};
  if (row.name == "gamma" && settings.output.transfer != Transfer::gamma)
    return Inapplicable{"applies to --transfer gamma only, and the transfer is srgb", "add --transfer gamma"};
  if (const std::optional<std::string_view> formats = formats_it_needs(row, kinds))
    return Inapplicable{fmt::format("applies to {} outputs only, and this render writes none", *formats), ""};
  return std::nullopt;
}

// The rule of docs/cli.md, "Options that cannot apply": an option the user gave for this render that cannot change
// its image or its files is an error naming the option and why, never silently ignored. (A value the machine
// cannot give, such as more MSAA samples than the GL has, is a warning instead: render_options_warnings.)
void check_options_take_effect(const RenderOptions& given, const RenderSettings& settings, const JobOutputs& outputs,
                               const std::vector<OutputContent>& contents) {
  const OutputKinds kinds = output_kinds(outputs, contents);
  for (const OptionRow& row : render_option_table()) {
    if (!row.is_set(given)) continue;
    if (settings.frame.auto_quality) {
      if (row.name == "engine" || row.name == "quality") {
        throw UsageError(fmt::format("{} cannot be given with --auto-quality, which chooses the {} itself",
                                     option_flag(row.name), row.name == "engine" ? "engine" : "preset"));
      }
      // --auto-quality chooses the engine: the knobs of either may be the ones it uses.
      if (row.gl_engine_only || row.reference_engine_only) continue;
    }
    if (const std::optional<Inapplicable> inapplicable = why_it_cannot_apply(row, settings, kinds))
      throw UsageError(fmt::format("{} {}", option_flag(row.name), inapplicable->why), inapplicable->hint);
  }
}

// A word as a POSIX shell reads it back: as it is when it holds nothing the shell treats specially, else in single
// quotes (a ' inside written '\'').
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](unsigned char c) {
    return std::isalnum(c) || std::string_view("_./,:=+-@%").find(static_cast<char>(c)) != std::string_view::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The command that makes this image again, byte for byte (docs/cli.md, "What an image records"): the scene, the
// frame's size and every option of the job's layer in the command line's vocabulary (a batch job's keys, an orbit
// view's camera, --camera all's camera, auto-quality's choice in place of --auto-quality). Left out: the outputs,
// and what never changes them (--threads) or only names the machine (--backend, --device; glint:gl_renderer says
// which GL drew it).
std::string reproducing_command(const JobRequest& request, const RenderOptions& layer, const RenderSettings& settings,
                                const JobOutputs& outputs, const std::vector<OutputContent>& contents,
                                const FrameStats& frame) {
  std::vector<std::string> words = {"glint", "render"};
  if (request.scene) words.push_back(request.scene->string());
  words.insert(words.end(), {"-W", std::to_string(frame.width), "-H", std::to_string(frame.height)});
  RenderOptions shown = layer;
  shown.width.reset();
  shown.height.reset();
  shown.threads.reset();
  shown.backend.reset();
  shown.device.reset();
  shown.auto_quality.reset();
  const RenderSettings resolved = resolve_settings(shown);
  const OutputKinds kinds = output_kinds(outputs, contents);
  for (const OptionRow& row : render_option_table()) {
    if (!row.is_set(shown)) continue;
    // What this render did not use (a batch's defaults, knobs auto-quality kept for an engine it did not choose)
    // is left out, so that the command passes the rules of check_options_take_effect.
    if (why_it_cannot_apply(row, settings, kinds)) continue;
    const std::string flag = option_flag(row.name);
    if (row.name == "set") {
      for (const std::string& value : *shown.set) words.insert(words.end(), {flag, value});
    } else if (row.flag) {
      if (row.text(resolved) == "on") words.push_back(flag);
    } else {
      words.insert(words.end(), {flag, row.text(resolved)});
    }
  }
  std::string command;
  for (const std::string& word : words) {
    if (!command.empty()) command += ' ';
    command += shell_word(word);
  }
  return command;
}

std::string reference_engine_name(const ReferenceStats& stats) {
  return fmt::format("glint reference engine (CPU ray caster, double precision, {}x{} {} samples per pixel)",
                     stats.samples_per_axis, stats.samples_per_axis, stats.jittered ? "jittered" : "centred");
}

// The reference engine (docs/dev/reference.md), its rows shown on `progress` where there is one.
Image render_with_reference_engine(const Scene& scene, const RenderSettings& settings, FrameStats& frame,
                                   ReferenceStats& stats, ProgressLine* progress, FramePasses& passes) {
  if (progress) {
    progress->stage(fmt::format("reference engine, {}x{}", frame_size(scene.image, settings.frame).x,
                                frame_size(scene.image, settings.frame).y),
                    0.0);
  }
  ReferenceImage exact = render_reference_exact(
      scene, settings, &stats,
      progress ? std::function<void(double)>([progress](double done) { progress->fraction(done); }) : nullptr);
  Image image = rounded_image(exact);
  passes = std::move(exact.passes);
  frame.width = image.width;
  frame.height = image.height;
  frame.samples = stats.samples_per_axis * stats.samples_per_axis;
  frame.precision = settings.frame.precision;
  frame.upload_ms = stats.build_ms;
  frame.draw_ms = stats.trace_ms;
  frame.anything_drawn = stats.anything_drawn;
  return image;
}

// What the ID passes' values stand for (docs/passes.md, "The passes"): each instance's, material's and mesh's ID
// with where the scene file defines it.
nlohmann::json id_mapping(const Scene& scene) {
  nlohmann::json instances = nlohmann::json::array(), materials = nlohmann::json::array(),
                 meshes = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.instances.size(); ++i) instances.push_back(instance_record(scene, i));
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    materials.push_back({{"id", i + 1}, {"name", scene.materials[i].name}, {"path", scene.materials[i].source_path}});
  for (std::size_t i = 0; i < scene.meshes.size(); ++i)
    meshes.push_back({{"id", i + 1}, {"name", scene.meshes[i].name}, {"path", scene.meshes[i].source_path}});
  return {{"instances", instances}, {"materials", materials}, {"meshes", meshes}};
}

// A warning on stderr, after the job's location where it has one, and in its result.
void warn(std::vector<std::string>& warnings, const std::string& location, std::string warning) {
  print_message("warning", location.empty() ? warning : location + ": " + warning);
  warnings.push_back(std::move(warning));
}

// The options of `options` that choose what a scene file yields: what a cached scene must have been loaded with.
RenderOptions before_load_options(const RenderOptions& options) {
  RenderOptions before;
  for (const OptionRow& row : render_option_table()) {
    if (row.before_load) row.take(before, options);
  }
  return before;
}

}  // namespace

nlohmann::json reference_json(const ReferenceStats& stats) {
  return {{"samples_per_axis", stats.samples_per_axis},
          {"jittered", stats.jittered},
          {"threads", stats.threads},
          {"triangles", stats.triangles},
          {"build_ms", stats.build_ms},
          {"trace_ms", stats.trace_ms}};
}

TemplateValues file_template_values(const std::optional<std::filesystem::path>& file, std::size_t index) {
  TemplateValues values;
  values.index = index;
  values.stem = file ? file->stem().string() : "crates";
  return values;
}

std::vector<std::string> pass_template_names(const std::vector<PassKind>& passes) {
  std::vector<std::string> names{"color"};
  for (const PassKind pass : passes) names.emplace_back(to_string(pass));
  return names;
}

std::vector<std::string> expand_output_templates(const std::vector<std::string>& patterns, const TemplateValues& values,
                                                 const std::vector<PassKind>& passes,
                                                 std::vector<OutputContent>* contents) {
  std::vector<std::string> expanded;
  expanded.reserve(patterns.size());
  for (const std::string& pattern : patterns) {
    if (!template_fields(pattern).pass) {
      expanded.push_back(expand_output_template(pattern, values));
      if (contents) contents->push_back(OutputContent{});
      continue;
    }
    TemplateValues one = values;
    const std::vector<std::string> names = pass_template_names(passes);
    for (std::size_t i = 0; i < names.size(); ++i) {
      one.pass = names[i];
      expanded.push_back(expand_output_template(pattern, one));
      if (contents) {
        contents->push_back(i == 0 ? OutputContent{OutputContent::Kind::color}
                                   : OutputContent{OutputContent::Kind::pass, passes[i - 1]});
      }
    }
  }
  return expanded;
}

TemplateValues template_values(const std::optional<std::filesystem::path>& file, const Scene& scene,
                               const RenderOptions& options, std::size_t index) {
  TemplateValues values = file_template_values(file, index);
  // An unnamed glTF scene is the file's stem, as a user expects; only where the file has several scenes does the
  // index join it, so that two of them never write one file.
  values.scene = values.stem;
  const bool several_scenes = scene.contents.scenes.size() > 1;
  for (const FileItem& item : scene.contents.scenes) {
    if (!item.used) continue;
    if (!item.name.empty())
      values.scene = item.name;
    else if (several_scenes)
      values.scene = fmt::format("{}_scene{}", values.stem, item.index);
  }
  // A glTF file without a camera is framed by glint; a JSON scene always has its camera.
  values.camera = scene_kind(file) == SceneKind::gltf ? "auto" : "default";
  for (const FileItem& item : scene.contents.cameras) {
    if (item.used) values.camera = item.name.empty() ? fmt::format("camera{}", item.index) : item.name;
  }
  if (options.look_from || options.look_at) values.camera = "custom";
  return values;
}

TemplateValues request_template_values(const JobRequest& request, const Scene& scene) {
  TemplateValues values = template_values(request.scene, scene, request.options, request.index);
  values.frame = request.frame;
  return values;
}

std::optional<std::filesystem::path> confinement_folder(const JobRequest& request) {
  if (!request.confined_to || request.options.allow_external.value_or(false)) return std::nullopt;
  return request.confined_to;
}

std::vector<std::string> expand_outputs(const JobRequest& request, const Scene& scene,
                                        const std::vector<PassKind>& passes, std::vector<OutputContent>* contents) {
  return expand_output_templates(request.outputs, request_template_values(request, scene), passes, contents);
}

JobRenderer::LoadedScene& JobRenderer::scene_for(const JobRequest& request, double& load_ms) {
  const auto start = Clock::now();
  const RenderOptions before = before_load_options(request.options);
  for (auto it = scenes_.begin(); it != scenes_.end(); ++it) {
    if (it->file != request.scene || !(it->before_load == before)) continue;
    // Options that do not apply to this kind of scene are refused whether or not it was loaded before.
    check_options_apply(request.options, scene_kind(request.scene),
                        request.scene ? request.scene->string() : std::string(builtin_crates_name));
    scenes_.splice(scenes_.begin(), scenes_, it);
    load_ms += elapsed_ms(start);
    return scenes_.front();
  }
  LoadedScene loaded;
  loaded.file = request.scene;
  loaded.before_load = before;
  if (const std::optional<std::filesystem::path> folder = confinement_folder(request)) {
    // A batch's scene file is opened beneath the working folder; what it names, beneath its own (the loaders).
    const ConfinedFiles working(disk_files(), *folder, false, "the working folder");
    loaded.scene = std::make_shared<const Scene>(load_scene(request.scene, request.options, working));
  } else {
    loaded.scene = std::make_shared<const Scene>(load_scene(request.scene, request.options));
  }
  for (const std::string& warning : loaded.scene->warnings)
    print_message("warning", request.location.empty() ? warning : request.location + ": " + warning);
  scenes_.push_front(std::move(loaded));
  while (scenes_.size() > scenes_kept_) scenes_.pop_back();
  load_ms += elapsed_ms(start);
  return scenes_.front();
}

const Scene& JobRenderer::scene(const JobRequest& request) {
  double load_ms = 0.0;
  return *scene_for(request, load_ms).scene;
}

std::vector<std::string> JobRenderer::outputs_of(const JobRequest& request) {
  bool needs_scene = false, splits_passes = false;
  for (const std::string& pattern : request.outputs) {
    const TemplateFields fields = template_fields(pattern);
    needs_scene = needs_scene || fields.scene || fields.camera;
    splits_passes = splits_passes || fields.pass;
  }
  // A {pass} template names a file per pass, and a scene's render block may ask for passes of its own: those the
  // render will draw are known once the scene is loaded, as render() resolves them.
  needs_scene = needs_scene || splits_passes;
  const std::vector<PassKind> passes = splits_passes ? settings_for_scene(scene(request), request.options).frame.passes
                                                     : request.options.passes.value_or(std::vector<PassKind>{});
  std::vector<std::string> patterns = request.outputs;
  if (request.camera_json) {
    patterns.push_back(*request.camera_json);
    needs_scene =
        needs_scene || template_fields(*request.camera_json).scene || template_fields(*request.camera_json).camera;
  }
  if (needs_scene) {
    return expand_output_templates(patterns, request_template_values(request, scene(request)), passes);
  }
  TemplateValues values = file_template_values(request.scene, request.index);
  values.frame = request.frame;
  return expand_output_templates(patterns, values, passes);
}

JobResult JobRenderer::run(const JobRequest& request) {
  RenderedJob job = render(request);
  try {
    write_outputs(job);
  } catch (...) {
    recycle(std::move(job));
    throw;
  }
  JobResult result = std::move(job.result);
  recycle(std::move(job));  // the next view draws into its frame
  return result;
}

RenderedJob JobRenderer::render(const JobRequest& request) {
  RenderedJob job;
  job.progress = progress_;
  JobResult& result = job.result;
  FrameStats& frame = result.frame;
  double load_ms = 0.0;
  LoadedScene& loaded = scene_for(request, load_ms);
  std::shared_ptr<const Scene> scene_holder = loaded.scene;  // the cache may drop it while this job runs
  const Scene& scene = *scene_holder;
  result.scene = scene_holder;
  result.warnings = scene.warnings;
  const auto settings_start = Clock::now();
  RenderSettings settings = settings_for_scene(scene, request.options);
  if (settings.frame.multisample_band_bytes == 0) settings.frame.multisample_band_bytes = band_bytes_;
  load_ms += elapsed_ms(settings_start);

  JobOutputs& outputs = job.outputs;
  for (const std::string& path : expand_outputs(request, scene, settings.frame.passes, &job.contents))
    outputs.emplace_back(path, output_format(path));
  check_outputs(settings, outputs);
  check_pass_outputs(scene, settings, outputs, job.contents);
  check_options_take_effect(request.must_take_effect, settings, outputs, job.contents);
  if (request.camera_json) {
    if (template_fields(*request.camera_json).pass)
      throw UsageError(
          fmt::format("--camera-json {}: one camera record is written for all the passes", *request.camera_json),
          "leave {pass} out of its name");
    job.camera_json = expand_output_template(*request.camera_json, request_template_values(request, scene));
    for (const auto& output : outputs) {
      if (std::filesystem::absolute(output.first).lexically_normal() ==
          std::filesystem::absolute(*job.camera_json).lexically_normal())
        throw UsageError(fmt::format("--camera-json {} is an output too", *job.camera_json),
                         "give it a .json name of its own");
    }
  }
  job.files = std::make_unique<AtomicOutputs>();
  job.temporaries.reserve(outputs.size());
  for (const auto& output : outputs)
    job.temporaries.push_back(job.files->reserve(output.first, confinement_folder(request)));
  if (job.camera_json) job.camera_json_temporary = job.files->reserve(*job.camera_json, confinement_folder(request));
  // The camera record's instances come from the instance ID pass: drawn for it where not asked for, and not written.
  const bool ids_for_the_record = (job.camera_json || request.coco) && !settings.frame.wants(PassKind::instance_id);
  const auto drawn = [ids_for_the_record](RenderSettings asked) {
    if (ids_for_the_record) asked.frame.passes.push_back(PassKind::instance_id);
    return asked;
  };

  double context_ms = 0.0;
  Image& image = job.image;
  RenderOptions made_with = request.options;  // what glint:command records
  if (settings.frame.engine == Engine::gl) {
    // The textures decode on worker threads while this thread starts the context (docs/dev/architecture.md, "Textures
    // decoded ahead"); the renderer waits for each where it uploads it.
    std::shared_ptr<PreparedScene> prepared = loaded.prepared;
    if (!prepared) {
      prepared = std::make_shared<PreparedScene>(prepare_scene(scene));
      decode_textures_ahead(*prepared, settings.frame.texture_filter, settings.backend.threads);
      loaded.prepared = prepared;
    }
    if (!renderer_) {
      const auto context_start = Clock::now();
      renderer_.emplace(settings.backend);
      backend_ = settings.backend;
      context_ms = elapsed_ms(context_start);
    } else if (settings.backend.kind != backend_.kind || settings.backend.device != backend_.device) {
      throw UsageError("--backend and --device choose the one GL context every job renders with",
                       "give them on the glint batch command line, not in a job");
    }
    result.gl_info = renderer_->gl_info();
    try {
      if (settings.frame.auto_quality) {
        const QualityChoice choice = choose_quality(*renderer_, scene, request.options);
        settings = choice.settings;  // the reference engine where no GL setting is good enough
        made_with = choice.options;
        result.auto_quality = nlohmann::json::parse(choice.report);
        clear_progress_line();
        std::fprintf(stderr, "glint: %s\n", choice.summary.c_str());
      }
      if (settings.frame.engine == Engine::gl) {
        if (progress_) {
          const int ssaa = std::max(1, settings.frame.ssaa);
          progress_->stage(fmt::format("drawing {}x{}{}", frame_size(scene.image, settings.frame).x,
                                       frame_size(scene.image, settings.frame).y,
                                       ssaa > 1 ? fmt::format(" at {}x{} samples", ssaa, ssaa) : ""));
        }
        image = render_encoding_png(*prepared, drawn(settings), outputs, job);
        job.passes = renderer_->take_passes();
        // A value the machine cannot give is a warning, not an error (docs/cli.md, "Options that cannot apply").
        if (settings.frame.msaa > 1 && frame.samples < settings.frame.msaa) {
          warn(result.warnings, request.location,
               fmt::format("--msaa {}: this GL gives at most {} samples per pixel (GL_MAX_SAMPLES, "
                           "GL_MAX_COLOR_TEXTURE_SAMPLES), which the frame has",
                           settings.frame.msaa, frame.samples));
        }
      }
    } catch (const ContextLostError&) {
      renderer_.reset();  // its GL objects are gone: the next job starts a new context
      throw;
    }
    // The GL holds the textures now: the decoded levels would only cost memory over a long batch.
    prepared->decoded_ahead.reset();
  }
  if (settings.frame.engine == Engine::reference) {
    image =
        render_with_reference_engine(scene, drawn(settings), frame, result.reference.emplace(), progress_, job.passes);
    result.gl_info = GlInfo{};
    result.gl_info.renderer = reference_engine_name(*result.reference);
    result.gl_info.vendor = "glint";
    for (const std::string& warning : result.reference->warnings) warn(result.warnings, request.location, warning);
  }
  if (request.coco)
    result.coco = coco_image(scene, job.passes, request.index, outputs.front().first, request.coco_categories);
  if (job.camera_json || request.coco) {
    if (job.camera_json) job.camera_json_text = camera_record(scene, settings, job.passes).dump(2) + "\n";
    if (ids_for_the_record) {
      std::erase_if(job.passes.layers, [](const PassLayer& layer) { return layer.pass == PassKind::instance_id; });
    }
  }
  if (!frame.anything_drawn) {
    // An empty view can be intended (a background plate), so the image is still written; but never silently.
    warn(result.warnings, request.location,
         "nothing was drawn: no geometry reaches the view (outside the frustum or culled), every pixel is the "
         "background; check the camera (glint info shows it)");
  }

  EncodeOptions& encode = job.encode;
  encode = encode_options(settings, scene);
  encode.metadata = {{"Software", fmt::format("glint {}", GLINT_VERSION)},
                     {"glint:scene", scene.file},
                     {"glint:settings", settings_summary(settings, frame)},
                     {"glint:command", reproducing_command(request, made_with, settings, outputs, job.contents, frame)},
                     {"glint:gl_renderer", result.gl_info.renderer}};
  const FrameSettings& frame_settings = settings.frame;
  if (frame_settings.wants(PassKind::instance_id) || frame_settings.wants(PassKind::material_id) ||
      frame_settings.wants(PassKind::mesh_id))
    encode.metadata["glint:ids"] = id_mapping(scene).dump();
  for (const auto& [key, value] : request.metadata) encode.metadata[key] = value;
  result.timings =
      Timings{0.0, context_ms, load_ms, frame.compile_ms, frame.upload_ms, frame.draw_ms, frame.readback_ms, 0.0, 0.0};
  result.settings = settings;
  return job;
}

EncodeOptions JobRenderer::encode_options(const RenderSettings& settings, const Scene& scene) {
  EncodeOptions encode(settings.output);
  encode.threads = worker_threads(settings.backend.threads);
  const glm::dvec4 background = settings.frame.background.value_or(scene.image.background);
  encode.write_alpha = settings.frame.transparent || background.w < 1.0;
  return encode;
}

// A PNG output's image data is made while the frame is drawn, band by band (docs/dev/architecture.md, "Encoding while
// drawing"); the pixels and the file are the same as when it is made after.
Image JobRenderer::render_encoding_png(const PreparedScene& prepared, const RenderSettings& settings,
                                       const JobOutputs& outputs, RenderedJob& job) {
  FrameStats& frame = job.result.frame;
  const EncodeOptions encode = encode_options(settings, *prepared.scene);
  const bool png_wanted =
      std::any_of(outputs.begin(), outputs.end(), [](const auto& output) { return output.second == ImageFormat::png; });
  const bool streamed = png_wanted && StreamedPngData::can_serve(encode);
  if (!streamed && !progress_) return renderer_->render(prepared, settings, &frame);
  std::unique_ptr<StreamedPngData>& made = job.png_made_while_drawn;
  return renderer_->render(prepared, settings, &frame, [&](const Image& partial, int final_rows) {
    if (final_rows == Renderer::frame_abandoned) {
      if (made) made->abandon();
      return;
    }
    if (progress_ && partial.height > 0) progress_->fraction(static_cast<double>(final_rows) / partial.height);
    if (!streamed) return;
    if (!made) made = std::make_unique<StreamedPngData>(partial, encode);
    made->rows_final(final_rows);
  });
}

void JobRenderer::recycle(RenderedJob&& job) {
  job.png_made_while_drawn.reset();  // its threads read the frame's buffer
  if (renderer_ && !job.image.empty()) renderer_->recycle(std::move(job.image));
  if (renderer_ && !job.passes.empty()) renderer_->recycle(std::move(job.passes));
}

void JobRenderer::write_outputs(RenderedJob& job) {
  const auto encode_start = Clock::now();
  for (std::size_t i = 0; i < job.outputs.size(); ++i) {
    if (job.progress) job.progress->stage(fmt::format("encoding {}", job.outputs[i].first));
    const OutputContent& content = job.contents[i];
    if (content.kind == OutputContent::Kind::pass) {
      write_pass_image(job.passes, content.pass, job.temporaries[i], job.outputs[i].second, job.encode);
    } else {
      const bool with_passes = content.kind == OutputContent::Kind::everything && !job.passes.empty();
      write_image(job.image, job.temporaries[i], job.outputs[i].second, job.encode, job.png_made_while_drawn.get(),
                  with_passes ? &job.passes : nullptr);
    }
  }
  job.png_made_while_drawn.reset();
  if (job.camera_json) {
    if (job.progress) job.progress->stage(fmt::format("writing {}", *job.camera_json));
    std::ofstream out(job.camera_json_temporary, std::ios::binary);
    out << job.camera_json_text;
    out.close();
    if (!out) throw OutputError(*job.camera_json, "cannot write: " + std::generic_category().message(errno));
  }
  job.files->commit();
  job.result.timings.encode_ms = elapsed_ms(encode_start);
  for (const auto& output : job.outputs) job.result.written.push_back(output.first);
  if (job.camera_json) job.result.written.push_back(*job.camera_json);
}

}  // namespace glint::cli
