#pragma once
// Where a file named by a scene or a manifest may lie (docs/robustness.md, "Bad and hostile files"): inside one folder
// (a JSON scene's own folder; for a batch manifest, the working folder its relative paths start from) unless
// --allow-external. The check is on the resolved path, symbolic links followed, so "..", an absolute path and a
// link pointing out are all refused alike, and an absolute path that stays inside is not. glTF URIs have their
// own rules on top (percent-decoding, schemes; loaders/gltf/container.h) and end in the same check.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "renderer/base/file_source.h"

namespace glint {

struct FileConfinement {
  std::filesystem::path folder;             // relative paths start here; empty means the working folder
  std::string folder_name;                  // how messages call it: "the scene's folder", "the working folder"
  bool allow_external = false;              // --allow-external: no confinement
  std::string hint;                         // the second line of a refusal: how to allow it
  const FileSource* files = &disk_files();  // where the folder's files are, and what its links resolve to
};

// True when `path` (and what its symbolic links lead to in `files`) lies inside `folder`.
bool lies_inside(const std::filesystem::path& path, const std::filesystem::path& folder, const FileSource& files);

// An InputError at (file, pointer) when `name` holds a NUL byte, which would end it early for the system's calls
// (docs/robustness.md, "Bad and hostile files"). Every path glint takes from a file passes here, --allow-external or
// not.
void refuse_nul(std::string_view name, const std::string& file, const std::string& pointer);

// `name` (a path as the file wrote it, already decoded; refuse_nul first, --allow-external or not) joined to the folder
// and normalised. Unless allow_external, an InputError at (file, pointer) when it lies outside the folder; `quoted` is
// how the message names it ("'../x.png'", "URI '%2E%2E/x.bin'").
std::filesystem::path confine_path(const std::filesystem::path& name, const FileConfinement& confinement,
                                   const std::string& file, const std::string& pointer, const std::string& quoted);

// The local path a file: URL names (RFC 8089): "file:///p" and "file://localhost/p" are /p; nullopt for a URL that
// names another host ("file://server/p") or is not of the form "file://HOST/PATH".
std::optional<std::filesystem::path> file_url_path(std::string_view url);

}  // namespace glint
