#include "renderer/loaders/gltf/accessors.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/document.h"
#include "renderer/loaders/gltf/element_formats.h"

namespace glint::gltf {
namespace {

using nlohmann::json;

constexpr double unit_length_tolerance = 0.01;  // looser than the validator's, so every file it accepts loads
constexpr std::size_t max_components = 16;      // MAT4

// glTF 2.0, "Animations" / "Meshes": the normalised integer to float conversions.
double normalize_component(double raw, int component_type) {
  switch (component_type) {
    case 5120:
      return std::max(raw / 127.0, -1.0);
    case 5121:
      return raw / 255.0;
    case 5122:
      return std::max(raw / 32767.0, -1.0);
    case 5123:
      return raw / 65535.0;
    default:
      return raw;
  }
}

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "?";
  }
}

ElementLayout layout_of(const tinygltf::Accessor& accessor) {
  ElementLayout layout;
  const int type = accessor.type;
  layout.component_type = accessor.componentType;
  layout.component_size = static_cast<std::size_t>(gltf_component_size(accessor.componentType));
  layout.components = static_cast<std::size_t>(gltf_component_count(type_name(type)));
  layout.matrix = type == TINYGLTF_TYPE_MAT2 || type == TINYGLTF_TYPE_MAT3 || type == TINYGLTF_TYPE_MAT4;
  layout.rows = layout.matrix ? (type == TINYGLTF_TYPE_MAT2   ? 2
                                 : type == TINYGLTF_TYPE_MAT3 ? 3
                                                              : 4)
                              : layout.components;
  layout.column_bytes = (layout.rows * layout.component_size + 3) / 4 * 4;
  return layout;
}

template <class Component>
void read_components(const unsigned char* p, const ElementLayout& layout, double* out) {
  for (std::size_t c = 0; c < layout.components; ++c) {
    const std::size_t offset = layout.matrix
                                   ? (c / layout.rows) * layout.column_bytes + (c % layout.rows) * layout.component_size
                                   : c * sizeof(Component);
    Component value;
    std::memcpy(&value, p + offset, sizeof(Component));
    out[c] = static_cast<double>(value);
  }
}

// One switch per element, not per component: the loader reads millions of them.
void read_element(const unsigned char* p, const ElementLayout& layout, bool normalized, double* out) {
  switch (layout.component_type) {
    case 5120:
      read_components<std::int8_t>(p, layout, out);
      break;
    case 5121:
      read_components<std::uint8_t>(p, layout, out);
      break;
    case 5122:
      read_components<std::int16_t>(p, layout, out);
      break;
    case 5123:
      read_components<std::uint16_t>(p, layout, out);
      break;
    case 5125:
      read_components<std::uint32_t>(p, layout, out);
      break;
    case 5126:
      read_components<float>(p, layout, out);
      break;
    default:
      std::fill_n(out, layout.components, 0.0);
      return;
  }
  if (normalized) {
    for (std::size_t c = 0; c < layout.components; ++c) out[c] = normalize_component(out[c], layout.component_type);
  }
}

class DataChecker {
 public:
  DataChecker(const LoadedGltf& loaded, const AccessorReader& reader)
      : loaded_(loaded), model_(loaded.model), doc_(loaded.doc), reader_(reader), file_(loaded.file) {}

  void check() {
    for (std::size_t i = 0; i < model_.accessors.size(); ++i) check_accessor(i);
    for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
      for (std::size_t p = 0; p < model_.meshes[m].primitives.size(); ++p) check_primitive(m, p);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(file_, path, message);
  }

  // An accessor with neither a bufferView nor sparse values is all zeros by definition: there is no data to
  // check against its bounds or its semantics (the validator does the same).
  static bool has_data(const tinygltf::Accessor& accessor) {
    return accessor.bufferView >= 0 || accessor.sparse.isSparse;
  }

