#include "renderer/loaders/gltf/compression.h"

#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <fmt/format.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/document.h"
#include "renderer/loaders/gltf/element_formats.h"

namespace glint::gltf {
namespace {

using nlohmann::json;

// The most any meshopt codec expands its input: the attribute codec spends at least 2 bits of header on a group of
// 16 bytes of one byte lane (64:1), the index codecs at least a byte per triangle or index. Anything claiming more
// is refused before the output is allocated.
constexpr std::size_t max_meshopt_expansion = 256;

const json* extension(const json& object, const char* name) {
  if (!object.is_object()) return nullptr;
  const auto extensions = object.find("extensions");
  if (extensions == object.end() || !extensions->is_object()) return nullptr;
  const auto found = extensions->find(name);
  return found == extensions->end() ? nullptr : &*found;
}

// ---------------------------------------------------------------------------------------------------------
// EXT_meshopt_compression

void decode_meshopt_view(LoadedGltf& loaded, std::size_t index, const json& meshopt) {
  tinygltf::Model& model = loaded.model;
  const std::string at = fmt::format("/bufferViews/{}/extensions/EXT_meshopt_compression", index);
  const auto fail = [&](const std::string& message) { throw InputError(loaded.file, at, message); };
  const tinygltf::BufferView& view = model.bufferViews[index];
  const auto source = meshopt["buffer"].get<std::size_t>();
  const auto offset = meshopt.value("byteOffset", std::size_t{0});
  const auto length = meshopt["byteLength"].get<std::size_t>();
  const auto stride = meshopt["byteStride"].get<std::size_t>();
  const auto count = meshopt["count"].get<std::size_t>();
  const std::string mode = meshopt["mode"].get<std::string>();
  const std::string filter = meshopt.value("filter", std::string("NONE"));
  const std::vector<unsigned char>& input = model.buffers[source].data;
  if (offset > input.size() || length > input.size() - offset) {
    fail(fmt::format("the compressed data runs past the end of buffer {} ({} bytes)", source, input.size()));
  }
  // The document checker made count x byteStride equal the view's byteLength.
  const std::size_t decoded = count * stride;
  if (decoded / max_meshopt_expansion > length) {
    fail(fmt::format("{} bytes cannot decode to {} bytes", length, decoded));
  }
  std::vector<unsigned char>& output = model.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (view.byteOffset > output.size() || decoded > output.size() - view.byteOffset) {
    fail(fmt::format("the decoded data runs past the end of buffer {} ({} bytes)", view.buffer, output.size()));
  }
  unsigned char* destination = output.data() + view.byteOffset;
  const unsigned char* compressed = input.data() + offset;
  int status = 0;
  if (mode == "ATTRIBUTES") {
    status = meshopt_decodeVertexBuffer(destination, count, stride, compressed, length);
  } else if (mode == "TRIANGLES") {
    status = meshopt_decodeIndexBuffer(destination, count, stride, compressed, length);
  } else {
    status = meshopt_decodeIndexSequence(destination, count, stride, compressed, length);
  }
  if (status != 0) fail(fmt::format("meshoptimizer cannot decode the {} data (error {})", mode, status));
  if (filter == "OCTAHEDRAL") {
    meshopt_decodeFilterOct(destination, count, stride);
  } else if (filter == "QUATERNION") {
    meshopt_decodeFilterQuat(destination, count, stride);
  } else if (filter == "EXPONENTIAL") {
    meshopt_decodeFilterExp(destination, count, stride);
  }
}

void decode_meshopt(LoadedGltf& loaded) {
  const json* views = loaded.doc.contains("bufferViews") ? &loaded.doc["bufferViews"] : nullptr;
  if (!views) return;
  // Placeholder buffers get the size their compressed views need (never the declared byteLength on trust: the
  // checker has made every view fit inside it, so this is no larger).
  std::map<std::size_t, std::size_t> placeholder_sizes;
  for (std::size_t v = 0; v < views->size(); ++v) {
    if (!extension((*views)[v], "EXT_meshopt_compression")) continue;
    const tinygltf::BufferView& view = loaded.model.bufferViews[v];
    const auto buffer = static_cast<std::size_t>(view.buffer);
    if (!is_meshopt_placeholder_buffer(loaded.doc, buffer)) continue;
    std::size_t& size = placeholder_sizes[buffer];
    size = std::max(size, view.byteOffset + view.byteLength);
  }
  for (const auto& [buffer, size] : placeholder_sizes) loaded.model.buffers[buffer].data.assign(size, 0);
  for (std::size_t v = 0; v < views->size(); ++v) {
    if (const json* meshopt = extension((*views)[v], "EXT_meshopt_compression"))
      decode_meshopt_view(loaded, v, *meshopt);
  }
}

// ---------------------------------------------------------------------------------------------------------
// KHR_draco_mesh_compression

template <typename Component>
bool write_values(const draco::PointAttribute& attribute, std::size_t points, std::size_t components,
                  unsigned char* out) {
  std::array<Component, 16> element{};
  for (std::size_t p = 0; p < points; ++p) {
    const draco::AttributeValueIndex value = attribute.mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
    if (!attribute.ConvertValue<Component>(value, static_cast<std::int8_t>(components), element.data())) return false;
    std::memcpy(out + p * components * sizeof(Component), element.data(), components * sizeof(Component));
  }
  return true;
}

bool write_attribute(const draco::PointAttribute& attribute, int component_type, std::size_t points,
                     std::size_t components, unsigned char* out) {
  switch (component_type) {
    case 5120:
      return write_values<std::int8_t>(attribute, points, components, out);
    case 5121:
      return write_values<std::uint8_t>(attribute, points, components, out);
    case 5122:
      return write_values<std::int16_t>(attribute, points, components, out);
    case 5123:
      return write_values<std::uint16_t>(attribute, points, components, out);
    case 5125:
      return write_values<std::uint32_t>(attribute, points, components, out);
    default:
      return write_values<float>(attribute, points, components, out);
  }
}

// A quantized Draco attribute, left quantized by the decoder, dequantized as Draco's own Dequantizer does it
// (the same float operations, so the values are Draco's): q x (range / (2^bits - 1)) + min. Returns the step.
float write_dequantized(const draco::PointAttribute& attribute,
                        const draco::AttributeQuantizationTransform& quantization, std::size_t points,
                        std::size_t components, unsigned char* out) {
  const float step = quantization.range() / static_cast<float>((1u << quantization.quantization_bits()) - 1);
  std::array<std::int32_t, 4> quantized{};
  std::array<float, 4> element{};
  for (std::size_t p = 0; p < points; ++p) {
    const draco::AttributeValueIndex value = attribute.mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
    attribute.ConvertValue<std::int32_t>(value, static_cast<std::int8_t>(components), quantized.data());
    for (std::size_t c = 0; c < components; ++c) {
      element[c] = static_cast<float>(quantized[c]) * step + quantization.min_value(static_cast<int>(c));
    }
    std::memcpy(out + p * components * sizeof(float), element.data(), components * sizeof(float));
  }
  return step;
}

class DracoDecoder {
 public:
  explicit DracoDecoder(LoadedGltf& loaded) : loaded_(loaded), model_(loaded.model) {}

