// scenes/schema.json against the shipped scenes and against the loader. The test carries a small JSON Schema
// (draft 2020-12) validator of its own, for exactly the keywords schema.json uses; a keyword it does not know
// fails the test, so the schema cannot drift into constructs nothing checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "renderer/base/errors.h"
#include "renderer/loaders/json_scene.h"

namespace glint {
namespace {

using nlohmann::json;

const std::filesystem::path scenes_dir = std::filesystem::path(GLINT_SOURCE_DIR) / "scenes";

json read_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return json::parse(text.str());
}

class SchemaValidator {
 public:
  explicit SchemaValidator(json root) : root_(std::move(root)) {}

  // The problems found, each "pointer: reason"; empty when the instance is valid.
  std::vector<std::string> validate(const json& instance) const {
    std::vector<std::string> problems;
    check(root_, instance, "", problems);
    return problems;
  }

 private:
  static bool is_integer(const json& v) {
    if (v.is_number_integer()) return true;  // covers unsigned too
    return v.is_number_float() && std::floor(v.get<double>()) == v.get<double>();
  }

  static bool has_type(const json& v, const std::string& type) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "number") return v.is_number();
    if (type == "integer") return v.is_number() && is_integer(v);
    if (type == "boolean") return v.is_boolean();
    if (type == "null") return v.is_null();
    throw std::logic_error("unknown type " + type);
  }

  const json& resolve(const std::string& ref) const {
    if (ref.rfind("#/", 0) != 0) throw std::logic_error("only local $refs are supported: " + ref);
    return root_.at(json::json_pointer(ref.substr(1)));
  }

  // Returns whether `value` is valid; problems are appended only when `problems` is not null, so that
  // oneOf/anyOf/not/if can probe without reporting.
  bool check(const json& schema, const json& value, const std::string& at, std::vector<std::string>& problems) const {
    if (schema.is_boolean()) {
      if (!schema.get<bool>()) problems.push_back(at + ": not allowed here");
      return schema.get<bool>();
    }
    const std::size_t before = problems.size();
    auto problem = [&](const std::string& what) { problems.push_back(at + ": " + what); };
    static const std::set<std::string> annotations{"$schema", "$id",         "$defs",  "$comment",
                                                   "title",   "description", "default"};
    for (const auto& [keyword, argument] : schema.items()) {
      if (annotations.count(keyword)) continue;
      if (keyword == "$ref") {
        check(resolve(argument.get<std::string>()), value, at, problems);
      } else if (keyword == "type") {
        if (!has_type(value, argument.get<std::string>())) problem("not of type " + argument.get<std::string>());
      } else if (keyword == "enum") {
        if (std::find(argument.begin(), argument.end(), value) == argument.end()) problem("not in the enum");
      } else if (keyword == "const") {
        if (value != argument) problem("not " + argument.dump());
      } else if (keyword == "properties") {
        if (!value.is_object()) continue;
        for (const auto& [name, subschema] : argument.items()) {
          if (value.contains(name))
            check(subschema, value.at(name), std::string(at).append("/").append(name), problems);
        }
      } else if (keyword == "additionalProperties") {
        if (!value.is_object()) continue;
        const json* declared = schema.contains("properties") ? &schema.at("properties") : nullptr;
        for (const auto& [name, member] : value.items()) {
          if (declared != nullptr && declared->contains(name)) continue;
          check(argument, member, std::string(at).append("/").append(name), problems);
        }
      } else if (keyword == "required") {
        if (!value.is_object()) continue;
        for (const auto& name : argument) {
          if (!value.contains(name.get<std::string>())) problem("missing " + name.get<std::string>());
        }
      } else if (keyword == "items") {
        if (!value.is_array()) continue;
        for (std::size_t i = 0; i < value.size(); ++i)
          check(argument, value[i], at + "/" + std::to_string(i), problems);
      } else if (keyword == "minItems") {
        if (value.is_array() && value.size() < argument.get<std::size_t>()) problem("too few items");
      } else if (keyword == "maxItems") {
        if (value.is_array() && value.size() > argument.get<std::size_t>()) problem("too many items");
      } else if (keyword == "minLength") {
        if (value.is_string() && value.get<std::string>().size() < argument.get<std::size_t>()) problem("too short");
      } else if (keyword == "minimum") {
        if (value.is_number() && value.get<double>() < argument.get<double>()) problem("below the minimum");
      } else if (keyword == "maximum") {
        if (value.is_number() && value.get<double>() > argument.get<double>()) problem("above the maximum");
      } else if (keyword == "exclusiveMinimum") {
        if (value.is_number() && value.get<double>() <= argument.get<double>()) problem("not above the minimum");
      } else if (keyword == "exclusiveMaximum") {
        if (value.is_number() && value.get<double>() >= argument.get<double>()) problem("not below the maximum");
      } else if (keyword == "allOf") {
        for (const json& subschema : argument) check(subschema, value, at, problems);
      } else if (keyword == "anyOf" || keyword == "oneOf") {
        std::size_t matches = 0;
        for (const json& subschema : argument) matches += probe(subschema, value, at) ? 1 : 0;
        if (keyword == "anyOf" && matches == 0) problem("matches no branch of anyOf");
        if (keyword == "oneOf" && matches != 1) problem("matches " + std::to_string(matches) + " branches of oneOf");
      } else if (keyword == "not") {
        if (probe(argument, value, at)) problem("matches a \"not\" schema");
      } else if (keyword == "if") {
        const char* branch = probe(argument, value, at) ? "then" : "else";
        if (schema.contains(branch)) check(schema.at(branch), value, at, problems);
      } else if (keyword == "then" || keyword == "else") {
        continue;  // applied by "if"
      } else {
        throw std::logic_error("schema keyword not supported by this validator: " + keyword);
      }
    }
    return problems.size() == before;
  }

  bool probe(const json& schema, const json& value, const std::string& at) const {
    std::vector<std::string> ignored;
    return check(schema, value, at, ignored);
  }

  json root_;
};

