#include "renderer/loaders/json_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <variant>

#include "renderer/base/errors.h"
#include "renderer/base/file_confinement.h"
#include "renderer/base/strict_json.h"
#include "renderer/loaders/gltf/gltf_scene.h"
#include "renderer/loaders/set_overrides.h"
#include "renderer/scene/builtin_meshes.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/scene_validate.h"

namespace glint::embedded {
extern const std::string_view crates_json;
}

namespace glint {
namespace {

using nlohmann::json;

constexpr int format_version = 1;
constexpr std::string_view builtin_crate_texture = "builtin:crate";

using strict_json::child;
using strict_json::describe;
using strict_json::join;
using strict_json::nearest_name;
using Reader = strict_json::Reader;

// ---------------------------------------------------------------------------------------------------------
// The scene format

// Name -> index for the named sections, so references can be resolved and misspellings suggested.
class NameIndex {
 public:
  void add(const std::string& name, std::size_t index) { indices_.emplace(name, index); }

  std::optional<std::size_t> find(const std::string& name) const {
    if (const auto it = indices_.find(name); it != indices_.end()) return it->second;
    return std::nullopt;
  }

  std::size_t resolve(const Reader& reader, const std::string& name, const std::string& pointer, std::string_view kind,
                      std::string_view section) const {
    if (const auto it = indices_.find(name); it != indices_.end()) return it->second;
    std::vector<std::string> names;
    for (const auto& entry : indices_) names.push_back(entry.first);
    std::string message = fmt::format("no {} named \"{}\"", kind, name);
    if (auto suggestion = nearest_name(name, names)) {
      message += fmt::format(" (did you mean \"{}\"?)", *suggestion);
    } else if (names.empty()) {
      message += fmt::format(" (the scene has no \"{}\")", section);
    } else {
      message += fmt::format(" (the scene's {}: {})", section, join(names));
    }
    reader.fail(pointer, message);
  }

 private:
  std::map<std::string, std::size_t> indices_;
};

glm::dmat4 parse_matrix(const Reader& reader, const json& value, const std::string& pointer) {
  const std::vector<double> elements = reader.numbers(value, pointer, 16, 16);
  glm::dmat4 m(1.0);
  std::size_t next = 0;  // the elements are column-major, as glm stores them
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) m[column][row] = elements[next++];
  }
  if (!is_affine(std::span<const double, 16>(elements.data(), 16))) reader.fail(pointer, not_affine_problem);
  return m;
}

glm::dmat4 parse_trs(const Reader& reader, const json& value, const std::string& pointer) {
  glm::dvec3 translate(0.0);
  glm::dvec3 axis(0.0, 1.0, 0.0);
  double degrees = 0.0;
  glm::dvec3 scale(1.0);
  if (const json* t = Reader::find(value, "translate")) translate = reader.vec3(*t, child(pointer, "translate"));
  if (const json* r = Reader::find(value, "rotate")) {
    const std::string rotate_pointer = child(pointer, "rotate");
    reader.check_keys(*r, rotate_pointer, {"axis", "deg"}, "rotate");
    const std::string axis_pointer = child(rotate_pointer, "axis");
    axis = reader.vec3(reader.required(*r, rotate_pointer, "axis"), axis_pointer);
    if (!(glm::length(axis) > 0)) reader.fail(axis_pointer, "the rotation axis must not be the zero vector");
    degrees = reader.number(reader.required(*r, rotate_pointer, "deg"), child(rotate_pointer, "deg"));
  }
  if (const json* s = Reader::find(value, "scale")) {
    const std::string scale_pointer = child(pointer, "scale");
    // A zero component flattens the instance; its normals come from the cofactor matrix, which stays defined
    // (docs/dev/numerics.md, "Normal matrix"), as a glTF node's zero scale does.
    scale = reader.vec3(*s, scale_pointer);
  }
  return compose_transform(translate, axis, degrees, scale);
}

// The "instances" section, read element by element. Streamed (parse_json_strictly's sink), each element is read as
// soon as it is parsed and its JSON dropped, so that 10^6 instances never exist as a JSON document (docs/robustness.md,
// "Bad and hostile files"); the first problem is kept and reported when the section's turn comes, after the sections
// before it, as reading the whole document would have. Each read instance holds its transform and source path,
// and in place of its mesh and material the ids of their names, resolved once the whole file is read (the sections
// they name may come after it).
class InstanceReader {
 public:
  static constexpr std::size_t no_name = std::numeric_limits<std::size_t>::max();  // no "material"

