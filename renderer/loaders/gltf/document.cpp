#include "renderer/loaders/gltf/document.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "renderer/base/errors.h"
#include "renderer/loaders/gltf/container.h"
#include "renderer/loaders/gltf/document_properties.h"
#include "renderer/loaders/gltf/element_formats.h"
#include "renderer/scene/camera.h"

namespace glint {
namespace {

using gltf_document::join;
using nlohmann::json;

constexpr const char* collections[] = {"accessors", "animations", "buffers", "bufferViews", "cameras",
                                       "images",    "materials",  "meshes",  "nodes",       "samplers",
                                       "scenes",    "skins",      "textures"};

class DocumentChecker : gltf_document::DocumentProperties {
 public:
  DocumentChecker(const json& doc, const GltfDocumentContext& context)
      : DocumentProperties(doc, context.file), context_(context) {}

  void check() {
    if (!doc_.is_object()) fail("", "the document must be a JSON object");
    check_asset();
    for (const char* name : collections) {
      if (const json* collection = find(doc_, name)) {
        if (!collection->is_array()) fail(fmt::format("/{}", name), "must be an array");
        for (std::size_t i = 0; i < collection->size(); ++i) {
          if (!(*collection)[i].is_object()) fail(fmt::format("/{}/{}", name, i), "must be an object");
        }
      }
    }
    check_extensions();
    each("buffers", [this](const json& b, const std::string& p, std::size_t) {
      integer(b, p, "byteLength", 1, std::numeric_limits<std::int64_t>::max(), true);
      string(b, p, "uri");
    });
    each("bufferViews", [this](const json& v, const std::string& p, std::size_t) { check_buffer_view(v, p); });
    each("accessors", [this](const json& a, const std::string& p, std::size_t) { check_accessor(a, p); });
    each("images", [this](const json& image, const std::string& p, std::size_t) { check_image(image, p); });
    each("samplers", [this](const json& s, const std::string& p, std::size_t) { check_sampler(s, p); });
    each("textures", [this](const json& t, const std::string& p, std::size_t) {
      reference(t, p, "sampler", "samplers");
      reference(t, p, "source", "images");
      if (const json* webp = extension(t, "EXT_texture_webp")) {
        const std::string at = join(join(p, "extensions"), "EXT_texture_webp");
        if (!webp->is_object()) fail(at, "must be an object");
        reference(*webp, at, "source", "images", true);
      }
    });
    each("materials", [this](const json& m, const std::string& p, std::size_t) { check_material(m, p); });
    each("meshes", [this](const json& m, const std::string& p, std::size_t) { check_mesh(m, p); });
    each("cameras", [this](const json& c, const std::string& p, std::size_t) { check_camera(c, p); });
    each("skins", [this](const json& s, const std::string& p, std::size_t) { check_skin(s, p); });
    each("animations", [this](const json& a, const std::string& p, std::size_t) { check_animation(a, p); });
    check_lights();
    each("nodes", [this](const json& n, const std::string& p, std::size_t) { check_node(n, p); });
    check_node_graph();
    each("scenes", [this](const json& s, const std::string& p, std::size_t) { check_scene(s, p); });
    reference(doc_, "", "scene", "scenes");
    // Resources last, as the validator reports them after the document's own errors.
    each("buffers", [this](const json& b, const std::string& p, std::size_t i) { check_buffer(b, p, i); });
    each("images", [this](const json& image, const std::string& p, std::size_t) {
      if (const auto uri = string(image, p, "uri")) check_uri_resource(*uri, join(p, "uri"), 1);
    });
  }

 private:
  void check_asset() {
    const json* asset = find(doc_, "asset");
    if (!asset) fail("/", "property 'asset' must be defined");
    if (!asset->is_object()) fail("/asset", "must be an object");
    const auto version = string(*asset, "/asset", "version", true);
    if (!version->starts_with("2."))
      fail("/asset/version", fmt::format("unsupported glTF version {}", quoted_for_message(*version)));
  }