  // One pass over the elements in place: finiteness, then the bounds of every component.
  void check_accessor(std::size_t index) {
    const tinygltf::Accessor& accessor = model_.accessors[index];
    if (!has_data(accessor)) return;
    const std::string path = fmt::format("/accessors/{}", index);
    const AccessorElements elements = reader_.elements(index, /*raw=*/true);
    const json& source = doc_["accessors"][index];
    const bool floats = accessor.componentType == 5126;
    std::array<double, max_components> lowest, highest, element;
    lowest.fill(std::numeric_limits<double>::infinity());
    highest.fill(-std::numeric_limits<double>::infinity());
    for (std::size_t e = 0; e < elements.count; ++e) {
      elements.get(e, element.data());
      for (std::size_t c = 0; c < elements.components; ++c) {
        const double value = element[c];
        if (floats && !std::isfinite(value)) {
          fail(path, fmt::format("element {} component {} is {}", e, c,
                                 std::isnan(value) ? "NaN"
                                 : value > 0       ? "Infinity"
                                                   : "-Infinity"));
        }
        lowest[c] = std::min(lowest[c], value);
        highest[c] = std::max(highest[c], value);
      }
    }
    for (const char* bound : {"min", "max"}) {
      if (!source.contains(bound)) continue;
      const std::array<double, max_components>& found = bound[1] == 'i' ? lowest : highest;
      for (std::size_t c = 0; c < elements.components; ++c) {
        const double actual = found[c];
        double declared = source[bound][c].get<double>();
        if (floats) declared = static_cast<float>(declared);
        const auto slack = loaded_.quantized_bounds_slack.find(index);
        if (slack != loaded_.quantized_bounds_slack.end()) {
          // Decoded from quantized data: the encoder declared the original's bounds, which the decoded values
          // reach to within one quantization step.
          if (std::abs(declared - actual) > slack->second * (1 + 1e-6) + 1e-6 * std::abs(actual)) {
            fail(fmt::format("{}/{}/{}", path, bound, c),
                 fmt::format("declared {} {} is more than a quantization step ({}) from the decoded data's {}", bound,
                             declared, slack->second, actual));
          }
          continue;
        }
        if (std::abs(declared - actual) > 1e-6 * std::max(1.0, std::abs(actual))) {
          fail(fmt::format("{}/{}/{}", path, bound, c),
               fmt::format("declared {} {} does not match the data's {}", bound, declared, actual));
        }
      }
    }
  }

  void check_primitive(std::size_t mesh, std::size_t index) {
    const tinygltf::Primitive& primitive = model_.meshes[mesh].primitives[index];
    const std::string path = fmt::format("/meshes/{}/primitives/{}", mesh, index);
    // The document checker has made every attribute's count equal.
    std::optional<std::size_t> vertex_count;
    for (const auto& [semantic, accessor_index] : primitive.attributes) {
      const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(accessor_index)];
      const std::string at = fmt::format("{}/attributes/{}", path, semantic);
      if (!vertex_count) vertex_count = accessor.count;
      if ((semantic == "NORMAL" || semantic == "TANGENT") && has_data(accessor)) {
        check_unit_vectors(static_cast<std::size_t>(accessor_index), at, semantic);
      }
    }
    if (primitive.indices >= 0) {
      const std::string at = path + "/indices";
      const int c = model_.accessors[static_cast<std::size_t>(primitive.indices)].componentType;
      const double restart = c == 5121 ? 255.0 : c == 5123 ? 65535.0 : 4294967295.0;
      const AccessorElements indices = reader_.elements(static_cast<std::size_t>(primitive.indices), true);
      for (std::size_t i = 0; i < indices.count; ++i) {
        double value = 0.0;
        indices.get(i, &value);
        if (value == restart) {
          fail(at, fmt::format("element {} is the primitive restart value {}, which glTF forbids", i, value));
        }
        if (vertex_count && value >= static_cast<double>(*vertex_count)) {
          fail(at, fmt::format("element {} is {}, beyond the {} vertices", i, value, *vertex_count));
        }
      }
    }
  }

  void check_unit_vectors(std::size_t accessor, const std::string& at, const std::string& semantic) const {
    const AccessorElements elements = reader_.elements(accessor);
    std::array<double, max_components> v{};
    for (std::size_t e = 0; e < elements.count; ++e) {
      elements.get(e, v.data());
      const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (std::abs(length - 1.0) > unit_length_tolerance) {
        fail(at, fmt::format("{} {} is not of unit length ({})", semantic, e, length));
      }
      if (semantic == "TANGENT" && std::abs(std::abs(v[3]) - 1.0) > unit_length_tolerance) {
        fail(at, fmt::format("tangent {} has w = {}; it must be 1 or -1", e, v[3]));
      }
    }
  }

  const LoadedGltf& loaded_;
  const tinygltf::Model& model_;
  const json& doc_;
  const AccessorReader& reader_;
  const std::string& file_;
};

}  // namespace

void AccessorElements::get(std::size_t e, double* out) const {
  if (sparse_) {
    const auto found = std::lower_bound(sparse_indices_.begin(), sparse_indices_.end(), e);
    if (found != sparse_indices_.end() && *found == e) {
      const auto at = static_cast<std::size_t>(found - sparse_indices_.begin());
      std::copy_n(sparse_values_.begin() + static_cast<std::ptrdiff_t>(at * components), components, out);
      return;
    }
  }
  if (bytes_) {
    read_element(bytes_ + e * stride_, layout_, normalized_, out);
  } else {
    std::fill_n(out, components, 0.0);
  }
}

AccessorElements AccessorReader::elements(std::size_t index, bool raw) const {
  const tinygltf::Accessor& accessor = model_.accessors.at(index);
  if (!accessor.sparse.isSparse) return dense_elements(index, raw);
  AccessorElements elements = dense_elements(index, raw);
  elements.sparse_ = true;
  read_sparse(accessor, fmt::format("/accessors/{}", index), accessor.normalized && !raw,
              gltf_element_size(accessor.componentType, type_name(accessor.type)), elements.count, elements.components,
              elements.sparse_indices_, elements.sparse_values_);
  return elements;
}