  InstanceReader(const Reader& reader, int max_vertices) : reader_(reader), max_vertices_(max_vertices) {}

  // Reads the element at `index`, until the first problem or the budget; after that only counts. Past the budget
  // the file is refused whatever follows, and what was read is let go at once.
  void read(std::size_t index, const json& value) {
    count_ = index + 1;
    if (index == static_cast<std::size_t>(max_vertices_)) read_ = {};
    if (problem_ || index >= static_cast<std::size_t>(max_vertices_)) return;
    try {
      read_one(index, value);
    } catch (const InputError&) {
      problem_ = std::current_exception();
    }
  }

  std::vector<Instance>& instances() { return read_; }
  std::size_t count() const { return count_; }  // the elements the section has
  const std::string& name(std::size_t id) const { return names_[id]; }
  // The problem kept: reported after the names of the instances read before it.
  void rethrow_kept_problem() const {
    if (problem_) std::rethrow_exception(problem_);
  }

 private:
  void read_one(std::size_t index, const json& value) {
    std::string pointer = child("/instances", index);
    reader_.check_keys(value, pointer, {"mesh", "material", "translate", "rotate", "scale", "matrix"}, "an instance");
    Instance instance;
    instance.mesh = name_id(string_at(value, pointer, "mesh", true));
    instance.material =
        Reader::find(value, "material") ? name_id(string_at(value, pointer, "material", false)) : no_name;
    if (const json* matrix = Reader::find(value, "matrix")) {
      for (std::string_view part : {"translate", "rotate", "scale"}) {
        if (Reader::find(value, part) != nullptr) {
          reader_.fail(child(pointer, part), fmt::format("{} and matrix exclude each other: place an instance with "
                                                         "translate/rotate/scale or with matrix, not both",
                                                         part));
        }
      }
      instance.world = parse_matrix(reader_, *matrix, child(pointer, "matrix"));
    } else {
      instance.world = parse_trs(reader_, value, pointer);
    }
    instance.source_path = std::move(pointer);
    read_.push_back(std::move(instance));
  }

  // The string at `key`; its pointer is made only for a message.
  const std::string& string_at(const json& value, const std::string& pointer, std::string_view key,
                               bool required) const {
    const json* found = Reader::find(value, key);
    if (found != nullptr && found->is_string()) return found->get_ref<const std::string&>();
    if (required) found = &reader_.required(value, pointer, key);
    return reader_.string_ref(*found, child(pointer, key));
  }

  std::size_t name_id(const std::string& name) {
    if (const auto found = ids_.find(name); found != ids_.end()) return found->second;
    ids_.emplace(name, names_.size());
    names_.push_back(name);
    return names_.size() - 1;
  }

  const Reader& reader_;
  int max_vertices_;
  std::vector<Instance> read_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::size_t> ids_;
  std::exception_ptr problem_;
  std::size_t count_ = 0;
};

class SceneParser {
 public:
  SceneParser(const std::string& display_name, const std::filesystem::path& base_dir, bool allow_external,
              std::optional<int> sphere_segments, const FileSource& files, int max_vertices)
      : reader_(display_name),
        base_dir_(base_dir),
        allow_external_(allow_external),
        sphere_segments_(sphere_segments),
        max_vertices_(max_vertices),
        files_(files) {}

  // `instances`: the "instances" section, read as it was parsed where `instances_streamed`.
  Scene parse(const json& doc, InstanceReader& instances, bool instances_streamed) {
    reader_.check_keys(
        doc, "",
        {"$schema", "glint", "image", "camera", "textures", "materials", "meshes", "lights", "instances", "render"},
        "a scene");
    parse_version(reader_.required(doc, "", "glint"));
    if (const json* schema = Reader::find(doc, "$schema")) reader_.string(*schema, "/$schema");

    scene_.file = reader_.file();
    if (const json* image = Reader::find(doc, "image")) parse_image(*image);
    parse_camera(reader_.required(doc, "", "camera"));
    if (const json* textures = Reader::find(doc, "textures")) parse_textures(*textures);
    if (const json* materials = Reader::find(doc, "materials")) parse_materials(*materials);
    if (const json* meshes = Reader::find(doc, "meshes")) parse_meshes(*meshes);
    if (const json* lights = Reader::find(doc, "lights")) parse_lights(*lights);
    if (const json* section = Reader::find(doc, "instances")) parse_instances(*section, instances, instances_streamed);
    if (const json* render = Reader::find(doc, "render")) {
      scene_.render_defaults = parse_render_block(*render, reader_.file(), "/render");
    }
    return std::move(scene_);
  }

