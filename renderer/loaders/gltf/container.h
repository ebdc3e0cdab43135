#pragma once
// The outside of a glTF file, before any of its meaning: the GLB container, the URI policy and a cheap
// identification of embedded images. Each check names the glTF-Validator issue it mirrors, so that a file
// the validator rejects is rejected here with the same path, and one it accepts passes.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/base/file_source.h"

namespace glint {

struct GltfContainer {
  std::string json_text;  // the JSON chunk of a .glb, or the whole .gltf
  // A .glb's BIN chunk, when it has one: a view into the bytes read_gltf_container was given, not a copy.
  std::optional<std::span<const unsigned char>> binary_chunk;
  bool binary = false;  // the file is a GLB (by its magic, not its extension)
};

// Splits a .glb (GLB_* checks: magic, version, declared length, chunk headers and sizes, JSON first) or takes
// a .gltf as text (a UTF-8 byte-order mark is an error, as the validator says). `file` names it in errors.
GltfContainer read_gltf_container(std::span<const unsigned char> bytes, const std::string& file);

// Where a URI (not a data: URI) of the glTF in `base_dir` points. Percent-escapes are decoded first. Unless
// `allow_external`, a URI may not leave the scene's folder: absolute paths, URLs with a scheme (file:, http:),
// and paths that escape through ".." or a symbolic link of `files` are InputErrors at `pointer`.
std::filesystem::path resolve_gltf_uri(std::string_view uri, const std::filesystem::path& base_dir, bool allow_external,
                                       const std::string& file, const std::string& pointer, const FileSource& files);

std::string percent_decode(std::string_view text);

// A data: URI's media type and payload, base64 or percent-encoded; nullopt when `uri` is not a valid one.
struct DataUri {
  std::string media_type;
  std::vector<unsigned char> bytes;
};
bool is_data_uri(std::string_view uri);
std::optional<DataUri> decode_data_uri(std::string_view uri);

// What the first bytes of an encoded image say, read without decoding any pixel: enough to reject data the
// validator calls IMAGE_DATA_INVALID or IMAGE_UNEXPECTED_EOS and to report sizes in `glint info`.
struct ImageHeader {
  std::string mime_type;  // "image/png", "image/jpeg" or "image/webp"
  int width = 0, height = 0;
};
// Returns the header, or sets `problem` (e.g. "truncated PNG header") and returns nullopt. `total_size`,
// when larger than `bytes`, says the bytes are the start of a longer stream: chunks that run past them but
// not past the stream are taken on trust.
std::optional<ImageHeader> identify_image(std::span<const unsigned char> bytes, std::string& problem,
                                          std::size_t total_size = 0);

// The same for an image file, reading only its first 64 KiB (all of it when the header or the start of the
// image data lies further in), from `files`. A file that cannot be read is a problem too.
std::optional<ImageHeader> identify_image_file(const std::filesystem::path& file, std::string& problem,
                                               const FileSource& files);

}  // namespace glint
