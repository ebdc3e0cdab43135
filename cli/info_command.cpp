// `glint info SCENE`: what the scene contains and what rendering it requires (shader variants, textures),
// without creating a GL context.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "renderer/base/strict_json.h"
#include "renderer/loaders/scene_loader.h"
#include "renderer/render/shader_key.h"

namespace glint::cli {
namespace {

struct InfoArguments {
  std::string scene;
  std::unique_ptr<RenderOptionBindings> options;
  bool json = false;
};

std::string_view light_type_name(LightType type) {
  switch (type) {
    case LightType::point:
      return "point";
    case LightType::directional:
      return "directional";
    case LightType::spot:
      return "spot";
  }
  return "?";
}

// glTF images need no name: an unnamed one is called by its file name, else by its path and MIME type.
std::string texture_name(const Texture& texture) {
  if (!texture.name.empty()) return texture.name;
  if (!texture.file.empty()) return texture.file.filename().string();
  return texture.mime_type.empty() ? texture.source_path
                                   : fmt::format("{} ({})", texture.source_path, texture.mime_type);
}

nlohmann::json item_json(const FileItem& item, std::string_view used_key) {
  nlohmann::json entry = {{"index", item.index}, {"name", item.name}};
  if (!item.type.empty()) entry["type"] = item.type;
  entry["nodes"] = item.nodes;
  entry[used_key] = item.used;
  return entry;
}

// "0 \"front\"", or "0" for an unnamed item.
std::string item_label(const FileItem& item) {
  return item.name.empty() ? std::to_string(item.index) : fmt::format("{} \"{}\"", item.index, item.name);
}

std::string node_list(const std::vector<std::string>& nodes, std::string_view none) {
  if (nodes.empty()) return std::string(none);
  return fmt::format("node{} {}", nodes.size() == 1 ? "" : "s", fmt::join(nodes, ", "));
}

// The glTF file's every scene, camera, animation and light (docs/cli.md, "glint info"), as text lines.
void print_file_contents(const FileContents& contents, const std::optional<double>& time) {
  for (const FileItem& scene : contents.scenes) {
    std::printf("scene      %s: %s%s\n", item_label(scene).c_str(), node_list(scene.nodes, "no nodes").c_str(),
                scene.used ? " (rendered)" : "");
  }
  for (const FileItem& camera : contents.cameras) {
    std::printf("camera     %s %s, %s%s\n", item_label(camera).c_str(), camera.type.c_str(),
                node_list(camera.nodes, "placed by no node of the rendered scene").c_str(),
                camera.used ? " (rendered from)" : "");
  }
  for (const FileItem& animation : contents.animations) {
    const std::string applied = !animation.used
                                    ? (time ? " (not applied: --animation chose another)" : " (not applied: no --time)")
                                    : fmt::format(" (applied at --time {:g})", *time);
    std::printf("animation  %s: %g s, %zu channel%s%s\n", item_label(animation).c_str(), animation.duration,
                animation.channels, animation.channels == 1 ? "" : "s", applied.c_str());
  }
  for (const FileItem& light : contents.lights) {
    std::printf("light      %s %s, %s%s\n", item_label(light).c_str(), light.type.c_str(),
                node_list(light.nodes, "placed by no node of the rendered scene").c_str(),
                light.used ? " (placed)" : "");
  }
}

int run_info(const InfoArguments& arguments) {
  const RenderOptions options = arguments.options->layer();
  const Scene scene = load_scene(scene_path(arguments.scene), options);
  std::set<std::size_t> used_meshes, used_materials;
  for (const Instance& instance : scene.instances) {
    used_meshes.insert(instance.mesh);
    used_materials.insert(instance.material);
  }
  // The renderer's own rule: what a rendered draw samples (base colour and emissive textures alike) is decoded.
  const std::vector<std::size_t> sampled = sampled_textures(scene, scene.camera.projection);
  const std::set<std::size_t> used_textures(sampled.begin(), sampled.end());
  nlohmann::json report;
  report["scene"] = scene.file;
  report["image"] = {{"width", scene.image.width}, {"height", scene.image.height}};
  report["camera"] = {
      {"projection", scene.camera.projection == Projection::perspective ? "perspective" : "orthographic"},
      {"position", {scene.camera.position.x, scene.camera.position.y, scene.camera.position.z}},
      {"source", scene.camera.source_path}};
  const FileContents& contents = scene.contents;
  report["file"] = nlohmann::json::object();
  for (const auto& [key, items, used] :
       {std::tuple{"scenes", &contents.scenes, "rendered"}, std::tuple{"cameras", &contents.cameras, "rendered_from"},
        std::tuple{"animations", &contents.animations, "applied"}, std::tuple{"lights", &contents.lights, "placed"}}) {
    nlohmann::json list = nlohmann::json::array();
    for (const FileItem& item : *items) {
      nlohmann::json entry = item_json(item, used);
      if (items == &contents.animations) {
        entry.erase("nodes");
        entry["duration"] = item.duration;
        entry["channels"] = item.channels;
      }
      list.push_back(std::move(entry));
    }
    report["file"][key] = std::move(list);
  }
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& mesh = scene.meshes[i];
    const std::size_t elements = mesh.indices.empty() ? mesh.vertices.size() : mesh.indices.size();
    report["meshes"].push_back({{"index", i},
                                {"name", mesh.name},
                                {"vertices", mesh.vertices.size()},
                                {"triangles", mesh.mode == PrimitiveMode::triangles ? elements / 3 : 0},
                                {"used", used_meshes.count(i) > 0}});
  }
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    report["materials"].push_back(
        {{"index", i}, {"name", scene.materials[i].name}, {"used", used_materials.count(i) > 0}});
  }
  for (std::size_t i = 0; i < scene.textures.size(); ++i) {
    const Texture& texture = scene.textures[i];
    report["textures"].push_back({{"name", texture_name(texture)},
                                  {"file", texture.builtin_crate  ? "builtin:crate"
                                           : texture.file.empty() ? "embedded"
                                                                  : texture.file.string()},
                                  {"decoded", used_textures.count(i) > 0}});
  }
  for (const Light& light : scene.lights) report["lights"].push_back(light_type_name(light.type));
  report["instances"] = scene.instances.size();
  report["loaded"] = scene.load_report;
  report["warnings"] = scene.warnings;
  for (const ShaderKey& key : required_shader_keys(scene, scene.camera.projection)) {
    report["variants"].push_back(key.describe());
  }
  if (arguments.json) {
    std::printf("%s\n", json_text(report, 2).c_str());
    return 0;
  }
  std::printf("file       %s\n", scene.file.c_str());
  std::printf("image      %dx%d\n", scene.image.width, scene.image.height);
  std::printf("view       %s camera at (%g, %g, %g), %s\n", report["camera"]["projection"].get<std::string>().c_str(),
              scene.camera.position.x, scene.camera.position.y, scene.camera.position.z,
              scene.camera.source_path == "/cameras" ? "framed automatically" : scene.camera.source_path.c_str());
  print_file_contents(contents, options.time);
  // An unnamed mesh or material is called by its index, as glTF tools do ("mesh 0").
  const auto called = [](const nlohmann::json& entry, std::string_view kind) {
    const std::string name = entry["name"].get<std::string>();
    return name.empty() ? fmt::format("{} {}", kind, entry["index"].get<std::size_t>()) : name;
  };
  for (const auto& mesh : report["meshes"]) {
    const std::size_t triangles = mesh["triangles"].get<std::size_t>();
    std::printf("mesh       %s: %zu vertices, %zu triangle%s%s\n", called(mesh, "mesh").c_str(),
                mesh["vertices"].get<std::size_t>(), triangles, triangles == 1 ? "" : "s",
                mesh["used"].get<bool>() ? "" : " (unused: not uploaded)");
  }
  for (const auto& material : report["materials"]) {
    std::printf("material   %s%s\n", called(material, "material").c_str(),
                material["used"].get<bool>() ? "" : " (unused)");
  }
  for (const auto& texture : report["textures"]) {
    std::printf("texture    %s: %s%s\n", texture["name"].get<std::string>().c_str(),
                texture["file"].get<std::string>().c_str(),
                texture["decoded"].get<bool>() ? "" : " (unused: not decoded)");
  }
  if (contents.lights.empty()) {  // a JSON scene, or a glTF file without lights: the lights that shade the render
    for (const Light& light : scene.lights) {
      std::printf("light      %s%s\n", std::string(light_type_name(light.type)).c_str(),
                  light.headlight ? " (headlight: the file has no lights)" : "");
    }
  }
  std::printf("instances  %zu\n", scene.instances.size());
  for (const std::string& line : scene.load_report) std::printf("loaded     %s\n", line.c_str());
  for (const std::string& line : scene.warnings) std::printf("warning    %s\n", line.c_str());
  for (const auto& variant : report["variants"]) std::printf("variant    %s\n", variant.get<std::string>().c_str());
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<InfoArguments>();
  CLI::App* command = app.add_subcommand("info", "print what the scene contains and what it requires");
  add_scene_argument(*command, arguments->scene);
  arguments->options = std::make_unique<RenderOptionBindings>(*command, RenderOptionBindings::Rows::before_load);
  command->add_flag("--json", arguments->json, "print the result as JSON");
  command->callback([arguments, &run] { run = [arguments] { return run_info(*arguments); }; });
}

}  // namespace glint::cli