 private:
  void parse_version(const json& value) {
    if (!value.is_number_integer() && !value.is_number_unsigned()) {
      reader_.fail("/glint", fmt::format("expected the format version {}, got {}", format_version, describe(value)));
    }
    if (value.get<long long>() != format_version) {
      reader_.fail("/glint", fmt::format("unsupported format version {} (this glint reads version {})",
                                         json_text(value), format_version));
    }
  }

  void parse_image(const json& image) {
    const std::string pointer = "/image";
    reader_.check_keys(image, pointer, {"width", "height", "background"}, "image");
    if (const json* width = Reader::find(image, "width")) {
      scene_.image.width = reader_.integer(*width, child(pointer, "width"), 1, max_image_size);
    }
    if (const json* height = Reader::find(image, "height")) {
      scene_.image.height = reader_.integer(*height, child(pointer, "height"), 1, max_image_size);
    }
    if (const json* background = Reader::find(image, "background")) {
      scene_.image.background = reader_.rgba(*background, child(pointer, "background"));
    }
  }

  void parse_camera(const json& value) {
    const std::string pointer = "/camera";
    reader_.check_keys(
        value, pointer,
        {"position", "yaw_deg", "pitch_deg", "look_at", "up", "projection", "fov_y_deg", "height", "near", "far"},
        "camera");
    Camera& camera = scene_.camera;
    camera.source_path = pointer;
    camera.position = reader_.vec3(reader_.required(value, pointer, "position"), child(pointer, "position"));

    const json* look_at = Reader::find(value, "look_at");
    for (std::string_view angle : {"yaw_deg", "pitch_deg"}) {
      const json* given = Reader::find(value, angle);
      if (given == nullptr) continue;
      if (look_at != nullptr) {
        reader_.fail(child(pointer, angle),
                     fmt::format("{} and look_at exclude each other: orient the camera with yaw_deg/pitch_deg or "
                                 "with look_at (+ up), not both",
                                 angle));
      }
      (angle == "yaw_deg" ? camera.yaw_deg : camera.pitch_deg) = reader_.number(*given, child(pointer, angle));
    }
    if (look_at != nullptr) camera.look_at = reader_.vec3(*look_at, child(pointer, "look_at"));
    if (const json* up = Reader::find(value, "up")) {
      if (look_at == nullptr) {
        reader_.fail(child(pointer, "up"), "up is used only with look_at (yaw_deg/pitch_deg fix the orientation)");
      }
      camera.up = reader_.vec3(*up, child(pointer, "up"));
    }

    if (const json* projection = Reader::find(value, "projection")) {
      camera.projection = reader_.choice<Projection>(
          *projection, child(pointer, "projection"),
          {{"perspective", Projection::perspective}, {"orthographic", Projection::orthographic}});
    }
    const json* fov = Reader::find(value, "fov_y_deg");
    const json* height = Reader::find(value, "height");
    if (camera.projection == Projection::orthographic) {
      if (fov != nullptr) {
        reader_.fail(child(pointer, "fov_y_deg"), "an orthographic camera has no fov_y_deg (it takes height)");
      }
      if (height != nullptr) camera.ortho_height = reader_.number(*height, child(pointer, "height"));
    } else {
      if (height != nullptr) {
        reader_.fail(child(pointer, "height"),
                     "height is for an orthographic camera (add \"projection\": \"orthographic\", or use fov_y_deg)");
      }
      if (fov != nullptr) camera.fov_y_deg = reader_.number(*fov, child(pointer, "fov_y_deg"));
    }
    if (const json* near_plane = Reader::find(value, "near")) {
      camera.near_plane = reader_.number(*near_plane, child(pointer, "near"));
    }
    if (const json* far_plane = Reader::find(value, "far")) {
      camera.far_plane = reader_.number(*far_plane, child(pointer, "far"));
    }
  }