const SchemaValidator& scene_schema() {
  static const SchemaValidator validator(read_json(scenes_dir / "schema.json"));
  return validator;
}

std::string joined(const std::vector<std::string>& problems) {
  std::string out;
  for (const std::string& p : problems) out += p + "\n";
  return out;
}

bool loader_accepts(const json& doc) {
  try {
    (void)load_json_scene_text(doc.dump(), "mutated.json", scenes_dir);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

TEST(SceneSchema, IsADraft202012Schema) {
  const json schema = read_json(scenes_dir / "schema.json");
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.at("additionalProperties"), false);
}

TEST(SceneSchema, EveryShippedSceneValidates) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scenes_dir)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "schema.json") continue;
    const auto problems = scene_schema().validate(read_json(entry.path()));
    EXPECT_TRUE(problems.empty()) << entry.path() << ":\n" << joined(problems);
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

struct Mutation {
  const char* name;
  std::function<void(json&)> apply;
};

// Mutations of the tutorial scene (docs/dev/shading.md, "The default scene") that the format forbids: the schema and
// the loader must both reject each.
const std::vector<Mutation>& invalid_mutations() {
  static const std::vector<Mutation> mutations{
      {"unknown top-level key", [](json& d) { d["camra"] = json::object(); }},
      {"unknown camera key", [](json& d) { d["camera"]["zoom"] = 2; }},
      {"unknown light key", [](json& d) { d["lights"][0]["atenuation"] = 0.5; }},
      {"unknown material key", [](json& d) { d["materials"]["crate"]["roughness"] = 0.5; }},
      {"unknown render key",
       [](json& d) {
         d["render"] = {{"sharpness", 2}};
       }},
      {"string shininess", [](json& d) { d["materials"]["crate"]["shininess"] = "80"; }},
      {"negative shininess", [](json& d) { d["materials"]["crate"]["shininess"] = -1; }},
      {"negative attenuation", [](json& d) { d["lights"][0]["attenuation"] = -0.2; }},
      {"negative intensity",
       [](json& d) {
         d["lights"][0]["intensities"] = {1, -1, 1};
       }},
      {"two-number position",
       [](json& d) {
         d["camera"]["position"] = {1, 2};
       }},
      {"fractional width", [](json& d) { d["image"]["width"] = 800.5; }},
      {"zero width", [](json& d) { d["image"]["width"] = 0; }},
      {"yaw and look_at",
       [](json& d) {
         d["camera"]["look_at"] = {0, 0, 0};
       }},
      {"up without look_at",
       [](json& d) {
         d["camera"]["up"] = {0, 1, 0};
       }},
      {"height on a perspective camera", [](json& d) { d["camera"]["height"] = 4; }},
      {"fov on an orthographic camera", [](json& d) { d["camera"]["projection"] = "orthographic"; }},
      {"fov 180", [](json& d) { d["camera"]["fov_y_deg"] = 180; }},
      {"attenuation on a directional light",
       [](json& d) {
         d["lights"][0] = {{"type", "directional"}, {"direction", {0, -1, 0}}, {"attenuation", 1}};
       }},
      {"spot without a cone", [](json& d) { d["lights"][0]["type"] = "spot"; }},
      {"unknown light type", [](json& d) { d["lights"][0]["type"] = "area"; }},
      {"unknown builtin mesh", [](json& d) { d["meshes"]["cube"]["builtin"] = "cone"; }},
      {"segments on a cube", [](json& d) { d["meshes"]["cube"]["segments"] = 8; }},
      {"glTF mesh with a builtin key",
       [](json& d) {
         d["meshes"]["cube"] = {{"gltf", "model.glb"}, {"builtin", "cube"}};
       }},
      {"matrix and translate",
       [](json& d) { d["instances"][1]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }},
      {"rotate without deg",
       [](json& d) {
         d["instances"][0]["rotate"] = {{"axis", {0, 1, 0}}};
       }},
      {"msaa 3",
       [](json& d) {
         d["render"] = {{"msaa", 3}};
       }},
      {"unknown precision",
       [](json& d) {
         d["render"] = {{"precision", "rgba9"}};
       }},
      {"format version 2", [](json& d) { d["glint"] = 2; }},
      {"no camera", [](json& d) { d.erase("camera"); }},
      {"no version", [](json& d) { d.erase("glint"); }},
      {"empty texture file", [](json& d) { d["textures"]["crate"]["file"] = ""; }},
  };
  return mutations;
}