  void decode_all() {
    for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
      for (std::size_t p = 0; p < model_.meshes[m].primitives.size(); ++p) {
        const json& primitive = loaded_.doc["meshes"][m]["primitives"][p];
        if (const json* draco = extension(primitive, "KHR_draco_mesh_compression")) decode(m, p, *draco);
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& at, const std::string& message) const {
    throw InputError(loaded_.file, at, message);
  }

  void decode(std::size_t mesh, std::size_t index, const json& draco) {
    const tinygltf::Primitive& primitive = model_.meshes[mesh].primitives[index];
    const std::string at = fmt::format("/meshes/{}/primitives/{}/extensions/KHR_draco_mesh_compression", mesh, index);
    const auto view_index = draco["bufferView"].get<std::size_t>();
    const tinygltf::BufferView& view = model_.bufferViews[view_index];
    const std::vector<unsigned char>& data = model_.buffers[static_cast<std::size_t>(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
      fail(at, fmt::format("bufferView {} runs past the end of its buffer", view_index));
    }
    draco::DecoderBuffer stream;
    stream.Init(reinterpret_cast<const char*>(data.data() + view.byteOffset), view.byteLength);
    auto type = draco::Decoder::GetEncodedGeometryType(&stream);
    if (!type.ok()) fail(at, fmt::format("Draco: {}", type.status().error_msg_string()));
    // Quantized attributes stay quantized, so that their step is known for the bounds check (write_dequantized).
    draco::Decoder decoder;
    for (const auto kind : {draco::GeometryAttribute::POSITION, draco::GeometryAttribute::TEX_COORD,
                            draco::GeometryAttribute::COLOR, draco::GeometryAttribute::GENERIC}) {
      decoder.SetSkipAttributeTransform(kind);
    }
    std::unique_ptr<draco::PointCloud> cloud;
    const draco::Mesh* triangles = nullptr;
    if (type.value() == draco::TRIANGULAR_MESH) {
      auto decoded = decoder.DecodeMeshFromBuffer(&stream);
      if (!decoded.ok()) fail(at, fmt::format("Draco: {}", decoded.status().error_msg_string()));
      triangles = decoded.value().get();
      cloud = std::move(decoded).value();
    } else if (type.value() == draco::POINT_CLOUD) {
      auto decoded = decoder.DecodePointCloudFromBuffer(&stream);
      if (!decoded.ok()) fail(at, fmt::format("Draco: {}", decoded.status().error_msg_string()));
      cloud = std::move(decoded).value();
    } else {
      fail(at, "Draco: the data is neither a triangle mesh nor a point cloud");
    }
    const bool triangle_mode = primitive.mode == TINYGLTF_MODE_TRIANGLES || primitive.mode < 0;
    if (triangle_mode && !triangles) fail(at, "Draco: a TRIANGLES primitive holds a point cloud");

    tinygltf::Buffer out;
    std::vector<std::pair<std::size_t, std::size_t>> placed;  // accessor, byte offset in `out`
    if (triangles && primitive.indices >= 0) {
      const auto accessor_index = static_cast<std::size_t>(primitive.indices);
      const tinygltf::Accessor& accessor = model_.accessors[accessor_index];
      const std::string indices_at = fmt::format("/meshes/{}/primitives/{}/indices", mesh, index);
      const std::size_t corners = static_cast<std::size_t>(triangles->num_faces()) * 3;
      if (accessor.count != corners) {
        fail(indices_at,
             fmt::format("the accessor declares {} indices, the Draco mesh decodes to {}", accessor.count, corners));
      }
      if (claim(accessor_index, view_index, indices_at)) {
        const auto size = static_cast<std::size_t>(gltf_component_size(accessor.componentType));
        const std::size_t start = append(out, corners * size);
        for (std::uint32_t f = 0; f < triangles->num_faces(); ++f) {
          const draco::Mesh::Face& face = triangles->face(draco::FaceIndex(f));
          for (std::size_t c = 0; c < 3; ++c) {
            const std::uint32_t value = face[c].value();
            unsigned char* target = out.data.data() + start + (std::size_t{f} * 3 + c) * size;
            if (size == 1) {
              *target = static_cast<unsigned char>(std::min<std::uint32_t>(value, 0xFF));
            } else if (size == 2) {
              const auto narrow = static_cast<std::uint16_t>(std::min<std::uint32_t>(value, 0xFFFF));
              std::memcpy(target, &narrow, 2);
            } else {
              std::memcpy(target, &value, 4);
            }
          }
        }
        placed.emplace_back(accessor_index, start);
      }
    } else if (triangles) {
      fail(at, "a Draco-compressed triangle mesh needs the primitive's 'indices'");
    }
    for (const auto& [semantic, id] : draco["attributes"].items()) {
      const auto accessor_index = static_cast<std::size_t>(primitive.attributes.at(semantic));
      const std::string attribute_at = fmt::format("{}/attributes/{}", at, semantic);
      const draco::PointAttribute* attribute = cloud->GetAttributeByUniqueId(id.get<std::uint32_t>());
      if (!attribute) fail(attribute_at, fmt::format("the Draco data has no attribute with id {}", id.dump()));
      const tinygltf::Accessor& accessor = model_.accessors[accessor_index];
      const auto points = static_cast<std::size_t>(cloud->num_points());
      if (accessor.count != points) {
        fail(attribute_at, fmt::format("accessor {} declares {} elements, the Draco data decodes to {}", accessor_index,
                                       accessor.count, points));
      }
      const std::size_t components = static_cast<std::size_t>(tinygltf::GetNumComponentsInType(accessor.type));
      if (components == 0 || components > 4 || static_cast<std::size_t>(attribute->num_components()) != components) {
        fail(attribute_at, fmt::format("the Draco attribute has {} components, accessor {} {}",
                                       static_cast<int>(attribute->num_components()), accessor_index, components));
      }
      if (!claim(accessor_index, view_index, attribute_at)) continue;
      const auto size = static_cast<std::size_t>(gltf_component_size(accessor.componentType));
      const std::size_t start = append(out, points * components * size);
      draco::AttributeQuantizationTransform quantization;
      if (quantization.InitFromAttribute(*attribute)) {
        if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
          fail(attribute_at,
               fmt::format("the Draco attribute is quantized to floats, accessor {} is not FLOAT", accessor_index));
        }
        if (quantization.quantization_bits() < 1 || quantization.quantization_bits() > 30) {
          fail(attribute_at, fmt::format("Draco quantization of {} bits", quantization.quantization_bits()));
        }
        loaded_.quantized_bounds_slack[accessor_index] =
            write_dequantized(*attribute, quantization, points, components, out.data.data() + start);
      } else if (!write_attribute(*attribute, accessor.componentType, points, components, out.data.data() + start)) {
        fail(attribute_at, "Draco cannot convert the attribute to the accessor's component type");
      }
      placed.emplace_back(accessor_index, start);
    }
    if (placed.empty()) return;
    const auto buffer = static_cast<int>(model_.buffers.size());
    model_.buffers.push_back(std::move(out));
    for (const auto& [accessor_index, start] : placed) {
      tinygltf::Accessor& accessor = model_.accessors[accessor_index];
      tinygltf::BufferView decoded_view;
      decoded_view.buffer = buffer;
      decoded_view.byteOffset = start;
      // Draco attributes are scalars and vectors, never matrices: no column padding.
      decoded_view.byteLength = accessor.count *
                                static_cast<std::size_t>(tinygltf::GetNumComponentsInType(accessor.type)) *
                                static_cast<std::size_t>(gltf_component_size(accessor.componentType));
      accessor.bufferView = static_cast<int>(model_.bufferViews.size());
      accessor.byteOffset = 0;
      model_.bufferViews.push_back(decoded_view);
    }
  }

  // Whether `accessor` still needs its data from Draco stream `view`: false when an earlier primitive decoded it
  // from the same stream; an error when a different stream did.
  bool claim(std::size_t accessor, std::size_t view, const std::string& at) {
    const auto [it, inserted] = decoded_from_.emplace(accessor, view);
    if (!inserted && it->second != view) {
      fail(at, fmt::format("accessor {} is decoded from two Draco streams (bufferViews {} and {})", accessor,
                           it->second, view));
    }
    return inserted;
  }

  // Room for `bytes` more at the end of `out`, 4-byte aligned as accessors need; returns where it starts.
  static std::size_t append(tinygltf::Buffer& out, std::size_t bytes) {
    const std::size_t start = (out.data.size() + 3) / 4 * 4;
    out.data.resize(start + bytes);
    return start;
  }

  LoadedGltf& loaded_;
  tinygltf::Model& model_;
  std::map<std::size_t, std::size_t> decoded_from_;  // accessor -> the Draco bufferView it was decoded from
};

}  // namespace

std::optional<json> tinygltf_compatible(const json& doc) {
  std::optional<json> rewritten;
  const auto edit = [&]() -> json& {
    if (!rewritten) rewritten = doc;
    return *rewritten;
  };
  if (doc.contains("buffers")) {
    for (std::size_t b = 0; b < doc["buffers"].size(); ++b) {
      if (!is_meshopt_placeholder_buffer(doc, b)) continue;
      json& buffer = edit()["buffers"][b];
      buffer["byteLength"] = 1;
      buffer["uri"] = "data:application/octet-stream;base64,AA==";
    }
  }
  if (doc.contains("meshes")) {
    for (const json& mesh : doc["meshes"]) {
      for (const json& primitive : mesh["primitives"]) {
        const json* draco = extension(primitive, "KHR_draco_mesh_compression");
        if (!draco || !primitive.contains("indices")) continue;
        const auto indices = primitive["indices"].get<std::size_t>();
        if (doc["accessors"][indices].contains("bufferView")) continue;
        edit()["accessors"][indices]["bufferView"] = (*draco)["bufferView"];
      }
    }
  }
  return rewritten;
}

void decode_compressed_data(LoadedGltf& loaded) {
  decode_meshopt(loaded);
  DracoDecoder(loaded).decode_all();
}

}  // namespace glint::gltf