  // glTF's sampler vocabulary in words (docs/scenes.md, "textures"): repeat, clamp or mirror per axis, and glTF's
  // minification and magnification filters; the default is glTF's too, trilinear and repeating.
  Sampler parse_sampler(const json& value, const std::string& pointer) {
    static constexpr std::array<std::string_view, 3> wraps{"repeat", "clamp", "mirror"};  // the order of Wrap
    static constexpr std::array<std::string_view, 6> min_filters{"nearest",
                                                                 "linear",
                                                                 "nearest_mipmap_nearest",
                                                                 "linear_mipmap_nearest",
                                                                 "nearest_mipmap_linear",
                                                                 "linear_mipmap_linear"};
    static constexpr std::array<std::string_view, 2> mag_filters{"nearest", "linear"};  // the order of Filter
    Sampler sampler;
    if (const json* wrap = Reader::find(value, "wrap_s"))
      sampler.wrap_s = static_cast<Wrap>(reader_.choice_index(*wrap, child(pointer, "wrap_s"), wraps));
    if (const json* wrap = Reader::find(value, "wrap_t"))
      sampler.wrap_t = static_cast<Wrap>(reader_.choice_index(*wrap, child(pointer, "wrap_t"), wraps));
    if (const json* mag = Reader::find(value, "mag_filter"))
      sampler.mag = static_cast<Filter>(reader_.choice_index(*mag, child(pointer, "mag_filter"), mag_filters));
    if (const json* min = Reader::find(value, "min_filter")) {
      const std::size_t chosen = reader_.choice_index(*min, child(pointer, "min_filter"), min_filters);
      sampler.mipmaps = chosen >= 2;
      sampler.min = chosen % 2 == 0 ? Filter::nearest : Filter::linear;  // nearest_*, linear_* alternate
      sampler.mip_filter = chosen >= 4 ? Filter::linear : Filter::nearest;
    }
    return sampler;
  }

  void parse_textures(const json& section) {
    reader_.object(section, "/textures");
    for (const auto& [name, value] : section.items()) {
      const std::string pointer = child("/textures", name);
      reader_.check_keys(value, pointer, {"file", "wrap_s", "wrap_t", "min_filter", "mag_filter"}, "a texture");
      Texture texture;
      texture.name = name;
      texture.source_path = pointer;
      texture.sampler = parse_sampler(value, pointer);
      const std::string file_pointer = child(pointer, "file");
      const std::string file = reader_.string(reader_.required(value, pointer, "file"), file_pointer);
      if (file == builtin_crate_texture) {
        texture.builtin_crate = true;
      } else if (file.starts_with("builtin:")) {
        reader_.fail(file_pointer, fmt::format("unknown built-in texture \"{}\" (the only one is \"{}\")", file,
                                               builtin_crate_texture));
      } else if (file.empty()) {
        reader_.fail(file_pointer, "must name an image file (relative to the scene's folder) or builtin:crate");
      } else {
        texture.file = scene_file(file, file_pointer);
        texture.encoded = kept_bytes(texture.file, file_pointer);
      }
      texture_names_.add(name, scene_.textures.size());
      scene_.textures.push_back(std::move(texture));
    }
  }

  void parse_materials(const json& section) {
    reader_.object(section, "/materials");
    for (const auto& [name, value] : section.items()) {
      const std::string pointer = child("/materials", name);
      reader_.check_keys(value, pointer, {"texture", "color", "shininess", "specular_color", "emissive"}, "a material");
      Material material;
      material.name = name;
      material.source_path = pointer;
      if (const json* texture = Reader::find(value, "texture")) {
        const std::string texture_pointer = child(pointer, "texture");
        material.texture = texture_names_.resolve(reader_, reader_.string(*texture, texture_pointer), texture_pointer,
                                                  "texture", "textures");
      }
      if (const json* color = Reader::find(value, "color"))
        material.color = reader_.vec3(*color, child(pointer, "color"));
      if (const json* shininess = Reader::find(value, "shininess")) {
        material.shininess = reader_.number(*shininess, child(pointer, "shininess"));
      }
      if (const json* specular = Reader::find(value, "specular_color")) {
        material.specular_color = reader_.vec3(*specular, child(pointer, "specular_color"));
      }
      if (const json* emissive = Reader::find(value, "emissive")) {
        material.emissive = reader_.vec3(*emissive, child(pointer, "emissive"));
      }
      material_names_.add(name, scene_.materials.size());
      scene_.materials.push_back(std::move(material));
    }
  }

