// gltf_scene.h's entry points, load_gltf_scene and append_gltf_model: the file read whole, the container
// split and the JSON parsed strictly, the document checked, tinygltf run with glint's file access, the images
// identified, the accessors' data checked; then the scene built from nodes.h, geometry.h, materials.h and
// cameras_lights.h. (Not gltf_scene.cpp: materials.cpp and cameras_lights.cpp include gltf_scene.h, so a
// gltf_scene.cpp including them would make the header and its .cpp one room in an include cycle.)
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>

#include "renderer/base/errors.h"
#include "renderer/base/file_confinement.h"
#include "renderer/base/strict_json.h"
#include "renderer/loaders/gltf/accessors.h"
#include "renderer/loaders/gltf/cameras_lights.h"
#include "renderer/loaders/gltf/compression.h"
#include "renderer/loaders/gltf/container.h"
#include "renderer/loaders/gltf/document.h"
#include "renderer/loaders/gltf/geometry.h"
#include "renderer/loaders/gltf/gltf_scene.h"
#include "renderer/loaders/gltf/loaded_gltf.h"
#include "renderer/loaders/gltf/materials.h"
#include "renderer/loaders/gltf/nodes.h"

namespace glint {
namespace {

namespace fs = std::filesystem;
using gltf::LoadedGltf;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------------------
// tinygltf's file access: only the buffers the document checker has already approved are read, and only
// from the scene's folder (tinygltf would otherwise also try the current directory and expand '~'), and from
// the FileSource the scene is loaded from.

struct FileAccess {
  fs::path base_dir;
  bool allow_external = false;
  const FileSource* files = nullptr;
};

bool file_exists(const std::string& path, void* user) {
  const auto* access = static_cast<const FileAccess*>(user);
  if (!access->files->regular_file_size(path)) return false;
  return access->allow_external || lies_inside(path, access->base_dir, *access->files);
}

std::string expand_nothing(const std::string& path, void*) {
  return path;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  if (!file_exists(path, user)) {
    if (err) *err += "refused to read " + path;
    return false;
  }
  try {
    *out = static_cast<const FileAccess*>(user)->files->read(path, path);
  } catch (const InputError& error) {
    if (err) *err += error.what();
    return false;
  }
  return true;
}

bool write_nothing(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "glint never writes through tinygltf";
  return false;
}

// Images are kept encoded: the renderer decodes the ones a rendered material samples.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// ---------------------------------------------------------------------------------------------------------
// Loading

// With --allow-external, buffer URIs that are absolute paths or file: URLs become paths relative to the
// scene's folder (percent-encoded, as tinygltf decodes them). Returns whether any changed.
bool rewrite_external_buffer_uris(json& doc, const fs::path& base_dir, const std::string& file,
                                  const FileSource& files) {
  bool changed = false;
  if (!doc.contains("buffers")) return false;
  for (std::size_t i = 0; i < doc["buffers"].size(); ++i) {
    json& buffer = doc["buffers"][i];
    if (!buffer.contains("uri")) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (is_data_uri(uri)) continue;
    const fs::path resolved = resolve_gltf_uri(uri, base_dir, true, file, fmt::format("/buffers/{}/uri", i), files);
    const fs::path absolute_base = fs::absolute(base_dir);
    const std::string relative = fs::absolute(resolved).lexically_relative(absolute_base).generic_string();
    // '%' and every byte beyond ASCII are percent-encoded: the document is written out as JSON, which must be UTF-8,
    // and a file name need not be.
    std::string encoded;
    for (char c : relative) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '%' || byte >= 0x80) {
        encoded += fmt::format("%{:02X}", byte);
      } else {
        encoded += c;
      }
    }
    if (encoded != uri) {
      buffer["uri"] = encoded;
      changed = true;
    }
  }
  return changed;
}