// The elements of the accessor's bufferView, without its sparse substitutions.
AccessorElements AccessorReader::dense_elements(std::size_t index, bool raw) const {
  const tinygltf::Accessor& accessor = model_.accessors.at(index);
  AccessorElements elements;
  elements.count = accessor.count;
  elements.components = static_cast<std::size_t>(gltf_component_count(type_name(accessor.type)));
  elements.layout_ = layout_of(accessor);
  elements.normalized_ = accessor.normalized && !raw;
  if (accessor.bufferView >= 0) {
    const std::string path = fmt::format("/accessors/{}", index);
    const tinygltf::BufferView& view = model_.bufferViews.at(static_cast<std::size_t>(accessor.bufferView));
    const std::size_t element_size = gltf_element_size(accessor.componentType, type_name(accessor.type));
    const std::size_t stride = view.byteStride ? view.byteStride : element_size;
    const std::span<const unsigned char> bytes = view_bytes(view, path);
    const std::size_t start = accessor.byteOffset;
    if (elements.count > 0 && (start > bytes.size() || element_size > bytes.size() - start ||
                               (elements.count - 1) > (bytes.size() - start - element_size) / stride)) {
      throw InputError(file_, path, "accessor runs past the end of its bufferView");
    }
    elements.bytes_ = bytes.data() + start;
    elements.stride_ = stride;
  }
  return elements;
}

AccessorData AccessorReader::read(std::size_t index, bool raw) const {
  const AccessorElements source = elements(index, raw);  // zeros without a bufferView
  AccessorData data;
  data.count = source.count;
  data.components = source.components;
  data.values.resize(data.count * data.components);
  for (std::size_t e = 0; e < data.count; ++e) source.get(e, &data.values[e * data.components]);
  return data;
}

std::span<const unsigned char> AccessorReader::view_bytes(const tinygltf::BufferView& view,
                                                          const std::string& path) const {
  const tinygltf::Buffer& buffer = model_.buffers.at(static_cast<std::size_t>(view.buffer));
  if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
    throw InputError(
        file_, path,
        fmt::format("bufferView runs past the end of buffer {} ({} bytes)", view.buffer, buffer.data.size()));
  }
  return std::span<const unsigned char>(buffer.data).subspan(view.byteOffset, view.byteLength);
}

void AccessorReader::read_sparse(const tinygltf::Accessor& accessor, const std::string& path, bool normalized,
                                 std::size_t element_size, std::size_t element_count, std::size_t components,
                                 std::vector<std::size_t>& indices, std::vector<double>& values) const {
  const auto& sparse = accessor.sparse;
  const auto count = static_cast<std::size_t>(sparse.count);
  const auto& index_view = model_.bufferViews.at(static_cast<std::size_t>(sparse.indices.bufferView));
  const auto& value_view = model_.bufferViews.at(static_cast<std::size_t>(sparse.values.bufferView));
  const auto index_bytes = view_bytes(index_view, path + "/sparse/indices");
  const auto value_bytes = view_bytes(value_view, path + "/sparse/values");
  const auto index_size = static_cast<std::size_t>(gltf_component_size(sparse.indices.componentType));
  const auto index_offset = static_cast<std::size_t>(sparse.indices.byteOffset);
  const auto value_offset = static_cast<std::size_t>(sparse.values.byteOffset);
  if (index_offset > index_bytes.size() || count > (index_bytes.size() - index_offset) / index_size ||
      value_offset > value_bytes.size() || count > (value_bytes.size() - value_offset) / element_size) {
    throw InputError(file_, path + "/sparse", "sparse data runs past the end of its bufferView");
  }
  ElementLayout index_layout;  // one unsigned integer
  index_layout.component_type = sparse.indices.componentType;
  index_layout.components = index_layout.rows = 1;
  index_layout.component_size = index_size;
  const ElementLayout value_layout = layout_of(accessor);
  std::int64_t previous = -1;
  indices.resize(count);
  values.resize(count * components);
  for (std::size_t i = 0; i < count; ++i) {
    double index = 0.0;
    read_element(index_bytes.data() + index_offset + i * index_size, index_layout, false, &index);
    const auto target = static_cast<std::int64_t>(index);
    if (target <= previous) {
      throw InputError(file_, path + "/sparse/indices",
                       fmt::format("index {} at position {} does not increase strictly", target, i));
    }
    if (static_cast<std::size_t>(target) >= element_count) {
      throw InputError(file_, path + "/sparse/indices",
                       fmt::format("index {} at position {} is out of range (count {})", target, i, element_count));
    }
    previous = target;
    indices[i] = static_cast<std::size_t>(target);
    read_element(value_bytes.data() + value_offset + i * element_size, value_layout, normalized,
                 &values[i * components]);
  }
}

void check_gltf_data(const LoadedGltf& loaded, const AccessorReader& reader) {
  DataChecker(loaded, reader).check();
}

}  // namespace glint::gltf