  void parse_meshes(const json& section) {
    reader_.object(section, "/meshes");
    for (const auto& [name, value] : section.items()) {
      const std::string pointer = child("/meshes", name);
      reader_.object(value, pointer);
      if (const json* gltf = Reader::find(value, "gltf")) {
        reader_.check_keys(value, pointer, {"gltf"}, "a glTF mesh");
        const std::string file = reader_.string(*gltf, child(pointer, "gltf"));
        if (file.empty()) reader_.fail(child(pointer, "gltf"), "must name a .gltf or .glb file");
        // The model's meshes, materials and textures join the scene; its own URIs stay confined to its folder.
        gltf_meshes_[name] =
            append_gltf_model(scene_, scene_file(file, child(pointer, "gltf")), allow_external_, files_, max_vertices_);
        continue;
      }
      reader_.check_keys(value, pointer, {"builtin", "segments"}, "a mesh");
      enum class Builtin { cube, plane, sphere };
      const Builtin builtin =
          reader_.choice<Builtin>(reader_.required(value, pointer, "builtin"), child(pointer, "builtin"),
                                  {{"cube", Builtin::cube}, {"plane", Builtin::plane}, {"sphere", Builtin::sphere}});
      const json* segments = Reader::find(value, "segments");
      if (segments != nullptr && builtin != Builtin::sphere) {
        reader_.fail(child(pointer, "segments"), "segments applies only to the built-in sphere");
      }
      static_assert(min_sphere_segments == 3 && max_sphere_segments == 4096,
                    "--segments checks this range (base/render_options.cpp, sphere_segment_count)");
      Mesh mesh;
      switch (builtin) {
        case Builtin::cube:
          mesh = make_cube();
          break;
        case Builtin::plane:
          mesh = make_plane();
          break;
        case Builtin::sphere:
          mesh = make_sphere(sphere_segments_.value_or(
              segments == nullptr
                  ? default_sphere_segments
                  : reader_.integer(*segments, child(pointer, "segments"), min_sphere_segments, max_sphere_segments)));
          break;
      }
      mesh.name = name;
      mesh.source_path = pointer;
      mesh_names_.add(name, scene_.meshes.size());
      scene_.meshes.push_back(std::move(mesh));
    }
  }

  void parse_lights(const json& section) {
    reader_.array(section, "/lights", 0, std::numeric_limits<std::size_t>::max(), "lights");
    for (std::size_t i = 0; i < section.size(); ++i) {
      const std::string pointer = child("/lights", i);
      const json& value = reader_.object(section[i], pointer);
      Light light;
      light.source_path = pointer;
      light.type = reader_.choice<LightType>(
          reader_.required(value, pointer, "type"), child(pointer, "type"),
          {{"point", LightType::point}, {"directional", LightType::directional}, {"spot", LightType::spot}});
      // Keys of the other light types are named as such, so "attenuation" on a directional light is not
      // reported as a typo.
      switch (light.type) {
        case LightType::point:
          reader_.check_keys(value, pointer, {"type", "position", "intensities", "attenuation", "ambient_coefficient"},
                             "a point light", {"direction", "cone_direction", "cone_angle_deg"});
          break;
        case LightType::directional:
          reader_.check_keys(value, pointer, {"type", "direction", "intensities", "ambient_coefficient"},
                             "a directional light", {"position", "attenuation", "cone_direction", "cone_angle_deg"});
          break;
        case LightType::spot:
          reader_.check_keys(value, pointer,
                             {"type", "position", "cone_direction", "cone_angle_deg", "inner_cone_angle_deg",
                              "intensities", "attenuation", "ambient_coefficient"},
                             "a spot light", {"direction"});
          break;
      }
      if (light.type != LightType::directional) {
        light.position = reader_.vec3(reader_.required(value, pointer, "position"), child(pointer, "position"));
        if (const json* attenuation = Reader::find(value, "attenuation")) {
          light.attenuation = reader_.number(*attenuation, child(pointer, "attenuation"));
        }
      }
      if (light.type == LightType::directional) {
        light.direction = reader_.vec3(reader_.required(value, pointer, "direction"), child(pointer, "direction"));
      }
      if (light.type == LightType::spot) {
        light.direction =
            reader_.vec3(reader_.required(value, pointer, "cone_direction"), child(pointer, "cone_direction"));
        light.cone_angle_deg =
            reader_.number(reader_.required(value, pointer, "cone_angle_deg"), child(pointer, "cone_angle_deg"));
        if (const json* inner = Reader::find(value, "inner_cone_angle_deg")) {
          light.inner_cone_angle_deg = reader_.number(*inner, child(pointer, "inner_cone_angle_deg"));
        }
      }
      if (const json* intensities = Reader::find(value, "intensities")) {
        light.intensities = reader_.vec3(*intensities, child(pointer, "intensities"));
      }
      if (const json* ambient = Reader::find(value, "ambient_coefficient")) {
        light.ambient_coefficient = reader_.number(*ambient, child(pointer, "ambient_coefficient"));
      }
      scene_.lights.push_back(std::move(light));
    }
  }

