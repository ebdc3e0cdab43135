#include "renderer/batch/manifest.h"

#include <gtest/gtest.h>

#include <sstream>

#include "renderer/base/errors.h"

namespace glint {
namespace {

std::vector<BatchJob> parse(const std::string& text) {
  std::istringstream in(text);
  return parse_manifest(in, "jobs.jsonl");
}

// The InputError's what() for a manifest that must be refused.
std::string refusal(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(Manifest, JobsKeepTheirIndexLineSceneOutputsAndOptions) {
  const std::vector<BatchJob> jobs = parse(
      "{\"outputs\": [\"a.png\"]}\n"
      "\n"
      "{\"scene\": \"duck.glb\", \"outputs\": [\"b.png\", \"b.exr\"], \"width\": 64, \"look_from\": [1, 2, 3]}\r\n"
      "  \t \n"
      "{\"scene\": \"two.gltf\", \"scene_index\": 1, \"outputs\": [\"{stem}.png\"], \"set\": "
      "[\"lights[0].intensity=2\"]}\n");
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].index, 0u);
  EXPECT_EQ(jobs[0].line, 1u);
  EXPECT_FALSE(jobs[0].scene) << "no scene: the built-in one";
  EXPECT_EQ(jobs[0].outputs, std::vector<std::string>{"a.png"});
  EXPECT_EQ(jobs[1].index, 1u);
  EXPECT_EQ(jobs[1].line, 3u) << "blank lines count as lines";
  EXPECT_EQ(jobs[1].scene, std::filesystem::path("duck.glb"));
  EXPECT_EQ(jobs[1].outputs, (std::vector<std::string>{"b.png", "b.exr"}));
  EXPECT_EQ(jobs[1].options.width, 64);
  EXPECT_EQ(jobs[1].options.look_from, glm::dvec3(1, 2, 3));
  EXPECT_EQ(jobs[2].line, 5u);
  EXPECT_EQ(jobs[2].options.scene, 1) << "scene_index is --scene N";
  ASSERT_TRUE(jobs[2].options.set);
  EXPECT_EQ(*jobs[2].options.set, std::vector<std::string>{"lights[0].intensity=2"});
}

TEST(Manifest, ALineThatIsNotAJobNamesItsLineAndPointer) {
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\"]}\n[1, 2]\n"), "jobs.jsonl:2: expected an object, got an array");
  EXPECT_NE(refusal("{\"outputs\": [\"a.png\"]}\n\n{\"outputs\": [\"a.png\"\n").find("jobs.jsonl:3"),
            std::string::npos);
  EXPECT_EQ(refusal("{\"scene\": \"a.glb\"}\n"),
            "jobs.jsonl:1: missing required key \"outputs\" (the files this job writes)");
  EXPECT_EQ(refusal("{\"outputs\": []}\n"), "jobs.jsonl:1: /outputs: expected 1 to 1000 file names, got 0");
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\"], \"msaa\": 3}\n").rfind("jobs.jsonl:1: /msaa: ", 0), 0u);
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\"], \"widht\": 3}\n"),
            "jobs.jsonl:1: /widht: unknown key (did you mean \"width\"?)");
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\"], \"scene_indx\": 1}\n"),
            "jobs.jsonl:1: /scene_indx: unknown key (did you mean \"scene_index\"?)");
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\"], \"scene\": 2}\n"),
            "jobs.jsonl:1: /scene: expected a string, got the number 2");
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\"], \"scene_index\": -1}\n"),
            "jobs.jsonl:1: /scene_index: must be between 0 and 1073741824, got -1");
  EXPECT_EQ(refusal("{\"outputs\": [\"a.png\", 4]}\n"),
            "jobs.jsonl:1: /outputs/1: expected a string, got the number 4");
}

TEST(Manifest, AnEmptyManifestHasNoJobs) {
  EXPECT_TRUE(parse("").empty());
  EXPECT_TRUE(parse("\n  \n").empty());
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(Manifest, AJobMayNameItsCameraRecord) {
  std::istringstream in(R"({"outputs": ["a.exr"], "camera_json": "cams/{index}.json", "pass": "depth"})"
                        "\n");
  const std::vector<BatchJob> jobs = parse_manifest(in, "jobs.jsonl");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].camera_json, "cams/{index}.json");
  EXPECT_EQ(jobs[0].options.passes, std::vector<PassKind>{PassKind::depth});
  std::istringstream empty(R"({"outputs": ["a.exr"], "camera_json": ""})"
                           "\n");
  EXPECT_THROW(parse_manifest(empty, "jobs.jsonl"), InputError);
  std::istringstream not_text(R"({"outputs": ["a.exr"], "camera_json": 3})"
                              "\n");
  EXPECT_THROW(parse_manifest(not_text, "jobs.jsonl"), InputError);
}

}  // namespace
}  // namespace glint
