#include "renderer/loaders/gltf/element_formats.h"

namespace glint {

int gltf_component_size(int component_type) {
  switch (component_type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

std::string gltf_component_name(int component_type) {
  switch (component_type) {
    case 5120:
      return "BYTE";
    case 5121:
      return "UNSIGNED_BYTE";
    case 5122:
      return "SHORT";
    case 5123:
      return "UNSIGNED_SHORT";
    case 5125:
      return "UNSIGNED_INT";
    case 5126:
      return "FLOAT";
    default:
      return std::to_string(component_type);
  }
}

int gltf_component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

std::size_t gltf_element_size(int component_type, const std::string& type) {
  const auto size = static_cast<std::size_t>(gltf_component_size(component_type));
  // Matrix columns start on 4-byte boundaries (glTF 2.0, 3.6.2.4 "Data alignment").
  if (type == "MAT2" && size == 1) return 8;
  if (type == "MAT3" && size == 1) return 12;
  if (type == "MAT3" && size == 2) return 24;
  return size * static_cast<std::size_t>(gltf_component_count(type));
}

}  // namespace glint