  // `streamed`: the elements were read as they were parsed (the section in `doc` is left empty), else they are read
  // here.
  void parse_instances(const json& section, InstanceReader& instances, bool streamed) {
    reader_.array(section, "/instances", 0, std::numeric_limits<std::size_t>::max(), "instances");
    const std::size_t count = streamed ? instances.count() : section.size();
    if (count > static_cast<std::size_t>(max_vertices_)) {
      reader_.fail("/instances",
                   fmt::format("{} instances, more than the budget of {} (--max-vertices)", count, max_vertices_),
                   "pass --max-vertices N to allow more, if the file is trusted and the machine has the memory");
    }
    if (!streamed) {
      // As the sink reads them: the first problem kept, reported after the names of the instances before it.
      for (std::size_t i = 0; i < section.size(); ++i) instances.read(i, section[i]);
    }
    std::vector<Instance>& read = instances.instances();
    if (gltf_meshes_.empty()) {
      // Every instance is one: resolved where it lies, the vector then moved, never copied.
      for (Instance& instance : read) resolve_names(instances, instance);
      instances.rethrow_kept_problem();
      scene_.instances = std::move(read);
      return;
    }
    scene_.instances.reserve(read.size());
    for (Instance& instance : read) {
      // A glTF mesh is one instance per part, each with its own materials unless the instance names one, which
      // then replaces them all.
      const auto gltf = gltf_meshes_.find(instances.name(instance.mesh));
      if (gltf == gltf_meshes_.end()) {
        resolve_names(instances, instance);
        scene_.instances.push_back(std::move(instance));
        continue;
      }
      const std::optional<std::size_t> material =
          instance.material == InstanceReader::no_name
              ? std::nullopt
              : std::optional(resolve_name(material_names_, instances.name(instance.material), instance, "material",
                                           "materials"));
      for (const GltfPart& part : gltf->second) {
        Instance placed = instance;
        placed.mesh = part.mesh;
        placed.material = material.value_or(part.material);
        placed.world = instance.world * part.world;
        scene_.instances.push_back(std::move(placed));
      }
    }
    instances.rethrow_kept_problem();
  }

  // The instance's mesh and material names (InstanceReader's ids) replaced by their indices in the scene.
  void resolve_names(const InstanceReader& instances, Instance& instance) const {
    if (instance.material == InstanceReader::no_name)
      reader_.fail(instance.source_path, "missing required key \"material\"");
    // The material first, as reading the whole document did.
    instance.material =
        resolve_name(material_names_, instances.name(instance.material), instance, "material", "materials");
    instance.mesh = resolve_name(mesh_names_, instances.name(instance.mesh), instance, "mesh", "meshes");
  }

  std::size_t resolve_name(const NameIndex& index, const std::string& name, const Instance& instance,
                           std::string_view kind, std::string_view section) const {
    if (const std::optional<std::size_t> found = index.find(name)) return *found;
    return index.resolve(reader_, name, child(instance.source_path, kind), kind, section);
  }

  // A file the scene names: a path relative to the scene's folder, and confined to it unless --allow-external,
  // as glTF URIs are (docs/robustness.md, "Bad and hostile files"). Not a URI: no percent-decoding, and a file: URL
  // only with
  // --allow-external.
  std::filesystem::path scene_file(const std::string& name, const std::string& pointer) const {
    const FileConfinement confinement{base_dir_, "the scene's folder", allow_external_,
                                      "pass --allow-external to let a scene read files outside its folder", &files_};
    const std::string quoted = quoted_for_message(name);
    refuse_nul(name, reader_.file(), pointer);  // before the file: URL branch, which does not confine
    if (name.starts_with("file:")) {
      if (!allow_external_) {
        throw InputError(reader_.file(), pointer, quoted + " is a file: URL; a scene names files by path",
                         confinement.hint);
      }
      const std::optional<std::filesystem::path> local = file_url_path(name);
      if (!local) reader_.fail(pointer, quoted + " is not a file:// URL of this machine (file:///PATH)");
      return *local;
    }
    return confine_path(name, confinement, reader_.file(), pointer, quoted);
  }

