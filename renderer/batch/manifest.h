#pragma once
// A batch manifest (SPEC §6, docs/batch.md, "Batch rendering"): JSON lines, one job a line. A job is an object with
// "scene" (a scene file; omitted: the built-in crates scene), "outputs" (file names or output templates,
// batch/output_template.h) and any render option under its name in the render options table ("width",
// "look_from", "msaa", "set", ...). "scene" names the file, so the glTF scene number that `--scene N` chooses
// is "scene_index" here. Blank lines are skipped; every other line must be a job.
#include <cstddef>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "renderer/base/render_options.h"

namespace glint {

struct BatchJob {
  std::size_t index = 0;  // among the manifest's jobs, from 0: what shards and {index} count
  std::size_t line = 0;   // in the manifest, from 1
  std::optional<std::filesystem::path> scene;
  std::vector<std::string> outputs;        // as written: templates not yet expanded
  std::optional<std::string> camera_json;  // the camera record's file (docs/passes.md, "Camera JSON"), a template
  RenderOptions options;
};

// One non-blank line of a manifest, kept as text: a batch of many jobs holds its lines, not its parsed jobs, so
// that its memory is the manifest's size and not a RenderOptions a job.
struct ManifestLine {
  std::size_t index = 0;  // BatchJob::index
  std::size_t line = 0;   // BatchJob::line
  std::string text;
};

// The manifest's job lines, in order; blank lines are left out. InputError when the stream cannot be read.
std::vector<ManifestLine> read_manifest_lines(std::istream& in, const std::string& name);

// The job on one line. `name` is what messages call the manifest ("jobs.jsonl", or "stdin"). A line that is not a
// job is an InputError (exit 3) at "NAME:LINE" and the JSON pointer in that line.
BatchJob parse_job(const ManifestLine& line, const std::string& name);

// Every job of the manifest, in order: read_manifest_lines, then parse_job for each.
std::vector<BatchJob> parse_manifest(std::istream& in, const std::string& name);

// Where messages about one of the manifest's lines point: "jobs.jsonl:12".
std::string manifest_location(const std::string& name, std::size_t line);

}  // namespace glint