  void check_extensions() {
    std::set<std::string> used;
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
      const json* list = find(doc_, key);
      if (!list) continue;
      if (!list->is_array()) fail(fmt::format("/{}", key), "must be an array of strings");
      for (std::size_t i = 0; i < list->size(); ++i) {
        if (!(*list)[i].is_string()) fail(fmt::format("/{}/{}", key, i), "must be a string");
      }
    }
    if (const json* list = find(doc_, "extensionsUsed")) {
      for (const json& name : *list) used.insert(name.get<std::string>());
    }
    if (const json* list = find(doc_, "extensionsRequired")) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const std::string name = (*list)[i].get<std::string>();
        const std::string at = fmt::format("/extensionsRequired/{}", i);
        if (!used.contains(name))
          fail(at, fmt::format("extension {} is required but not in extensionsUsed", quoted_for_message(name)));
        const auto& supported = supported_gltf_extensions();
        if (std::find(supported.begin(), supported.end(), name) == supported.end()) {
          fail(at,
               fmt::format("the file requires extension {}, which glint does not support", quoted_for_message(name)));
        }
      }
    }
  }

  // `buffer`: the index of the buffer the URI is of, whose decoded data: bytes the caller may keep.
  void check_uri_resource(const std::string& uri, const std::string& at, std::size_t minimum_size,
                          std::optional<std::size_t> buffer = std::nullopt) const {
    if (is_data_uri(uri)) {
      auto data = decode_data_uri(uri);
      if (!data) fail(at, "invalid data: URI");
      if (data->bytes.size() < minimum_size) {
        fail(at, fmt::format("data: URI holds {} bytes, less than the declared byteLength {}", data->bytes.size(),
                             minimum_size));
      }
      if (buffer && context_.decoded_data_buffers) (*context_.decoded_data_buffers)[*buffer] = std::move(data->bytes);
      return;
    }
    const std::filesystem::path path =
        resolve_gltf_uri(uri, context_.base_dir, context_.allow_external, context_.file, at, *context_.files);
    const std::optional<std::uintmax_t> size = context_.files->regular_file_size(path);
    if (!size) fail(at, fmt::format("resource not found: {}", path.string()));
    if (*size < minimum_size) {
      fail(at,
           fmt::format("{} has {} bytes, less than the declared byteLength {}", path.string(), *size, minimum_size));
    }
  }

  void check_buffer(const json& buffer, const std::string& pointer, std::size_t index) {
    const auto length = integer(buffer, pointer, "byteLength", 1, std::numeric_limits<std::int64_t>::max(), true);
    const auto uri = string(buffer, pointer, "uri");
    if (uri) {
      check_uri_resource(*uri, join(pointer, "uri"), static_cast<std::size_t>(*length), index);
    } else if (is_meshopt_placeholder_buffer(doc_, index)) {
      // A placeholder for the data EXT_meshopt_compression decodes (its bufferViews are checked to be compressed).
    } else if (!context_.binary || index != 0) {
      fail(pointer, "property 'uri' must be defined (only a GLB's first buffer may refer to its BIN chunk)");
    } else if (!context_.binary_chunk_size) {
      fail(pointer, "the buffer refers to the GLB's BIN chunk, but the file has none");
    } else if (*context_.binary_chunk_size < static_cast<std::size_t>(*length)) {
      fail(pointer, fmt::format("the BIN chunk holds {} bytes, less than the declared byteLength {}",
                                *context_.binary_chunk_size, *length));
    }
  }

  std::int64_t buffer_length(std::size_t buffer) const {
    return doc_["buffers"][buffer]["byteLength"].get<std::int64_t>();
  }

  void check_buffer_view(const json& view, const std::string& pointer) {
    const std::size_t buffer = *reference(view, pointer, "buffer", "buffers", true);
    const auto length = *integer(view, pointer, "byteLength", 1, std::numeric_limits<std::int64_t>::max(), true);
    const auto offset = integer(view, pointer, "byteOffset", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
    const auto stride = integer(view, pointer, "byteStride", 4, 252);
    if (stride && *stride % 4 != 0)
      fail(join(pointer, "byteStride"), fmt::format("{} is not a multiple of 4", *stride));
    integer_in(view, pointer, "target", {34962, 34963});
    if (length > buffer_length(buffer) - offset || offset > buffer_length(buffer)) {
      fail(join(pointer, "byteLength"), fmt::format("the view (offset {}, length {}) does not fit buffer {} ({} bytes)",
                                                    offset, length, buffer, buffer_length(buffer)));
    }
    if (stride && *stride > length) {
      fail(join(pointer, "byteStride"), fmt::format("byteStride {} is greater than byteLength {}", *stride, length));
    }
    const json* meshopt = extension(view, "EXT_meshopt_compression");
    if (meshopt)
      check_meshopt_view(*meshopt, join(join(pointer, "extensions"), "EXT_meshopt_compression"), length, stride);
    if (!meshopt && is_meshopt_placeholder_buffer(doc_, buffer)) {
      fail(join(pointer, "buffer"),
           fmt::format("buffer {} holds no data of its own (an EXT_meshopt_compression fallback), but this bufferView "
                       "is not compressed",
                       buffer));
    }
  }

  // EXT_meshopt_compression's rules for the compressed data of a bufferView of `length` bytes.
  void check_meshopt_view(const json& meshopt, const std::string& at, std::int64_t length,
                          std::optional<std::int64_t> view_stride) {
    if (!meshopt.is_object()) fail(at, "must be an object");
    const std::size_t source = *reference(meshopt, at, "buffer", "buffers", true);
    if (is_meshopt_fallback_buffer(doc_["buffers"][source])) {
      fail(join(at, "buffer"),
           fmt::format("buffer {} is a fallback buffer; compressed data cannot come from it", source));
    }
    const auto offset = integer(meshopt, at, "byteOffset", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
    const auto compressed = *integer(meshopt, at, "byteLength", 1, std::numeric_limits<std::int64_t>::max(), true);
    const auto stride = *integer(meshopt, at, "byteStride", 1, 256, true);
    const auto count = *integer(meshopt, at, "count", 1, std::numeric_limits<std::int64_t>::max(), true);
    check_vertex_budget(count, join(at, "count"), "compressed bufferView");
    one_of(meshopt, at, "mode", {"ATTRIBUTES", "TRIANGLES", "INDICES"}, true);
    one_of(meshopt, at, "filter", {"NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL"});
    const std::string mode = meshopt["mode"].get<std::string>();
    const std::string filter = meshopt.value("filter", std::string("NONE"));
    if (compressed > buffer_length(source) - offset || offset > buffer_length(source)) {
      fail(join(at, "byteLength"), fmt::format("the compressed data (offset {}, length {}) does not fit buffer {} ({} "
                                               "bytes)",
                                               offset, compressed, source, buffer_length(source)));
    }
    if (view_stride && *view_stride != stride) {
      fail(join(at, "byteStride"), fmt::format("{} differs from the bufferView's byteStride {}", stride, *view_stride));
    }
    if (count > length / stride || count * stride != length) {
      fail(join(at, "count"),
           fmt::format("count {} times byteStride {} is not the bufferView's byteLength {}", count, stride, length));
    }
    const auto rule = [&](bool holds, const std::string& message) {
      if (!holds) fail(at, message);
    };
    if (mode == "ATTRIBUTES") {
      rule(stride % 4 == 0, fmt::format("byteStride {} of ATTRIBUTES data is not a multiple of 4", stride));
    } else {
      rule(stride == 2 || stride == 4, fmt::format("byteStride {} of {} data must be 2 or 4", stride, mode));
      rule(filter == "NONE", fmt::format("{} data cannot have the filter {}", mode, filter));
      rule(mode != "TRIANGLES" || count % 3 == 0, fmt::format("TRIANGLES count {} is not a multiple of 3", count));
    }
    rule(filter != "OCTAHEDRAL" || stride == 4 || stride == 8,
         fmt::format("OCTAHEDRAL data must have byteStride 4 or 8, not {}", stride));
    rule(filter != "QUATERNION" || stride == 8, fmt::format("QUATERNION data must have byteStride 8, not {}", stride));
    rule(filter != "EXPONENTIAL" || stride % 4 == 0,
         fmt::format("EXPONENTIAL data must have a byteStride that is a multiple of 4, not {}", stride));
  }

  const json& buffer_view(std::size_t index) const { return doc_["bufferViews"][index]; }

  // A run of `count` elements of `element_size` bytes, `stride` apart, from `offset` in buffer view `view`,
  // must lie inside the view; the arithmetic is checked against overflow.
  void check_range(const std::string& at, std::size_t view, std::int64_t offset, std::int64_t count,
                   std::int64_t element_size, std::int64_t stride) const {
    const std::int64_t view_length = buffer_view(view)["byteLength"].get<std::int64_t>();
    const std::int64_t available = view_length - offset - element_size;
    if (offset > view_length || available < 0 || (count > 1 && (count - 1) > available / stride)) {
      fail(at, fmt::format("{} elements of {} bytes every {} bytes from offset {} do not fit bufferView {} ({} bytes)",
                           count, element_size, stride, offset, view, view_length));
    }
  }

  void check_accessor(const json& accessor, const std::string& pointer) {
    const auto view = reference(accessor, pointer, "bufferView", "bufferViews");
    const auto offset = integer(accessor, pointer, "byteOffset", 0, std::numeric_limits<std::int64_t>::max());
    if (offset && !view) fail(join(pointer, "byteOffset"), "byteOffset requires 'bufferView' to be defined");
    integer_in(accessor, pointer, "componentType", {5120, 5121, 5122, 5123, 5125, 5126}, true);
    one_of(accessor, pointer, "type", {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"}, true);
    const auto count = *integer(accessor, pointer, "count", 1, std::numeric_limits<std::int64_t>::max(), true);
    check_vertex_budget(count, join(pointer, "count"), "accessor");
    const int component_type = accessor["componentType"].get<int>();
    const std::string type = accessor["type"].get<std::string>();
    if (const json* normalized = find(accessor, "normalized")) {
      if (!normalized->is_boolean()) fail(join(pointer, "normalized"), "must be a boolean");
      if (normalized->get<bool>() && (component_type == 5125 || component_type == 5126)) {
        fail(join(pointer, "normalized"), "only (unsigned) byte and short accessors can be normalized");
      }
    }
    const std::size_t components = static_cast<std::size_t>(gltf_component_count(type));
    numbers(accessor, pointer, "min", components);
    numbers(accessor, pointer, "max", components);
    const std::int64_t component_size = gltf_component_size(component_type);
    const auto element_size = static_cast<std::int64_t>(gltf_element_size(component_type, type));
    if (view) {
      const std::int64_t start = offset.value_or(0);
      if (start % component_size != 0) {
        fail(join(pointer, "byteOffset"),
             fmt::format("offset {} is not a multiple of the component size {}", start, component_size));
      }
      const std::int64_t view_offset = buffer_view(*view).value("byteOffset", std::int64_t{0});
      if ((view_offset + start) % component_size != 0) {
        fail(pointer, fmt::format("the accessor's total byte offset {} is not a multiple of the component size {}",
                                  view_offset + start, component_size));
      }
      const std::int64_t stride = buffer_view(*view).value("byteStride", element_size);
      if (stride < element_size) {
        fail(pointer, fmt::format("bufferView {} has byteStride {}, less than the element size {}", *view, stride,
                                  element_size));
      }
      check_range(pointer, *view, start, count, element_size, stride);
    }
    if (const json* sparse = find(accessor, "sparse"))
      check_sparse(*sparse, join(pointer, "sparse"), count, element_size);
  }

  void check_sparse(const json& sparse, const std::string& pointer, std::int64_t accessor_count,
                    std::int64_t element_size) {
    if (!sparse.is_object()) fail(pointer, "must be an object");
    const auto count = *integer(sparse, pointer, "count", 1, std::numeric_limits<std::int64_t>::max(), true);
    if (count > accessor_count) {
      fail(join(pointer, "count"),
           fmt::format("the sparse accessor overrides {} elements, but the accessor has {}", count, accessor_count));
    }
    for (const char* part : {"indices", "values"}) {
      const json* block = find(sparse, part);
      const std::string at = join(pointer, part);
      if (!block || !block->is_object()) fail(pointer, fmt::format("property '{}' must be an object", part));
      const std::size_t view = *reference(*block, at, "bufferView", "bufferViews", true);
      if (find(buffer_view(view), "byteStride")) {
        fail(join(at, "bufferView"),
             fmt::format("bufferView {} has a byteStride; sparse data must be tightly packed", view));
      }
      const std::int64_t offset =
          integer(*block, at, "byteOffset", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
      std::int64_t size = element_size;
      if (std::string_view(part) == "indices") {
        integer_in(*block, at, "componentType", {5121, 5123, 5125}, true);
        size = gltf_component_size((*block)["componentType"].get<int>());
      }
      if (offset % std::min<std::int64_t>(size, 4) != 0) fail(join(at, "byteOffset"), "misaligned byteOffset");
      check_range(at, view, offset, count, size, size);
    }
  }

  void check_image(const json& image, const std::string& pointer) {
    const auto uri = string(image, pointer, "uri");
    const auto view = reference(image, pointer, "bufferView", "bufferViews");
    if (uri.has_value() == view.has_value()) fail(pointer, "exactly one of 'uri' and 'bufferView' must be defined");
    if (uses("EXT_texture_webp")) {
      one_of(image, pointer, "mimeType", {"image/png", "image/jpeg", "image/webp"}, view.has_value());
    } else {
      one_of(image, pointer, "mimeType", {"image/png", "image/jpeg"}, view.has_value());
    }
  }

  void check_sampler(const json& sampler, const std::string& pointer) {
    integer_in(sampler, pointer, "magFilter", {9728, 9729});
    integer_in(sampler, pointer, "minFilter", {9728, 9729, 9984, 9985, 9986, 9987});
    integer_in(sampler, pointer, "wrapS", {33071, 33648, 10497});
    integer_in(sampler, pointer, "wrapT", {33071, 33648, 10497});
  }

  void texture_info(const json& holder, const std::string& pointer, std::string_view key) {
    const json* info = find(holder, key);
    if (!info) return;
    const std::string at = join(pointer, key);
    if (!info->is_object()) fail(at, "must be an object");
    reference(*info, at, "index", "textures", true);
    integer(*info, at, "texCoord", 0, 31);
    number(*info, at, "scale", -1e30, 1e30);
    number(*info, at, "strength", 0, 1);
    if (const json* extensions = find(*info, "extensions")) {
      if (const json* transform = find(*extensions, "KHR_texture_transform")) {
        const std::string t = join(join(at, "extensions"), "KHR_texture_transform");
        numbers(*transform, t, "offset", 2);
        numbers(*transform, t, "scale", 2);
        number(*transform, t, "rotation", -1e30, 1e30);
        integer(*transform, t, "texCoord", 0, 31);
      }
    }
  }

  void check_material(const json& material, const std::string& pointer) {
    if (const json* pbr = find(material, "pbrMetallicRoughness")) {
      const std::string at = join(pointer, "pbrMetallicRoughness");
      if (!pbr->is_object()) fail(at, "must be an object");
      numbers(*pbr, at, "baseColorFactor", 4, 0, 1);
      number(*pbr, at, "metallicFactor", 0, 1);
      number(*pbr, at, "roughnessFactor", 0, 1);
      texture_info(*pbr, at, "baseColorTexture");
      texture_info(*pbr, at, "metallicRoughnessTexture");
    }
    texture_info(material, pointer, "normalTexture");
    texture_info(material, pointer, "occlusionTexture");
    texture_info(material, pointer, "emissiveTexture");
    numbers(material, pointer, "emissiveFactor", 3, 0, 1);
    one_of(material, pointer, "alphaMode", {"OPAQUE", "MASK", "BLEND"});
    number(material, pointer, "alphaCutoff", 0, std::numeric_limits<double>::max());
    if (const json* flag = find(material, "doubleSided"); flag && !flag->is_boolean()) {
      fail(join(pointer, "doubleSided"), "must be a boolean");
    }
    if (const json* extensions = find(material, "extensions")) {
      if (const json* strength = find(*extensions, "KHR_materials_emissive_strength")) {
        number(*strength, join(join(pointer, "extensions"), "KHR_materials_emissive_strength"), "emissiveStrength", 0,
               std::numeric_limits<double>::max());
      }
    }
  }

  void attribute_map(const json& attributes, const std::string& at) const {
    if (!attributes.is_object()) fail(at, "must be an object");
    for (const auto& [semantic, value] : attributes.items()) index_value(value, join(at, semantic), "accessors");
  }

  bool quantized() const {
    const json* used = find(doc_, "extensionsUsed");
    return used && std::find(used->begin(), used->end(), "KHR_mesh_quantization") != used->end();
  }

  // The accessor formats glTF allows for each attribute semantic (3.7.2.1), plus KHR_mesh_quantization's.
  void check_attribute_formats(const json& attributes, const std::string& at) const {
    if (attributes.empty()) return;
    for (const auto& [semantic, value] : attributes.items()) {
      const json& accessor = doc_["accessors"][value.get<std::size_t>()];
      const std::string type = accessor["type"].get<std::string>();
      const int component = accessor["componentType"].get<int>();
      const bool normalized = accessor.value("normalized", false);
      const bool floating = component == 5126;
      const bool unorm = normalized && (component == 5121 || component == 5123);
      const bool snorm = normalized && (component == 5120 || component == 5122);
      const bool q = quantized();
      bool ok = true;
      if (semantic == "POSITION") {
        ok = type == "VEC3" && (floating || (q && component != 5125));
      } else if (semantic == "NORMAL") {
        ok = type == "VEC3" && (floating || (q && snorm));
      } else if (semantic == "TANGENT") {
        ok = type == "VEC4" && (floating || (q && snorm));
      } else if (semantic.starts_with("TEXCOORD_")) {
        ok = type == "VEC2" && (floating || unorm || (q && component != 5125));
      } else if (semantic.starts_with("COLOR_")) {
        ok = (type == "VEC3" || type == "VEC4") && (floating || unorm);
      } else if (semantic.starts_with("JOINTS_")) {
        ok = type == "VEC4" && !normalized && (component == 5121 || component == 5123);
      } else if (semantic.starts_with("WEIGHTS_")) {
        ok = type == "VEC4" && (floating || unorm);
      }
      const std::string attribute_at = join(at, semantic);
      if (!ok) {
        fail(attribute_at, fmt::format("invalid accessor format {{{}, {}{}}} for {}", type,
                                       gltf_component_name(component), normalized ? " normalized" : "", semantic));
      }
    }
    // Counts are compared with POSITION's, so the message names the attribute that differs.
    const json* position = find(attributes, "POSITION");
    const auto reference_count = [&](const json& value) {
      return doc_["accessors"][value.get<std::size_t>()]["count"].get<std::int64_t>();
    };
    const std::int64_t expected = reference_count(position ? *position : attributes.begin().value());
    for (const auto& [semantic, value] : attributes.items()) {
      const std::int64_t count = reference_count(value);
      if (count != expected) {
        fail(join(at, semantic),
             fmt::format("all accessors of a primitive must have the same count ({} here, {} for {})", count, expected,
                         position ? "POSITION" : "the first attribute"));
      }
    }
  }

  void check_index_format(std::size_t index, const std::string& at) const {
    const json& accessor = doc_["accessors"][index];
    const int c = accessor["componentType"].get<int>();
    if (accessor["type"] != "SCALAR" || accessor.value("normalized", false) || (c != 5121 && c != 5123 && c != 5125)) {
      fail(at,
           fmt::format("invalid indices accessor format {{{}, {}}}; must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or "
                       "UNSIGNED_INT",
                       accessor["type"].get<std::string>(), gltf_component_name(c)));
    }
    if (const auto view = accessor.find("bufferView"); view != accessor.end()) {
      if (buffer_view(view->get<std::size_t>()).contains("byteStride")) {
        fail(at, "the indices' bufferView must not have a byteStride");
      }
    }
  }

  // KHR_draco_mesh_compression: the compressed bufferView, and a Draco attribute id for attributes of the primitive.
  void check_draco_primitive(const json& draco, const json& primitive, const std::string& at) const {
    if (!draco.is_object()) fail(at, "must be an object");
    reference(draco, at, "bufferView", "bufferViews", true);
    const json* attributes = find(draco, "attributes");
    if (!attributes || !attributes->is_object()) fail(at, "property 'attributes' must be an object");
    for (const auto& [semantic, id] : attributes->items()) {
      const std::string attribute_at = join(join(at, "attributes"), semantic);
      if (!id.is_number_unsigned()) fail(attribute_at, fmt::format("must be a Draco attribute id, got {}", id.dump()));
      if (!primitive["attributes"].contains(semantic)) {
        fail(attribute_at, fmt::format("the primitive has no attribute {}", semantic));
      }
    }
    const int mode = primitive.value("mode", 4);
    if (mode != 4 && mode != 0) {
      fail(at, fmt::format("a Draco-compressed primitive must be TRIANGLES or POINTS, not mode {}", mode));
    }
  }

  void check_mesh(const json& mesh, const std::string& pointer) {
    const json* primitives = find(mesh, "primitives");
    if (!primitives) fail(pointer, "property 'primitives' must be defined");
    if (!primitives->is_array() || primitives->empty()) fail(join(pointer, "primitives"), "must be a non-empty array");
    numbers(mesh, pointer, "weights", 0);
    for (std::size_t i = 0; i < primitives->size(); ++i) {
      const json& primitive = (*primitives)[i];
      const std::string at = fmt::format("{}/primitives/{}", pointer, i);
      if (!primitive.is_object()) fail(at, "must be an object");
      const json* attributes = find(primitive, "attributes");
      if (!attributes) fail(at, "property 'attributes' must be defined");
      attribute_map(*attributes, join(at, "attributes"));
      check_attribute_formats(*attributes, join(at, "attributes"));
      if (const auto indices = reference(primitive, at, "indices", "accessors"))
        check_index_format(*indices, join(at, "indices"));
      if (const json* draco = extension(primitive, "KHR_draco_mesh_compression"))
        check_draco_primitive(*draco, primitive, join(join(at, "extensions"), "KHR_draco_mesh_compression"));
      reference(primitive, at, "material", "materials");
      integer(primitive, at, "mode", 0, 6);
      if (const json* targets = find(primitive, "targets")) {
        if (!targets->is_array()) fail(join(at, "targets"), "must be an array");
        for (std::size_t t = 0; t < targets->size(); ++t)
          attribute_map((*targets)[t], fmt::format("{}/targets/{}", at, t));
      }
    }
  }

  void check_camera(const json& camera, const std::string& pointer) {
    one_of(camera, pointer, "type", {"perspective", "orthographic"}, true);
    const std::string type = camera["type"].get<std::string>();
    const json* block = find(camera, type);
    const std::string at = join(pointer, type);
    if (!block || !block->is_object()) fail(pointer, fmt::format("property '{}' must be an object", type));
    constexpr double big = std::numeric_limits<double>::max();
    if (type == "perspective") {
      number(*block, at, "yfov", 1e-9, 3.1415926535, true);
      const double near = *number(*block, at, "znear", 1e-300, big, true);
      const auto far = number(*block, at, "zfar", 0, big);
      if (far && *far <= near) fail(join(at, "zfar"), fmt::format("zfar {} must be greater than znear {}", *far, near));
      number(*block, at, "aspectRatio", 1e-9, big);
    } else {
      for (const char* key : {"xmag", "ymag"}) {
        const double mag = *number(*block, at, key, -big, big, true);
        if (mag == 0) fail(join(at, key), "must not be zero");
      }
      const double near = *number(*block, at, "znear", 0, big, true);
      const double far = *number(*block, at, "zfar", 0, big, true);
      if (far <= near) fail(join(at, "zfar"), fmt::format("zfar {} must be greater than znear {}", far, near));
    }
  }

  void check_skin(const json& skin, const std::string& pointer) {
    reference(skin, pointer, "inverseBindMatrices", "accessors");
    reference(skin, pointer, "skeleton", "nodes");
    const json* joints = find(skin, "joints");
    if (!joints || !joints->is_array() || joints->empty()) fail(join(pointer, "joints"), "must be a non-empty array");
    for (std::size_t i = 0; i < joints->size(); ++i)
      index_value((*joints)[i], join(join(pointer, "joints"), i), "nodes");
  }

  void check_animation(const json& animation, const std::string& pointer) {
    const json* samplers = find(animation, "samplers");
    const json* channels = find(animation, "channels");
    if (!samplers || !samplers->is_array()) fail(join(pointer, "samplers"), "must be an array");
    if (!channels || !channels->is_array()) fail(join(pointer, "channels"), "must be an array");
    for (std::size_t i = 0; i < samplers->size(); ++i) {
      const std::string at = join(join(pointer, "samplers"), i);
      reference((*samplers)[i], at, "input", "accessors", true);
      reference((*samplers)[i], at, "output", "accessors", true);
      one_of((*samplers)[i], at, "interpolation", {"LINEAR", "STEP", "CUBICSPLINE"});
    }
    for (std::size_t i = 0; i < channels->size(); ++i) {
      const std::string at = join(join(pointer, "channels"), i);
      integer((*channels)[i], at, "sampler", 0, static_cast<std::int64_t>(samplers->size()) - 1, true);
      const json* target = find((*channels)[i], "target");
      if (!target || !target->is_object()) fail(at, "property 'target' must be an object");
      reference(*target, join(at, "target"), "node", "nodes");
      one_of(*target, join(at, "target"), "path", {"translation", "rotation", "scale", "weights"}, true);
    }
  }

  std::size_t light_count() const {
    const json* extensions = find(doc_, "extensions");
    const json* lights = extensions ? find(*extensions, "KHR_lights_punctual") : nullptr;
    const json* list = lights ? find(*lights, "lights") : nullptr;
    return list && list->is_array() ? list->size() : 0;
  }

  void check_lights() {
    const json* extensions = find(doc_, "extensions");
    const json* block = extensions ? find(*extensions, "KHR_lights_punctual") : nullptr;
    if (!block) return;
    const std::string pointer = "/extensions/KHR_lights_punctual";
    const json* lights = find(*block, "lights");
    if (!lights || !lights->is_array()) fail(join(pointer, "lights"), "must be an array");
    constexpr double big = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const json& light = (*lights)[i];
      const std::string at = fmt::format("{}/lights/{}", pointer, i);
      if (!light.is_object()) fail(at, "must be an object");
      one_of(light, at, "type", {"directional", "point", "spot"}, true);
      numbers(light, at, "color", 3, 0, 1);
      number(light, at, "intensity", 0, big);
      number(light, at, "range", 1e-300, big);
      if (light["type"] == "spot") {
        const json* spot = find(light, "spot");
        if (!spot || !spot->is_object()) fail(at, "property 'spot' must be an object");
        const double inner = number(*spot, join(at, "spot"), "innerConeAngle", 0, 1.5707963268).value_or(0);
        const double outer = number(*spot, join(at, "spot"), "outerConeAngle", 1e-9, 1.5707963268).value_or(0.785398);
        if (inner >= outer) fail(join(at, "spot"), "innerConeAngle must be less than outerConeAngle");
      }
    }
  }

  void check_node(const json& node, const std::string& pointer) {
    reference(node, pointer, "camera", "cameras");
    reference(node, pointer, "mesh", "meshes");
    reference(node, pointer, "skin", "skins");
    numbers(node, pointer, "matrix", 16);
    numbers(node, pointer, "translation", 3);
    numbers(node, pointer, "rotation", 4, -1, 1);
    numbers(node, pointer, "scale", 3);
    numbers(node, pointer, "weights", 0);
    if (find(node, "matrix") && (find(node, "translation") || find(node, "rotation") || find(node, "scale"))) {
      fail(join(pointer, "matrix"), "a node cannot have both a matrix and translation/rotation/scale");
    }
    if (const json* matrix = find(node, "matrix")) {
      std::array<double, 16> elements{};
      for (std::size_t i = 0; i < elements.size(); ++i) elements[i] = (*matrix)[i].get<double>();
      if (!is_affine(elements)) fail(join(pointer, "matrix"), not_affine_problem);
    }
    if (const json* rotation = find(node, "rotation")) {
      double length2 = 0;
      for (const json& c : *rotation) length2 += c.get<double>() * c.get<double>();
      if (std::abs(std::sqrt(length2) - 1.0) > 1e-3) {
        fail(join(pointer, "rotation"), fmt::format("the quaternion is not of unit length ({})", std::sqrt(length2)));
      }
    }
    if (const json* children = find(node, "children")) {
      if (!children->is_array()) fail(join(pointer, "children"), "must be an array");
      std::set<std::size_t> seen;
      for (std::size_t i = 0; i < children->size(); ++i) {
        const std::size_t child = index_value((*children)[i], join(join(pointer, "children"), i), "nodes");
        if (!seen.insert(child).second) fail(join(join(pointer, "children"), i), "duplicate child");
      }
    }
    if (const json* extensions = find(node, "extensions")) {
      if (const json* light = find(*extensions, "KHR_lights_punctual")) {
        const std::string at = join(join(pointer, "extensions"), "KHR_lights_punctual");
        const auto index = integer(*light, at, "light", 0, std::numeric_limits<std::int64_t>::max(), true);
        if (static_cast<std::size_t>(*index) >= light_count()) {
          fail(join(at, "light"), fmt::format("unresolved reference {}: there are {} lights", *index, light_count()));
        }
      }
    }
  }

  // Checked before anything is allocated for them: an accessor without a bufferView (or a compressed one) declares
  // elements its file never paid for.
  void check_vertex_budget(std::int64_t count, const std::string& pointer, std::string_view what) const {
    if (count <= context_.max_vertices) return;
    throw InputError(context_.file, pointer,
                     fmt::format("the {} has {} elements, more than the budget of {} (--max-vertices)", what, count,
                                 context_.max_vertices),
                     "pass --max-vertices N to allow more, if the file is trusted and the machine has the memory");
  }

  // Every node has at most one parent and no node is its own ancestor.
  void check_node_graph() {
    const std::size_t count = size_of("nodes");
    std::vector<std::optional<std::size_t>> parent(count);
    for (std::size_t i = 0; i < count; ++i) {
      const json* children = find(doc_["nodes"][i], "children");
      if (!children) continue;
      for (std::size_t c = 0; c < children->size(); ++c) {
        const std::size_t child = (*children)[c].get<std::size_t>();
        if (parent[child]) {
          fail(fmt::format("/nodes/{}/children/{}", i, c),
               fmt::format("node {} already has parent {}; a node may have only one", child, *parent[child]));
        }
        parent[child] = i;
      }
    }
    // Each node has one parent at most, so following parents from any node ends at a root or runs into a loop.
    // Every node is walked once: a walk stops at a node an earlier walk settled (linear in the node count, where
    // walking every node's whole chain was quadratic: 8.8 s for a chain of 100,000).
    enum class Walk : unsigned char { unvisited, on_this_walk, settled };
    std::vector<Walk> state(count, Walk::unvisited);
    std::vector<std::size_t> walk;
    for (std::size_t i = 0; i < count; ++i) {
      walk.clear();
      std::optional<std::size_t> at = i;
      for (; at && state[*at] == Walk::unvisited; at = parent[*at]) {
        state[*at] = Walk::on_this_walk;
        walk.push_back(*at);
      }
      // The walk ran into itself: i lies on a loop or leads into one, and no earlier node did.
      if (at && state[*at] == Walk::on_this_walk) fail(fmt::format("/nodes/{}", i), "the node is part of a node loop");
      for (std::size_t settled : walk) state[settled] = Walk::settled;
    }
    parents_ = std::move(parent);
  }

  void check_scene(const json& scene, const std::string& pointer) {
    const json* nodes = find(scene, "nodes");
    if (!nodes) return;
    if (!nodes->is_array() || nodes->empty()) fail(join(pointer, "nodes"), "must be a non-empty array");
    std::set<std::size_t> seen;
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const std::string at = join(join(pointer, "nodes"), i);
      const std::size_t node = index_value((*nodes)[i], at, "nodes");
      if (parents_[node])
        fail(at, fmt::format("node {} is not a root node (its parent is node {})", node, *parents_[node]));
      if (!seen.insert(node).second) fail(at, "duplicate node");
    }
  }

  const GltfDocumentContext& context_;
  std::vector<std::optional<std::size_t>> parents_;
};

}  // namespace

bool is_meshopt_fallback_buffer(const nlohmann::json& buffer) {
  if (!buffer.is_object() || !buffer.contains("extensions") || !buffer["extensions"].is_object()) return false;
  const auto meshopt = buffer["extensions"].find("EXT_meshopt_compression");
  if (meshopt == buffer["extensions"].end() || !meshopt->is_object()) return false;
  const auto fallback = meshopt->find("fallback");
  return fallback != meshopt->end() && fallback->is_boolean() && fallback->get<bool>();
}

std::vector<std::string> ignored_gltf_extensions(const nlohmann::json& doc) {
  std::vector<std::string> ignored;
  const auto used = doc.find("extensionsUsed");
  if (used == doc.end() || !used->is_array()) return ignored;
  const auto& supported = supported_gltf_extensions();
  for (const nlohmann::json& name : *used) {
    if (name.is_string() && std::find(supported.begin(), supported.end(), name.get<std::string>()) == supported.end())
      ignored.push_back(name.get<std::string>());
  }
  return ignored;
}

bool is_meshopt_placeholder_buffer(const nlohmann::json& doc, std::size_t buffer) {
  const nlohmann::json& entry = doc["buffers"][buffer];
  if (!entry.is_object() || entry.contains("uri")) return false;
  if (is_meshopt_fallback_buffer(entry)) return true;
  const auto used = doc.find("extensionsUsed");
  return buffer != 0 && used != doc.end() && used->is_array() &&
         std::find(used->begin(), used->end(), "EXT_meshopt_compression") != used->end();
}

void check_gltf_document(const nlohmann::json& doc, const GltfDocumentContext& context) {
  DocumentChecker(doc, context).check();
}

}  // namespace glint
