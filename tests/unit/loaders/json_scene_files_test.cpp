// The files a JSON scene names: kept inside its folder unless --allow-external (every way out refused, a name that
// flips to a link never read through), and read from an in-memory folder where one is given (docs/robustness.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"
#include "renderer/loaders/json_scene.h"
#include "tests/unit/loaders/json_scene_test_support.h"

namespace glint {
namespace {

using namespace json_scene_test;

// The files a JSON scene names stay inside its folder unless --allow-external, as glTF URIs do
// (tests/unit/loaders/gltf_container_test.cpp, UriPolicyTest): every way out is refused at the file's pointer.
class JsonSceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() / ("glint-json-files-" + std::to_string(::getpid()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_ / "scene" / "images");
    std::ofstream(root_ / "secret.png") << "outside";
    std::ofstream(root_ / "scene" / "images" / "wood.png") << "inside";
    std::filesystem::create_symlink(root_ / "secret.png", root_ / "scene" / "link.png");
    write_two_node_gltf(root_);  // root_/two.gltf, outside the scene's folder
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  std::filesystem::path scene() const { return root_ / "scene"; }
  Scene load(const json& doc, bool allow_external = false) const {
    return load_json_scene_text(doc.dump(), "test.json", scene(), {}, allow_external);
  }
  static json with_texture(const std::string& file) {
    json doc = minimal_document();
    doc["textures"]["t"] = {{"file", file}};
    return doc;
  }
  std::vector<std::string> ways_out() const {
    return {"../secret.png", "images/../../secret.png", (root_ / "secret.png").string(),
            "file://" + (root_ / "secret.png").string(), "link.png"};
  }
  std::filesystem::path root_;
};

TEST_F(JsonSceneFiles, EveryWayOutOfTheFolderIsRefusedUnlessAllowed) {
  for (const std::string& file : ways_out()) {
    try {
      load(with_texture(file));
      ADD_FAILURE() << file << ": accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.code(), ExitCode::invalid_input);
      EXPECT_EQ(error.path(), "/textures/t/file") << error.what();
      EXPECT_NE(error.message().find("'" + file + "'"), std::string::npos) << error.what();
      EXPECT_NE(error.hint().find("--allow-external"), std::string::npos) << error.what();
    }
    const Scene scene = load(with_texture(file), true);
    EXPECT_EQ(std::filesystem::weakly_canonical(scene.textures[0].file),
              std::filesystem::weakly_canonical(root_ / "secret.png"))
        << file;
  }
}

// Issue 28's link race: a texture name that flips between a file inside the folder and a link to one outside while
// scenes load. The loader opens it once, beneath the scene's folder, and keeps the bytes it read: a load either
// refuses the link or holds the inside file's bytes, never the outside one's (checked by path and then read by name
// later, the outside file was read about once in fifteen). Bounded: 300 loads, well under a second.
TEST_F(JsonSceneFiles, ATextureNameFlippingToALinkOutsideIsNeverReadThroughIt) {
  const std::filesystem::path name = scene() / "images" / "flip.png";
  std::ofstream(name) << "inside";
  std::atomic<bool> done{false};
  std::thread flipper([&] {
    const std::filesystem::path as_file = scene() / "images/.file", as_link = scene() / "images/.link";
    while (!done) {
      std::ofstream(as_file) << "inside";
      std::error_code ignored;
      std::filesystem::rename(as_file, name, ignored);
      std::filesystem::create_symlink("../../secret.png", as_link, ignored);
      std::filesystem::rename(as_link, name, ignored);
    }
  });
  const std::vector<unsigned char> inside = {'i', 'n', 's', 'i', 'd', 'e'};
  int loaded = 0, refused = 0;
  for (int i = 0; i < 300; ++i) {
    try {
      const Scene scene = load(with_texture("images/flip.png"));
      ASSERT_EQ(scene.textures.at(0).encoded, inside) << "run " << i;
      ++loaded;
    } catch (const InputError& error) {
      EXPECT_EQ(error.path(), "/textures/t/file") << error.what();
      ++refused;
    }
  }
  done = true;
  flipper.join();
  EXPECT_EQ(loaded + refused, 300);
}

TEST_F(JsonSceneFiles, AGltfMeshOutsideTheFolderIsRefusedUnlessAllowed) {
  json doc = crates_document();
  doc["meshes"]["model"] = {{"gltf", "../two.gltf"}};
  doc["instances"] = json::array({{{"mesh", "model"}}});
  expect_input_error([&] { load(doc); }, "/meshes/model/gltf", "lies outside the scene's folder");
  EXPECT_EQ(load(doc, true).instances.size(), 2u);
}

TEST_F(JsonSceneFiles, PathsInsideTheFolderAreReadAndNamesAreNotPercentDecoded) {
  EXPECT_EQ(load(with_texture("images/wood.png")).textures[0].file, scene() / "images" / "wood.png");
  const std::string absolute_inside = (scene() / "images" / "wood.png").string();
  EXPECT_EQ(load(with_texture(absolute_inside)).textures[0].file, scene() / "images" / "wood.png");
  // A path, not a URI: "%2E%2E" is a folder of that name inside the scene's folder, which does not exist.
  expect_input_error([&] { load(with_texture("%2E%2E/secret.png")); }, "/textures/t/file", "No such file or directory");
  expect_input_error([&] { load(with_texture("file:secret.png"), true); }, "/textures/t/file", "not a file:// URL");
  const std::string secret = (root_ / "secret.png").string();
  EXPECT_EQ(load(with_texture("file://localhost" + secret), true).textures[0].file, root_ / "secret.png");
  expect_input_error([&] { load(with_texture("file://server" + secret), true); }, "/textures/t/file",
                     "not a file:// URL of this machine");
}

// Read from an in-memory folder (renderer/base/file_source.h), a scene finds its files there and nowhere else, with
// the same confinement and the same errors as on disk; the texture's bytes are kept, since the renderer reads files
// from disk.
TEST(JsonSceneInMemory, TheSceneItsTexturesAndItsGltfMeshesComeFromTheFolder) {
  const auto text = [](const std::string& value) { return std::vector<unsigned char>(value.begin(), value.end()); };
  const std::filesystem::path root = "/glint-json-folder-that-is-not-on-disk";
  ASSERT_FALSE(std::filesystem::exists(root));
  InMemoryFolder memory(root);
  json doc = crates_document();
  doc["textures"]["wood"] = {{"file", "images/wood.png"}};
  doc["meshes"]["model"] = {{"gltf", "two.gltf"}};
  doc["instances"] = json::array({{{"mesh", "model"}}});
  memory.add("scene/test.json", text(doc.dump()));
  memory.add("scene/images/wood.png", text("kept, not decoded at load"));
  memory.add("scene/two.gltf", text(two_node_gltf()));
  memory.add("secret.png", text("outside"));
  const std::filesystem::path file = root / "scene/test.json";
  const Scene scene = load_json_scene(file, {}, false, {}, memory);
  EXPECT_EQ(scene.file, file.string());
  EXPECT_EQ(scene.instances.size(), 2u);  // the glTF file's two nodes
  const auto wood = std::find_if(scene.textures.begin(), scene.textures.end(),
                                 [](const Texture& texture) { return texture.name == "wood"; });
  ASSERT_NE(wood, scene.textures.end());
  EXPECT_EQ(wood->file, root / "scene/images/wood.png");
  EXPECT_EQ(wood->encoded, text("kept, not decoded at load"));

  const auto load_changed = [&](const std::string& texture_file) {
    json changed = doc;
    changed["textures"]["wood"]["file"] = texture_file;
    memory.add("scene/test.json", text(changed.dump()));
    load_json_scene(file, {}, false, {}, memory);
  };
  const auto error_of = [&](const std::function<void()>& load) {
    try {
      load();
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), file.string());
      return error.path() + ": " + error.message();
    }
    return std::string("loaded");
  };
  EXPECT_EQ(error_of([&] { load_changed("images/absent.png"); }), "/textures/wood/file: cannot open " +
                                                                      (root / "scene/images/absent.png").string() +
                                                                      ": No such file or directory");
  EXPECT_EQ(error_of([&] { load_changed("../secret.png"); }),
            "/textures/wood/file: '../secret.png' lies outside the scene's folder (" + (root / "scene").string() + ")");
  try {
    load_json_scene(root / "scene/absent.json", {}, false, {}, memory);
    ADD_FAILURE() << "loaded a file the folder does not hold";
  } catch (const InputError& error) {
    EXPECT_EQ(error.message(), "cannot read: No such file or directory");
  }
}

}  // namespace
}  // namespace glint