std::vector<unsigned char> make_glb(std::string json_text,
                                    const std::optional<std::span<const unsigned char>>& binary) {
  while (json_text.size() % 4 != 0) json_text += ' ';
  std::vector<unsigned char> out;
  const auto put = [&out](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  const std::size_t binary_size = binary ? (binary->size() + 3) / 4 * 4 : 0;
  put(0x46546C67);
  put(2);
  put(static_cast<std::uint32_t>(12 + 8 + json_text.size() + (binary ? 8 + binary_size : 0)));
  put(static_cast<std::uint32_t>(json_text.size()));
  put(0x4E4F534A);
  out.insert(out.end(), json_text.begin(), json_text.end());
  if (binary) {
    put(static_cast<std::uint32_t>(binary_size));
    put(0x004E4942);
    out.insert(out.end(), binary->begin(), binary->end());
    out.resize(out.size() + (binary_size - binary->size()), 0);
  }
  return out;
}

// EXT_texture_webp names a texture's WebP image; glint decodes WebP, so that image is the texture's source (the
// core `source`, when present, is a PNG or JPEG fallback for viewers without the extension).
void use_webp_sources(LoadedGltf& loaded) {
  for (std::size_t t = 0; t < loaded.model.textures.size(); ++t) {
    const json& texture = loaded.doc["textures"][t];
    if (!texture.contains("extensions") || !texture["extensions"].contains("EXT_texture_webp")) continue;
    loaded.model.textures[t].source = texture["extensions"]["EXT_texture_webp"]["source"].get<int>();
  }
}

fs::path folder_of(const fs::path& path) {
  return path.parent_path().empty() ? fs::path(".") : path.parent_path();
}

// `path` is read from `scene_files`; everything its URIs name from `files`, the ConfinedFiles of its folder.
LoadedGltf load_checked(const fs::path& path, bool allow_external, const FileSource& scene_files,
                        const FileSource& files, int max_vertices) {
  LoadedGltf loaded;
  loaded.file = path.string();
  loaded.base_dir = folder_of(path);
  std::vector<unsigned char> bytes = scene_files.read(path, loaded.file);
  if (bytes.empty()) throw InputError(loaded.file, "", "the file is empty");
  GltfContainer container = read_gltf_container(bytes, loaded.file);
  if (!container.binary) std::vector<unsigned char>().swap(bytes);  // the text is the container's copy now
  loaded.doc = parse_json_strictly(container.json_text, loaded.file);
  // A .gltf with a data: buffer is handed to tinygltf rewritten (below), so its text can go before the check decodes.
  const auto is_data_buffer = [](const json& buffer) {
    return buffer.is_object() && buffer.contains("uri") && buffer["uri"].is_string() &&
           is_data_uri(buffer["uri"].get_ref<const std::string&>());
  };
  const json* buffers = loaded.doc.is_object() && loaded.doc.contains("buffers") ? &loaded.doc["buffers"] : nullptr;
  if (!container.binary && buffers && buffers->is_array() &&
      std::any_of(buffers->begin(), buffers->end(), is_data_buffer)) {
    std::string().swap(container.json_text);
  }
  std::map<std::size_t, std::vector<unsigned char>> data_buffers;  // decoded by the check, once
  GltfDocumentContext context{loaded.file, loaded.base_dir, allow_external, container.binary, std::nullopt, &files};
  if (container.binary_chunk) context.binary_chunk_size = container.binary_chunk->size();
  context.max_vertices = max_vertices;
  context.decoded_data_buffers = &data_buffers;
  check_gltf_document(loaded.doc, context);
  // A buffer's data: URI is decoded once, by the check, and tinygltf is given a one-byte stand-in instead, so that
  // neither the URI's text (which the document drops here) nor a second decoding costs memory; the decoded bytes
  // become the buffer's data below.
  // tinygltf reads images stored in bufferViews while it parses, so their buffers keep their data: URIs; and it
  // refused a URI holding more than the byteLength, as glint does here.
  if (loaded.doc.contains("images")) {
    for (const json& image : loaded.doc["images"]) {
      if (!image.contains("bufferView")) continue;
      const auto view = image["bufferView"].get<std::size_t>();
      data_buffers.erase(loaded.doc["bufferViews"][view]["buffer"].get<std::size_t>());
    }
  }
  for (const auto& [index, decoded] : data_buffers) {
    const auto declared = loaded.doc["buffers"][index]["byteLength"].get<std::uint64_t>();
    if (decoded.size() != declared) {
      throw InputError(
          loaded.file, fmt::format("/buffers/{}/uri", index),
          fmt::format("data: URI holds {} bytes, not the declared byteLength {}", decoded.size(), declared));
    }
  }
  for (const auto& [index, decoded] : data_buffers) loaded.doc["buffers"][index]["uri"] = "data:,";
  // tinygltf joins every URI to the base folder, so with --allow-external the external buffers it must read
  // are handed over as relative paths, and a GLB is rebuilt around the new JSON chunk.
  std::vector<unsigned char> rebuilt;
  const bool external = allow_external && rewrite_external_buffer_uris(loaded.doc, loaded.base_dir, loaded.file, files);
  std::optional<json> for_tinygltf = gltf::tinygltf_compatible(loaded.doc);
  if (!data_buffers.empty()) {
    if (!for_tinygltf) for_tinygltf = loaded.doc;
    for (const auto& [index, decoded] : data_buffers) {
      json& buffer = (*for_tinygltf)["buffers"][index];
      buffer["byteLength"] = 1;
      buffer["uri"] = "data:application/octet-stream;base64,AA==";
    }
  }
  std::string json_text;
  if (external || for_tinygltf) {
    json_text = for_tinygltf ? for_tinygltf->dump() : loaded.doc.dump();
    if (container.binary) rebuilt = make_glb(json_text, container.binary_chunk);
    for_tinygltf.reset();
    std::string().swap(container.json_text);  // parsed and rewritten: not needed any more
  } else {
    json_text = std::move(container.json_text);
    if (json_text.empty() && !container.binary) json_text = loaded.doc.dump();  // its text went early (above)
  }
  const std::vector<unsigned char>& glb = rebuilt.empty() ? bytes : rebuilt;

  tinygltf::TinyGLTF parser;
  FileAccess access{loaded.base_dir, allow_external, &files};
  parser.SetFsCallbacks({&file_exists, &expand_nothing, &read_whole_file, &write_nothing, &access});
  parser.SetImageLoader(&keep_encoded_image, nullptr);
  std::string error, warning;
  const std::string base = loaded.base_dir.string();
  const bool ok = container.binary ? parser.LoadBinaryFromMemory(&loaded.model, &error, &warning, glb.data(),
                                                                 static_cast<unsigned int>(glb.size()), base)
                                   : parser.LoadASCIIFromString(&loaded.model, &error, &warning, json_text.data(),
                                                                static_cast<unsigned int>(json_text.size()), base);
  if (!ok) {
    std::string first = error.substr(0, error.find('\n'));
    if (first.empty()) first = "tinygltf could not load the file";
    throw InputError(loaded.file, "", fmt::format("tinygltf: {}", first));
  }
  for (auto& [index, decoded] : data_buffers) loaded.model.buffers[index].data = std::move(decoded);
  use_webp_sources(loaded);
  gltf::decode_compressed_data(loaded);
  // Embedded images must at least be images: their headers are read here, their pixels only when used.
  for (std::size_t i = 0; i < loaded.model.images.size(); ++i) {
    const tinygltf::Image& image = loaded.model.images[i];
    std::string problem;
    if (!image.image.empty()) {
      if (!identify_image(image.image, problem)) throw InputError(loaded.file, fmt::format("/images/{}", i), problem);
    } else if (!image.uri.empty()) {
      const fs::path file = resolve_gltf_uri(image.uri, loaded.base_dir, allow_external, loaded.file,
                                             fmt::format("/images/{}/uri", i), files);
      if (!identify_image_file(file, problem, files)) {
        throw InputError(loaded.file, fmt::format("/images/{}", i), fmt::format("{}: {}", file.string(), problem));
      }
    }
  }
  return loaded;
}

// One warning for the extensions the file uses that glint ignores, and every extension in `glint info`.
void report_extensions(const LoadedGltf& loaded, Scene& scene) {
  const std::vector<std::string> ignored = ignored_gltf_extensions(loaded.doc);
  std::vector<std::string> used;
  if (loaded.doc.contains("extensionsUsed")) used = loaded.doc["extensionsUsed"].get<std::vector<std::string>>();
  const auto list = [](const std::vector<std::string>& names) {
    return names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
  };
  if (!ignored.empty()) {
    scene.warnings.push_back(
        fmt::format("{}: ignoring {} glint does not implement: {} (used, not required: the file "
                    "renders without {})",
                    loaded.file, ignored.size() == 1 ? "an extension" : "extensions", list(ignored),
                    ignored.size() == 1 ? "it" : "them"));
  }
  std::vector<std::string> implemented;
  for (const std::string& name : used) {
    if (std::find(ignored.begin(), ignored.end(), name) == ignored.end()) implemented.push_back(name);
  }
  scene.load_report.push_back(fmt::format("extensions: implemented {}; ignored {}", list(implemented), list(ignored)));
}

// The meshes and materials of `nodes`, one part per drawable primitive, in node order.
std::vector<GltfPart> place_meshes(const tinygltf::Model& model, const std::vector<std::size_t>& nodes,
                                   gltf::NodeGraph& graph, gltf::MeshBuilder& meshes, gltf::MaterialBuilder& materials,
                                   const Scene& scene) {
  std::vector<GltfPart> parts;
  for (std::size_t node_index : nodes) {
    const tinygltf::Node& node = model.nodes[node_index];
    if (node.mesh < 0) continue;
    const auto mesh_index = static_cast<std::size_t>(node.mesh);
    const auto& mesh = model.meshes[mesh_index];
    const bool skinned = node.skin >= 0;
    const std::vector<double>& weights = graph.pose(node_index).weights;
    const bool morphed = std::any_of(weights.begin(), weights.end(), [](double w) { return w != 0.0; });
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const auto built = meshes.mesh_for(node_index, mesh_index, p, skinned, morphed);
      if (!built) continue;
      const tinygltf::Primitive& primitive = mesh.primitives[p];
      const Mesh& scene_mesh = scene.meshes[*built];
      GltfPart part;
      part.node = node.name;
      part.mesh = *built;
      part.material = materials.material_for(primitive.material, scene_mesh,
                                             fmt::format("/meshes/{}/primitives/{}", mesh_index, p));
      // A skinned mesh is posed by its joints alone: its own node's transform does not apply.
      part.world = skinned && scene_mesh.mode == PrimitiveMode::triangles && gltf::has_skin_attributes(primitive)
                       ? glm::dmat4(1.0)
                       : graph.world(node_index);
      parts.push_back(part);
    }
  }
  return parts;
}

