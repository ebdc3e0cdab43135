#pragma once
// The front door for scenes: picks the loader by extension (or the built-in crates scene when no file is
// given), applies --set overrides, and runs the validator once, so every caller gets a validated Scene.
#include <filesystem>
#include <optional>

#include "renderer/base/file_source.h"
#include "renderer/base/render_options.h"
#include "renderer/base/settings.h"
#include "renderer/scene/scene.h"

namespace glint {

// What kind of scene `file` is, by its extension; no file is the built-in scene. InputError for an extension
// glint does not read.
SceneKind scene_kind(const std::optional<std::filesystem::path>& file);

Scene load_scene(const std::optional<std::filesystem::path>& file, const LoadOptions& options);
// The same with every file read from `files` (an in-memory folder: the fuzz targets, tests).
Scene load_scene(const std::optional<std::filesystem::path>& file, const LoadOptions& options, const FileSource& files);

// The same with the options of one layer (the command line, a batch job): an option set there that does not
// apply to this kind of scene is a UsageError, never ignored.
Scene load_scene(const std::optional<std::filesystem::path>& file, const RenderOptions& options);
// The same with the scene file read from `files` (a batch's working folder, ConfinedFiles).
Scene load_scene(const std::optional<std::filesystem::path>& file, const RenderOptions& options,
                 const FileSource& files);

// The settings of one render of `scene`: its render block with `command_line` over it, resolved and checked
// against the scene, so that no option is silently ignored and no override leaves a camera the scene's own
// checks would refuse (docs/cli.md, "Camera overrides"):
// - --fov on an orthographic camera, --up on a yaw/pitch camera without --look-at: an error;
// - the overridden camera (effective_camera) passes validate_camera: up not parallel to the view, eye not on
//   the target;
// - -W or -H alone keeps the scene's aspect ratio (a glTF camera's aspectRatio or xmag/ymag, a JSON scene's image).
// Errors are UsageErrors naming the options and their values, or InputErrors at /render/NAME when the scene's own
// render block set them.
RenderSettings settings_for_scene(const Scene& scene, const RenderOptions& command_line);

}  // namespace glint
