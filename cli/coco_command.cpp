#include <fmt/format.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "cli/coco_output.h"
#include "renderer/base/errors.h"

namespace glint::cli {

CocoOutput::CocoOutput(std::string path) : path_(std::move(path)), files_(std::make_unique<AtomicOutputs>()) {
  temporary_ = files_->reserve(path_);
}

std::string coco_text(const nlohmann::json& document) {
  return document.dump(1) + "\n";
}

void CocoOutput::write() {
  std::ofstream out(temporary_, std::ios::binary);
  out << coco_text(coco_document(std::move(images_)));
  out.close();
  if (!out) throw OutputError(path_, "cannot write: " + std::generic_category().message(errno));
  files_->commit();
}

std::string shard_coco_path(const std::string& path, int shard_index, int shard_count) {
  if (shard_count <= 1) return path;
  const std::filesystem::path file(path);
  return (file.parent_path() /
          fmt::format("{}.{}-of-{}{}", file.stem().string(), shard_index, shard_count, file.extension().string()))
      .string();
}

namespace {

struct MergeArguments {
  std::string output;
  std::vector<std::string> inputs;
};

int run_merge(const MergeArguments& arguments) {
  CocoOutput output(arguments.output);
  for (const std::string& input : arguments.inputs) {
    std::ifstream in(input, std::ios::binary);
    if (!in) throw InputError(input, "", "cannot read: " + std::generic_category().message(errno));
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json document;
    try {
      document = nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::parse_error& error) {
      throw InputError(input, "", fmt::format("not JSON: {}", error.what()));
    }
    for (CocoImage& image : coco_images(document, input)) output.add(std::move(image));
  }
  output.write();
  std::printf("wrote %s\n", output.path().c_str());
  return 0;
}

}  // namespace

void add_coco_categories_option(CLI::App& command, std::string& value, CLI::Option* coco) {
  command
      .add_option("--coco-categories", value,
                  "name the COCO categories after each instance's material (default) or the node that places it")
      ->type_name("material|node")
      ->check(CLI::IsMember({"material", "node"}))
      ->needs(coco);
}

CocoCategories coco_categories_named(const std::string& value) {
  return value == "node" ? CocoCategories::node : CocoCategories::material;
}

void add_coco_command(CLI::App& app, Action& run) {
  CLI::App* coco = app.add_subcommand("coco", "COCO annotation files (docs/passes.md, \"COCO\")");
  coco->require_subcommand(1);
  auto arguments = std::make_shared<MergeArguments>();
  CLI::App* merge = coco->add_subcommand(
      "merge", "join the COCO files of a sharded batch (--coco with --shard) into the file one process would write");
  merge->add_option("output", arguments->output, "the merged file")->required();
  merge->add_option("inputs", arguments->inputs, "the shards' files, in any order")->required();
  merge->callback([arguments, &run] { run = [arguments] { return run_merge(*arguments); }; });
}

}  // namespace glint::cli