std::string node_label(const tinygltf::Model& model, std::size_t node) {
  const std::string& name = model.nodes[node].name;
  return name.empty() ? std::to_string(node) : fmt::format("{} \"{}\"", node, name);
}

// Everything the file holds, for `glint info`: each scene, camera, animation and light, with what of it is used.
FileContents file_contents(const LoadedGltf& loaded, const gltf::AccessorReader& reader,
                           const std::vector<std::size_t>& nodes, const Scene& scene, const LoadOptions& options,
                           std::optional<std::size_t> only_animation) {
  const tinygltf::Model& model = loaded.model;
  FileContents contents;
  const std::optional<std::size_t> rendered_scene = gltf::chosen_scene(loaded, options.scene_index);
  for (std::size_t i = 0; i < model.scenes.size(); ++i) {
    FileItem& item = contents.scenes.emplace_back();
    item.index = i;
    item.name = model.scenes[i].name;
    for (int root : model.scenes[i].nodes) item.nodes.push_back(node_label(model, static_cast<std::size_t>(root)));
    item.used = rendered_scene == i;
  }
  for (std::size_t i = 0; i < model.cameras.size(); ++i) {
    FileItem& item = contents.cameras.emplace_back();
    item.index = i;
    item.name = model.cameras[i].name;
    item.type = model.cameras[i].type;
    for (std::size_t node : nodes) {
      if (model.nodes[node].camera == static_cast<int>(i)) item.nodes.push_back(node_label(model, node));
    }
    item.used = scene.camera.source_path == fmt::format("/cameras/{}", i);
  }
  for (std::size_t i = 0; i < model.animations.size(); ++i) {
    FileItem& item = contents.animations.emplace_back();
    item.index = i;
    item.name = model.animations[i].name;
    item.duration = gltf::animation_duration(model, reader, i);
    item.channels = model.animations[i].channels.size();
    item.used = options.time.has_value() && (!only_animation || *only_animation == i);
  }
  const nlohmann::json& doc = loaded.doc;
  if (doc.contains("extensions") && doc["extensions"].contains("KHR_lights_punctual")) {
    const nlohmann::json& lights = doc["extensions"]["KHR_lights_punctual"]["lights"];
    for (std::size_t i = 0; i < lights.size(); ++i) {
      FileItem& item = contents.lights.emplace_back();
      item.index = i;
      item.name = lights[i].value("name", std::string());
      item.type = lights[i].value("type", std::string());
      for (std::size_t node : nodes) {
        if (gltf::node_light(loaded, node) == i) item.nodes.push_back(node_label(model, node));
      }
      item.used = !item.nodes.empty();
    }
  }
  return contents;
}

}  // namespace

