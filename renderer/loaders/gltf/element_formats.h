#pragma once
// glTF accessor geometry (glTF 2.0, 3.6.2): the sizes of components and elements, shared by the document check, the
// accessor reader and the decompressors.
#include <cstddef>
#include <string>

namespace glint {

int gltf_component_size(int component_type);        // 0 for an unknown type
int gltf_component_count(const std::string& type);  // 0 for an unknown type
// The name glTF gives a component type (5126: "FLOAT"); the number itself for an unknown one.
std::string gltf_component_name(int component_type);
// Bytes of one element, with the column padding glTF requires for 1- and 2-byte matrices.
std::size_t gltf_element_size(int component_type, const std::string& type);

}  // namespace glint
