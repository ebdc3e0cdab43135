#pragma once
// Checks of a glTF document that need only its JSON (and the sizes of the files it names): types,
// ranges, references, byte ranges of buffer views and accessors, the node graph, required extensions,
// URIs. Private to the glTF loader; split out so that each check can be unit-tested on a small document.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/file_source.h"
#include "renderer/base/settings.h"

namespace glint {

// The extensions glint implements; any other in `extensionsRequired` is an error.
inline const std::vector<std::string>& supported_gltf_extensions() {
  static const std::vector<std::string> names{
      "KHR_lights_punctual",   "KHR_texture_transform",      "KHR_materials_emissive_strength",
      "KHR_mesh_quantization", "KHR_draco_mesh_compression", "EXT_meshopt_compression",
      "EXT_texture_webp"};
  return names;
}

// The extensions of `extensionsUsed` that glint does not implement, in the file's order. Only extensions that are not
// required can be here (a required one is an error): the file renders without them, as glTF intends.
std::vector<std::string> ignored_gltf_extensions(const nlohmann::json& doc);

struct GltfDocumentContext {
  std::string file;                // for messages
  std::filesystem::path base_dir;  // relative URIs resolve here
  bool allow_external = false;
  bool binary = false;  // a GLB: buffer 0 may be its BIN chunk
  std::optional<std::size_t> binary_chunk_size;
  const FileSource* files = &disk_files();           // where URIs are looked up
  std::int64_t max_vertices = default_max_vertices;  // --max-vertices: the most elements an accessor may have
  // Where given, the bytes of each buffer's data: URI as the check decoded them (by buffer index), so that a large
  // one is decoded once, into the buffer it becomes (docs/robustness.md, "Bad and hostile files").
  std::map<std::size_t, std::vector<unsigned char>>* decoded_data_buffers = nullptr;
};

// A buffer that EXT_meshopt_compression marks as a fallback: its bytes, when it has any, are only the uncompressed
// copy of what its compressed bufferViews decode to.
bool is_meshopt_fallback_buffer(const nlohmann::json& buffer);
// A buffer with no data of its own that EXT_meshopt_compression's bufferViews decode into: no URI, and either
// marked as a fallback or (in a file that uses the extension) not a GLB's BIN chunk, which only buffer 0 can be.
bool is_meshopt_placeholder_buffer(const nlohmann::json& doc, std::size_t buffer);

// Throws InputError at the first problem, with the glTF path of the offending value.
void check_gltf_document(const nlohmann::json& doc, const GltfDocumentContext& context);

}  // namespace glint