Scene load_gltf_scene(const fs::path& file, const LoadOptions& options, const FileSource& scene_files) {
  // Every file the glTF file names is opened once, beneath its folder (docs/robustness.md, "Bad and hostile files").
  const ConfinedFiles files(scene_files, folder_of(file), options.allow_external);
  const LoadedGltf loaded = load_checked(file, options.allow_external, scene_files, files, options.max_vertices);
  const gltf::AccessorReader reader(loaded.model, loaded.file);
  gltf::check_gltf_data(loaded, reader);

  Scene scene;
  scene.file = loaded.file;
  std::vector<gltf::NodePose> poses = gltf::node_poses(loaded.model);
  std::optional<std::size_t> only_animation;
  if (options.animation) only_animation = gltf::chosen_animation(loaded, *options.animation);
  if (options.time) {
    if (loaded.model.animations.empty()) {
      scene.warnings.push_back(fmt::format("{}: --time {:g}: the file has no animations; it is rendered as it is",
                                           loaded.file, *options.time));
    }
    gltf::apply_animations(loaded.model, reader, *options.time, loaded.file, poses, only_animation);
  }
  gltf::NodeGraph graph(loaded.model, std::move(poses));
  gltf::MeshBuilder meshes(loaded.model, reader, graph, scene);
  gltf::MaterialBuilder materials(loaded.model, loaded.doc, scene, loaded.base_dir, options.allow_external, files);
  const std::vector<std::size_t> nodes = graph.scene_nodes(gltf::chosen_scene(loaded, options.scene_index));
  for (const GltfPart& part : place_meshes(loaded.model, nodes, graph, meshes, materials, scene)) {
    Instance instance;
    instance.name = part.node;
    instance.mesh = part.mesh;
    instance.material = part.material;
    instance.world = part.world;
    instance.source_path = scene.meshes[part.mesh].source_path;
    scene.instances.push_back(instance);
  }
  gltf::place_camera(loaded, nodes, graph, options.camera, scene);
  gltf::place_lights(loaded, nodes, graph, options.light_falloff, scene);
  scene.contents = file_contents(loaded, reader, nodes, scene, options, only_animation);
  const std::size_t images = loaded.model.images.size();
  const std::size_t used = materials.images_decoded_later();
  std::size_t bytes = 0;
  for (const auto& buffer : loaded.model.buffers) bytes += buffer.data.size();
  scene.load_report.push_back(fmt::format("images: {} in the file, {} used by rendered materials, {} never decoded",
                                          images, used, images - used));
  scene.load_report.push_back(
      fmt::format("buffers: {} ({} bytes read); meshes: {} primitive(s) built of {} in the file",
                  loaded.model.buffers.size(), bytes, scene.meshes.size(),
                  std::accumulate(loaded.model.meshes.begin(), loaded.model.meshes.end(), std::size_t{0},
                                  [](std::size_t n, const tinygltf::Mesh& m) { return n + m.primitives.size(); })));
  report_extensions(loaded, scene);
  return scene;
}

std::vector<GltfPart> append_gltf_model(Scene& scene, const fs::path& file, bool allow_external,
                                        const FileSource& scene_files, int max_vertices) {
  const ConfinedFiles files(scene_files, folder_of(file), allow_external);
  const LoadedGltf loaded = load_checked(file, allow_external, scene_files, files, max_vertices);
  const gltf::AccessorReader reader(loaded.model, loaded.file);
  gltf::check_gltf_data(loaded, reader);
  gltf::NodeGraph graph(loaded.model, gltf::node_poses(loaded.model));
  // The parts' source paths name the glTF file: errors in them point there, not into the JSON scene.
  const std::string scene_file = scene.file;
  scene.file = loaded.file;
  gltf::MeshBuilder meshes(loaded.model, reader, graph, scene);
  gltf::MaterialBuilder materials(loaded.model, loaded.doc, scene, loaded.base_dir, allow_external, files);
  std::vector<GltfPart> parts = place_meshes(loaded.model, graph.scene_nodes(gltf::chosen_scene(loaded, std::nullopt)),
                                             graph, meshes, materials, scene);
  scene.file = scene_file;
  return parts;
}

}  // namespace glint
