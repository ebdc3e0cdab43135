#pragma once
// What the JSON scene loader's tests share (json_scene_test.cpp, json_scene_set_test.cpp): the shipped scenes, loading
// a document, and the errors expected of one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/loaders/json_scene.h"

namespace glint::json_scene_test {

using nlohmann::json;

inline const std::filesystem::path scenes_dir = std::filesystem::path(GLINT_SOURCE_DIR) / "scenes";

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline json crates_document() {
  return json::parse(read_file(scenes_dir / "crates.json"));
}

inline Scene load_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_json_scene_text(text, "test.json", "/scenes/here", overrides);
}
inline Scene load_doc(const json& doc, const std::vector<std::string>& overrides = {}) {
  return load_text(doc.dump(), overrides);
}

// The smallest scene the format accepts.
inline json minimal_document() {
  return json::parse(R"({"glint": 1, "camera": {"position": [0, 0, 5]}})");
}

inline void expect_input_error(const std::function<void()>& load, const std::string& pointer,
                               const std::string& words) {
  try {
    load();
    ADD_FAILURE() << "accepted; expected an error at \"" << pointer << "\"";
  } catch (const InputError& error) {
    EXPECT_EQ(error.code(), ExitCode::invalid_input);
    EXPECT_EQ(error.file(), "test.json");
    EXPECT_EQ(error.path(), pointer) << error.what();
    EXPECT_NE(error.message().find(words), std::string::npos) << error.what();
  }
}

// Loads the tutorial scene after `mutate` changed it and expects an error at `pointer`.
inline void expect_crates_rejected(const std::function<void(json&)>& mutate, const std::string& pointer,
                                   const std::string& words) {
  json doc = crates_document();
  mutate(doc);
  expect_input_error([&] { load_doc(doc); }, pointer, words);
}

inline void expect_usage_error(const std::function<void()>& run, const std::string& words) {
  try {
    run();
    ADD_FAILURE() << "accepted; expected a usage error mentioning " << words;
  } catch (const UsageError& error) {
    EXPECT_EQ(error.code(), ExitCode::usage);
    EXPECT_NE(error.message().find(words), std::string::npos) << error.what();
  }
}

// A glTF file of two nodes (a parent translated by +2 x, and its child translated by +1 y) sharing one
// triangle mesh with material "red", written as a data: URI into `folder`.
inline std::string two_node_gltf() {
  // Three float VEC3 positions (0,0,0), (1,0,0), (0,1,0): 36 bytes, base64 below.
  const json model = json::parse(R"({
    "asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}],
    "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
    "nodes": [{"mesh": 0, "translation": [2, 0, 0], "children": [1]}, {"mesh": 0, "translation": [0, 1, 0]}],
    "scenes": [{"nodes": [0]}]
  })");
  return model.dump();
}

inline std::filesystem::path write_two_node_gltf(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  std::filesystem::path file = folder / "two.gltf";
  std::ofstream(file) << two_node_gltf();
  return file;
}

}  // namespace glint::json_scene_test
