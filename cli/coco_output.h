#pragma once
// The COCO file of a multi-view render or a batch (--coco FILE; docs/passes.md, "COCO"): reserved before anything is
// drawn, filled with each frame's annotations as it is rendered, written and renamed into place at the end; and
// `glint coco merge`, which joins a sharded batch's files into the one a single process would have written.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "renderer/base/atomic_file.h"
#include "renderer/shading/coco.h"

namespace glint::cli {

class CocoOutput {
 public:
  // Reserves `path` (OutputError, exit 5, where it cannot be written).
  explicit CocoOutput(std::string path);
  void add(CocoImage image) { images_.push_back(std::move(image)); }
  // The file of every image added, renamed into place; OutputError where it cannot be written.
  void write();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<AtomicOutputs> files_;
  std::filesystem::path temporary_;
  std::vector<CocoImage> images_;
};

// A shard's COCO file: `path` with ".I-of-N" before its extension (coco.json -> coco.2-of-8.json), so that shards
// on one filesystem never write one file; `path` itself without shards.
std::string shard_coco_path(const std::string& path, int shard_index, int shard_count);

// --coco-categories material|node into `value` on `command`, meaningful only with `coco` (--coco) given.
void add_coco_categories_option(CLI::App& command, std::string& value, CLI::Option* coco);
// The categories a checked --coco-categories value names.
CocoCategories coco_categories_named(const std::string& value);

// The text coco_document writes, as files hold it.
std::string coco_text(const nlohmann::json& document);

void add_coco_command(CLI::App& app, Action& run);

}  // namespace glint::cli
