#pragma once
// The JSON scene loader (documented for users in docs/scenes.md). The parser is strict: unknown
// keys, wrong types, non-finite numbers, duplicate keys and dangling references are InputErrors naming the
// JSON pointer of the offending value, so that a typo never passes silently. Every Scene it returns has also
// passed validate_scene.
//
// Order of named elements: textures, materials and meshes are JSON objects keyed by name; they become the
// Scene's vectors sorted by name (byte-wise, as nlohmann::json keeps object keys), not in file order. Lights
// and instances keep their array order. Every element's source_path is its JSON pointer ("/meshes/cube").
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/file_source.h"
#include "renderer/base/settings.h"
#include "renderer/scene/scene.h"

namespace glint {

// The name error messages use for the compiled-in scenes/crates.json.
inline constexpr std::string_view builtin_crates_name = "builtin:crates";

// Reads and parses a scene file; relative texture paths are resolved against the file's folder.
// `set_overrides` are `--set PATH=VALUE` assignments, applied in order to the parsed document before it is
// interpreted. `allow_external` lets the files it names and the URIs of its glTF meshes leave their
// folders (--allow-external). A
// file that cannot be read is InputError(file, "", "cannot read: ...").
// `sphere_segments` (--segments) replaces the tessellation of every built-in sphere, its file's `segments` included.
// The scene and the files it names are read from `files`.
// `max_vertices` (--max-vertices) bounds the instances and every accessor of its glTF meshes.
Scene load_json_scene(const std::filesystem::path& file, const std::vector<std::string>& set_overrides = {},
                      bool allow_external = false, std::optional<int> sphere_segments = {},
                      const FileSource& files = disk_files(), int max_vertices = default_max_vertices);

// The same for text already in memory; `display_name` is what errors call it (Scene::file), `base_dir` the
// folder relative texture paths are resolved against.
Scene load_json_scene_text(std::string_view text, const std::string& display_name,
                           const std::filesystem::path& base_dir, const std::vector<std::string>& set_overrides = {},
                           bool allow_external = false, std::optional<int> sphere_segments = {},
                           const FileSource& files = disk_files(), int max_vertices = default_max_vertices);

// The built-in default scene: scenes/crates.json as compiled in, named "builtin:crates".
Scene builtin_crates_scene(const std::vector<std::string>& set_overrides = {}, int max_vertices = default_max_vertices);

}  // namespace glint
