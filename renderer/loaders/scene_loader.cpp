#include "renderer/loaders/scene_loader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <new>
#include <string>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/gltf_scene.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/scene_validate.h"

namespace glint {

SceneKind scene_kind(const std::optional<std::filesystem::path>& file) {
  if (!file) return SceneKind::builtin;
  std::string extension = file->extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".json") return SceneKind::json;
  if (extension == ".gltf" || extension == ".glb") return SceneKind::gltf;
  throw InputError(file->string(), "", "unknown scene format '" + extension + "' (expected .json, .gltf or .glb)");
}

namespace {
Scene load_scene_unguarded(const std::optional<std::filesystem::path>& file, const LoadOptions& options,
                           const FileSource& files) {
  Scene scene;
  switch (scene_kind(file)) {
    case SceneKind::builtin:
      scene = builtin_crates_scene(options.set_overrides, options.max_vertices);  // validated by the JSON loader
      break;
    case SceneKind::json:
      // validated too
      scene = load_json_scene(*file, options.set_overrides, options.allow_external, options.sphere_segments, files,
                              options.max_vertices);
      break;
    case SceneKind::gltf:
      if (!options.set_overrides.empty()) {
        throw UsageError("--set applies to JSON scenes only", "for a glTF file use --look-from, --camera, --scene");
      }
      scene = load_gltf_scene(*file, options, files);
      validate_scene(scene);
      break;
  }
  flush_denormals(scene);
  scene.max_texture_pixels = options.max_texture_pixels;
  return scene;
}
}  // namespace

Scene load_scene(const std::optional<std::filesystem::path>& file, const LoadOptions& options) {
  return load_scene(file, options, disk_files());
}

Scene load_scene(const std::optional<std::filesystem::path>& file, const LoadOptions& options,
                 const FileSource& files) {
  // A real allocation failure, not a budget (those are checked before allocating, and named): the scene is what
  // asked for the memory, so it is bad input for this machine, exit 3, and says so.
  try {
    return load_scene_unguarded(file, options, files);
  } catch (const std::bad_alloc&) {
    throw InputError(file ? file->string() : std::string(builtin_crates_name), "",
                     "out of memory while loading the scene (its meshes, textures and buffers need more than this "
                     "machine gives)",
                     "--max-vertices and --max-texture-pixels bound what one file may ask for");
  }
}

Scene load_scene(const std::optional<std::filesystem::path>& file, const RenderOptions& options) {
  return load_scene(file, options, disk_files());
}

Scene load_scene(const std::optional<std::filesystem::path>& file, const RenderOptions& options,
                 const FileSource& files) {
  check_options_apply(options, scene_kind(file), file ? file->string() : std::string(builtin_crates_name));
  return load_scene(file, resolve_settings(options).load, files);
}

namespace {

// Where a value of the merged options came from: the command line (named as it spells it) or the scene's render
// block (a JSON pointer), so that an error points at the right one.
class OptionSources {
 public:
  // `settings`: the merged options resolved, which hold the command line's value wherever it set one.
  OptionSources(const Scene& scene, const RenderOptions& command_line, const RenderSettings& settings)
      : scene_(scene), command_line_(command_line), settings_(settings) {}

  bool from_command_line(std::string_view name) const { return row(name).is_set(command_line_); }
  bool from_scene(std::string_view name) const { return row(name).is_set(scene_.render_defaults); }

  // The options among `names` that are set, as the command line spells them ("--look-at 0,10,7"), or nothing
  // when the command line set none of them.
  std::string command_line_text(std::initializer_list<std::string_view> names) const {
    std::vector<std::string> parts;
    for (std::string_view name : names) {
      if (!from_command_line(name)) continue;
      const OptionRow& option = row(name);
      parts.push_back(fmt::format("{} {}", option_flag(name), option.text(settings_)));
    }
    return fmt::format("{}", fmt::join(parts, " "));
  }

  // Throws for a problem with the options among `names`: a UsageError naming those the command line set, else an
  // InputError at the first one the render block set.
  [[noreturn]] void fail(std::initializer_list<std::string_view> names, const std::string& message,
                         const std::string& hint = {}) const {
    const std::string given = command_line_text(names);
    if (!given.empty()) throw UsageError(fmt::format("{}: {}", given, message), hint);
    for (std::string_view name : names) {
      if (from_scene(name)) throw InputError(scene_.file, fmt::format("/render/{}", name), message, hint);
    }
    throw UsageError(message, hint);
  }

 private:
  static const OptionRow& row(std::string_view name) {
    const OptionRow* found = find_render_option(name);
    GLINT_CHECK(found != nullptr);
    return *found;
  }

  const Scene& scene_;
  const RenderOptions& command_line_;
  const RenderSettings& settings_;
};

void check_camera_overrides(const Scene& scene, const RenderSettings& settings, const OptionSources& sources) {
  const Camera& camera = scene.camera;
  const CameraSettings& overrides = settings.camera;
  if (overrides.fov && camera.projection == Projection::orthographic) {
    sources.fail({"fov"}, fmt::format("the camera ({}) is orthographic: it has no field of view", camera.source_path),
                 "an orthographic camera's view size comes from the scene; use -W/-H for the image size");
  }
  const bool yaw_pitch = !camera.look_at && !camera.camera_to_world;
  if (overrides.up && yaw_pitch && !overrides.look_at) {
    sources.fail({"up"},
                 fmt::format("the camera ({}) is aimed by yaw and pitch, which has no up vector", camera.source_path),
                 "give --look-at as well to aim it at a point, with this up");
  }
  const Camera effective = effective_camera(camera, overrides);
  try {
    validate_camera(effective, scene.file);
  } catch (const InputError& error) {
    const std::string field = error.path().substr(error.path().rfind('/') + 1);
    sources.fail({"look_from", "look_at", "up", "fov"},
                 fmt::format("the camera's {} would be invalid: {}", field, error.message()));
  }
}

// -W or -H alone: the other follows the scene's aspect ratio.
void keep_aspect_ratio(const Scene& scene, FrameSettings& frame) {
  if (frame.width.has_value() == frame.height.has_value()) return;
  const double aspect = static_cast<double>(scene.image.width) / static_cast<double>(scene.image.height);
  const auto fit = [](double size) {
    return static_cast<int>(std::clamp(std::round(size), 1.0, double{max_image_size}));
  };
  if (frame.width) {
    frame.height = fit(*frame.width / aspect);
  } else {
    frame.width = fit(*frame.height * aspect);
  }
}

}  // namespace

RenderSettings settings_for_scene(const Scene& scene, const RenderOptions& command_line) {
  RenderOptions options = scene.render_defaults;
  options.merge(command_line);
  RenderSettings settings = resolve_settings(options);
  const OptionSources sources(scene, command_line, settings);
  check_camera_overrides(scene, settings, sources);
  keep_aspect_ratio(scene, settings.frame);
  return settings;
}

}  // namespace glint
