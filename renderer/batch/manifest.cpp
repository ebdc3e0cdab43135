#include "renderer/batch/manifest.h"

#include <fmt/format.h>

#include <array>
#include <string_view>

#include "renderer/base/errors.h"
#include "renderer/base/settings.h"
#include "renderer/base/strict_json.h"

namespace glint {
namespace {

using nlohmann::json;

// A job's own keys; every other key is a render option.
constexpr std::array<std::string_view, 4> job_keys = {"scene", "outputs", "scene_index", "camera_json"};

BatchJob parse_job_object(const json& object, const std::string& location) {
  const strict_json::Reader reader(location);
  reader.object(object, "");
  BatchJob job;
  json options = json::object();
  for (const auto& [key, value] : object.items()) {
    if (key == "scene") {
      job.scene = std::filesystem::path(reader.string(value, "/scene"));
      if (job.scene->empty()) reader.fail("/scene", "is empty (leave \"scene\" out for the built-in scene)");
    } else if (key == "outputs") {
      const json& list = reader.array(value, "/outputs", 1, 1000, "file names");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string pointer = strict_json::child("/outputs", i);
        job.outputs.push_back(reader.string(list[i], pointer));
        if (job.outputs.back().empty()) reader.fail(pointer, "is an empty file name");
      }
    } else if (key == "camera_json") {
      job.camera_json = reader.string(value, "/camera_json");
      if (job.camera_json->empty()) reader.fail("/camera_json", "is an empty file name");
    } else if (key != "scene_index") {
      options[key] = value;
    }
  }
  if (job.outputs.empty()) reader.fail("", "missing required key \"outputs\" (the files this job writes)");
  // Unknown keys get the render block's message, with the job's own keys among the suggestions.
  std::vector<std::string_view> allowed(job_keys.begin(), job_keys.end());
  for (const OptionRow& row : render_option_table()) {
    if (row.name != "scene") allowed.push_back(row.name);
  }
  for (const auto& [key, value] : options.items()) {
    if (key == "scene" || find_render_option(key) == nullptr) {
      reader.check_keys(json{{key, value}}, "", std::span<const std::string_view>(allowed), "a batch job", {});
    }
  }
  job.options = parse_render_block(options, location, "", true);
  if (const json* index = strict_json::Reader::find(object, "scene_index")) {
    job.options.scene = reader.integer(*index, "/scene_index", 0, 1 << 30);
  }
  return job;
}

}  // namespace

std::string manifest_location(const std::string& name, std::size_t line) {
  return fmt::format("{}:{}", name, line);
}

std::vector<ManifestLine> read_manifest_lines(std::istream& in, const std::string& name) {
  std::vector<ManifestLine> lines;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos) continue;
    lines.push_back(ManifestLine{lines.size(), line, text});
  }
  if (in.bad()) throw InputError(name, "", "cannot read the manifest");
  return lines;
}

BatchJob parse_job(const ManifestLine& line, const std::string& name) {
  const std::string location = manifest_location(name, line.line);
  StrictJsonOptions options;
  options.max_token_bytes = max_json_token_bytes;
  options.tokens_are = "a manifest's strings and numbers are paths, names and values, of";
  BatchJob job = parse_job_object(parse_json_strictly(line.text, location, options), location);
  job.index = line.index;
  job.line = line.line;
  return job;
}

std::vector<BatchJob> parse_manifest(std::istream& in, const std::string& name) {
  std::vector<BatchJob> jobs;
  for (const ManifestLine& line : read_manifest_lines(in, name)) jobs.push_back(parse_job(line, name));
  return jobs;
}

}  // namespace glint
