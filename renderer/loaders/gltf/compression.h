#pragma once
// glTF's compression extensions undone before anything reads an accessor: EXT_meshopt_compression bufferViews
// (meshoptimizer's decoders and filters) and KHR_draco_mesh_compression primitives (Draco's decoder). What they
// decode is written into plain buffers of the tinygltf model, so the data checks, the mesh builder and
// animations read the accessors as if the file had been stored uncompressed. Private to the glTF loader.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "renderer/loaders/gltf/loaded_gltf.h"

namespace glint::gltf {

// The JSON to hand tinygltf for `doc`, or nullopt when `doc` will do. Two things it would refuse are changed:
// EXT_meshopt_compression's placeholder buffers (no URI, nothing to read) become one-byte data: URIs, and the
// indices accessor of a Draco primitive (no bufferView: its data is compressed) points at the Draco bufferView.
// decode_compressed_data then gives both their real data.
std::optional<nlohmann::json> tinygltf_compatible(const nlohmann::json& doc);

// Decodes every compressed bufferView and Draco primitive of `loaded` in place. InputError with the glTF path
// for data a decoder refuses, and for decoded counts that differ from what the accessors declare.
void decode_compressed_data(LoadedGltf& loaded);

}  // namespace glint::gltf
