#include "renderer/scene_loader.h"

#include <algorithm>
#include <cctype>

#include "renderer/errors.h"
#include "renderer/json_scene.h"
#include "renderer/scene_validate.h"

namespace glint {

Scene load_scene(const std::optional<std::filesystem::path>& file, const LoadOptions& options) {
  const std::vector<std::string>& set_overrides = options.set_overrides;
  Scene scene;
  if (!file) {
    scene = builtin_crates_scene(set_overrides);
  } else {
    std::string extension = file->extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension == ".json") {
      scene = load_json_scene(*file, set_overrides);
    } else if (extension == ".gltf" || extension == ".glb") {
      throw InputError(file->string(), "", "glTF scenes are not supported yet",
                       "place the model in a JSON scene once glTF support lands, or convert it");
    } else {
      throw InputError(file->string(), "", "unknown scene format '" + extension + "' (expected .json, .gltf or .glb)");
    }
  }
  validate_scene(scene);
  return scene;
}

}  // namespace glint