  // A texture's bytes, read here, once, beneath the scene's folder: the renderer decodes these, never the file by
  // its name again. A file that cannot be read gets the validator's words (scene_validate.cpp).
  std::vector<unsigned char> kept_bytes(const std::filesystem::path& file, const std::string& pointer) const {
    std::vector<unsigned char> bytes;
    try {
      bytes = files_.read(file, file.string());
    } catch (const InputError& error) {
      reader_.fail(pointer,
                   fmt::format("cannot open {}: {}", shortened_for_message(file.string()), read_failure_reason(error)));
    }
    if (bytes.empty())
      reader_.fail(pointer, fmt::format("{} is empty (0 bytes)", shortened_for_message(file.string())));
    return bytes;
  }

  Reader reader_;
  std::filesystem::path base_dir_;
  bool allow_external_ = false;
  std::optional<int> sphere_segments_;       // --segments
  int max_vertices_ = default_max_vertices;  // --max-vertices
  const FileSource& files_;
  Scene scene_;
  NameIndex texture_names_, material_names_, mesh_names_;
  std::map<std::string, std::vector<GltfPart>> gltf_meshes_;  // JSON mesh name -> the glTF file's parts
};

}  // namespace

Scene load_json_scene_text(std::string_view text, const std::string& display_name,
                           const std::filesystem::path& base_dir, const std::vector<std::string>& set_overrides,
                           bool allow_external, std::optional<int> sphere_segments, const FileSource& files,
                           int max_vertices) {
  // The instances are read as they are parsed (InstanceReader), unless a --set assignment writes into them.
  const bool sets_instances = std::any_of(set_overrides.begin(), set_overrides.end(), [](const std::string& set) {
    constexpr std::string_view key = "instances";
    return set.starts_with(key) &&
           (set.size() == key.size() || std::string_view(".[=").find(set[key.size()]) != std::string_view::npos);
  });
  const Reader instance_reader(display_name);
  InstanceReader instances(instance_reader, max_vertices);
  StrictJsonOptions options;
  options.max_token_bytes = max_json_token_bytes;
  options.tokens_are = "a JSON scene's strings and numbers are names, paths and values, of";
  if (!sets_instances) {
    options.streamed_key = "instances";
    options.sink = [&instances](std::size_t index, json& element) { instances.read(index, element); };
  }
  json doc = parse_json_strictly(text, display_name, options);
  std::vector<std::pair<std::string, const std::string*>> overridden;  // pointer written, assignment
  for (const std::string& assignment : set_overrides) {
    if (!doc.is_object()) break;  // the parse below reports it
    overridden.emplace_back(apply_set_override(doc, assignment, display_name), &assignment);
  }
  try {
    // Every file the scene names is opened once, beneath its folder (docs/robustness.md, "Bad and hostile files").
    const ConfinedFiles beneath(files, base_dir, allow_external);
    Scene scene = SceneParser(display_name, base_dir, allow_external, sphere_segments, beneath, max_vertices)
                      .parse(doc, instances, !sets_instances);
    validate_scene(scene);
    return scene;
  } catch (const InputError& error) {
    // The file does not contain what --set wrote: say where the offending value came from.
    for (auto it = overridden.rbegin(); it != overridden.rend(); ++it) {
      const std::string& written = it->first;
      const std::string& path = error.path();
      const bool inside =
          path == written || (path.size() > written.size() && path.starts_with(written) && path[written.size()] == '/');
      if (inside && error.hint().empty()) {
        throw InputError(error.file(), error.path(), error.message(), "the value comes from --set " + *it->second);
      }
    }
    throw;
  }
}

Scene load_json_scene(const std::filesystem::path& file, const std::vector<std::string>& set_overrides,
                      bool allow_external, std::optional<int> sphere_segments, const FileSource& files,
                      int max_vertices) {
  const std::vector<unsigned char> bytes = files.read(file, file.string());
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return load_json_scene_text(text, file.string(), file.parent_path(), set_overrides, allow_external, sphere_segments,
                              files, max_vertices);
}

Scene builtin_crates_scene(const std::vector<std::string>& set_overrides, int max_vertices) {
  return load_json_scene_text(embedded::crates_json, std::string(builtin_crates_name), {}, set_overrides, false, {},
                              disk_files(), max_vertices);
}

}  // namespace glint