// Mutations the format allows: both must accept each.
const std::vector<Mutation>& valid_mutations() {
  static const std::vector<Mutation> mutations{
      {"render block",
       [](json& d) {
         d["render"] = {{"msaa", 8}, {"precision", "rgba16f"}, {"background", {1, 0, 0}}};
       }},
      {"look_at camera",
       [](json& d) {
         d["camera"] = {{"position", {0, 0, 5}}, {"look_at", {0, 0, 0}}, {"up", {0, 1, 0}}};
       }},
      {"orthographic camera",
       [](json& d) {
         d["camera"] = {{"position", {0, 0, 5}}, {"projection", "orthographic"}, {"height", 4}};
       }},
      {"sphere",
       [](json& d) {
         d["meshes"]["cube"] = {{"builtin", "sphere"}, {"segments", 12}};
       }},
      {"spot light",
       [](json& d) {
         d["lights"][0] = {
             {"type", "spot"}, {"position", {0, 4, 0}}, {"cone_direction", {0, -1, 0}}, {"cone_angle_deg", 90}};
       }},
      {"smooth spot light",
       [](json& d) {
         d["lights"][0] = {{"type", "spot"},
                           {"position", {0, 4, 0}},
                           {"cone_direction", {0, -1, 0}},
                           {"cone_angle_deg", 40},
                           {"inner_cone_angle_deg", 25}};
       }},
      {"matrix instance",
       [](json& d) {
         d["instances"][0] = {
             {"mesh", "cube"}, {"material", "crate"}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1}}};
       }},
      {"$schema key", [](json& d) { d["$schema"] = "schema.json"; }},
      {"minimal scene",
       [](json& d) {
         d = {{"glint", 1}, {"camera", {{"position", {0, 0, 1}}}}};
       }},
  };
  return mutations;
}

TEST(SceneSchema, InvalidScenesFailBothTheSchemaAndTheLoader) {
  const json crates = read_json(scenes_dir / "crates.json");
  ASSERT_TRUE(scene_schema().validate(crates).empty());
  for (const Mutation& mutation : invalid_mutations()) {
    json doc = crates;
    mutation.apply(doc);
    EXPECT_FALSE(scene_schema().validate(doc).empty()) << "the schema accepts: " << mutation.name;
    EXPECT_FALSE(loader_accepts(doc)) << "the loader accepts: " << mutation.name;
  }
}

TEST(SceneSchema, ValidVariationsPassBothTheSchemaAndTheLoader) {
  const json crates = read_json(scenes_dir / "crates.json");
  for (const Mutation& mutation : valid_mutations()) {
    json doc = crates;
    mutation.apply(doc);
    const auto problems = scene_schema().validate(doc);
    EXPECT_TRUE(problems.empty()) << "the schema rejects: " << mutation.name << "\n" << joined(problems);
    EXPECT_TRUE(loader_accepts(doc)) << "the loader rejects: " << mutation.name;
  }
}

TEST(SceneSchema, ValidatorSelfCheck) {
  // oneOf means exactly one, so that the light and instance alternatives cannot overlap unnoticed.
  const SchemaValidator validator(json::parse(R"({
    "$defs": { "n": { "type": "number" } },
    "oneOf": [ { "$ref": "#/$defs/n" }, { "type": "integer" } ]
  })"));
  EXPECT_TRUE(validator.validate(1.5).empty());
  EXPECT_FALSE(validator.validate(2).empty()) << "2 matches both branches";
  EXPECT_FALSE(validator.validate("x").empty());
  const SchemaValidator unknown_keyword(json::parse(R"({ "pattern": "a+" })"));
  EXPECT_THROW(unknown_keyword.validate("a"), std::logic_error);
}

}  // namespace
}  // namespace glint
