// `glint compare ACTUAL EXPECTED`: the golden-image verdict for CI (docs/compare.md, "Comparing images").
// Exit 0 pass (warnings printed), 1 the images differ, 2 usage, 3 an input could not be read, 5 an artefact could not
// be written.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <utility>

#include "cli/commands.h"
#include "cli/report.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"
#include "renderer/compare/compare_report.h"
#include "renderer/compare/image_compare.h"
#include "renderer/compare/junit.h"
#include "renderer/image/image_io.h"

namespace glint::cli {
namespace {

struct CompareArguments {
  std::string actual, expected;
  // Thresholds as typed, so that "3/255" is accepted and an error can quote the option.
  std::string fail = "3/255", fail_relative = "0", fail_percent = "0.01", hard_fail = "0.25";
  std::string warn = "1/255", warn_relative = "0", warn_percent = "0", hard_warn = "inf";
  long allow_failures = 0;
  std::string space = "auto";
  std::string diff, mask, junit, report, name;
  std::string color_map = "inferno";
  bool artefacts_on_failure_only = false;
  bool no_perceptual = false;
  bool json = false;
};

// "0.004", "1e-3", "3/255" or "inf", non-negative. Decimal only: std::stod would also take "0x1p-8" and "nan".
double parse_threshold(const std::string& option, const std::string& text) {
  static const std::regex decimal(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?|[+]?inf(inity)?)");
  const auto number = [&](const std::string& part) {
    std::size_t used = 0;
    double value = 0.0;
    const bool written_as_decimal = std::regex_match(part, decimal);
    try {
      if (written_as_decimal) value = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || std::isnan(value))
      throw UsageError(fmt::format("{}: '{}' is not a decimal number (write e.g. 0.004, 1e-3 or 3/255)", option, text));
    return value;
  };
  const std::size_t slash = text.find('/');
  double value = 0.0;
  if (slash == std::string::npos) {
    value = number(text);
  } else {
    const double denominator = number(text.substr(slash + 1));
    if (!(denominator > 0.0)) throw UsageError(fmt::format("{}: '{}' divides by zero", option, text));
    value = number(text.substr(0, slash)) / denominator;
  }
  if (value < 0.0) throw UsageError(fmt::format("{}: '{}' is negative", option, text));
  return value;
}

CompareThresholds thresholds_from(const CompareArguments& arguments) {
  CompareThresholds thresholds;
  thresholds.fail = parse_threshold("--fail", arguments.fail);
  thresholds.fail_relative = parse_threshold("--failrelative", arguments.fail_relative);
  thresholds.fail_percent = parse_threshold("--failpercent", arguments.fail_percent);
  thresholds.hard_fail = parse_threshold("--hardfail", arguments.hard_fail);
  thresholds.warn = parse_threshold("--warn", arguments.warn);
  thresholds.warn_relative = parse_threshold("--warnrelative", arguments.warn_relative);
  thresholds.warn_percent = parse_threshold("--warnpercent", arguments.warn_percent);
  thresholds.hard_warn = parse_threshold("--hardwarn", arguments.hard_warn);
  for (const auto& [option, percent] :
       {std::pair{"--failpercent", thresholds.fail_percent}, std::pair{"--warnpercent", thresholds.warn_percent}}) {
    if (percent > 100.0) throw UsageError(fmt::format("{}: {:g} is not a percentage (0 to 100)", option, percent));
  }
  if (arguments.allow_failures < 0) {
    throw UsageError(fmt::format("--allowfailures: {} is negative (a number of pixels)", arguments.allow_failures));
  }
  thresholds.allow_failures = arguments.allow_failures;
  thresholds.space = arguments.space == "linear"    ? ErrorSpace::linear
                     : arguments.space == "encoded" ? ErrorSpace::encoded
                                                    : ErrorSpace::automatic;
  thresholds.perceptual_metrics = !arguments.no_perceptual;
  return thresholds;
}

ComparedImage read_compared(const std::string& file) {
  ComparedImage image;
  image.name = file;
  image.image = read_image(file, &image.info);
  return image;
}

// Artefacts show the colour map's and the mask's own colours: rounded, not dithered.
EncodeOptions exact_colours() {
  EncodeOptions options;
  options.dither = false;
  return options;
}

void write_text_atomically(const std::string& file, const std::string& text) {
  AtomicOutputs outputs;
  const std::filesystem::path temporary = outputs.reserve(file);
  {
    std::ofstream stream(temporary, std::ios::binary);
    stream << text;
    if (!stream.flush()) throw OutputError(file, "cannot write");
  }
  outputs.commit();
}

// The --junit file: one test case, named by --name (default ACTUAL), timed from `started`.
void write_junit_case(const CompareArguments& arguments, std::chrono::steady_clock::time_point started, bool failed,
                      std::string failure_type, std::string failure_message, std::string output) {
  JunitCase test;
  test.name = arguments.name.empty() ? arguments.actual : arguments.name;
  test.classname = "glint.compare";
  test.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  test.failed = failed;
  test.failure_type = std::move(failure_type);
  test.failure_message = std::move(failure_message);
  test.output = std::move(output);
  write_text_atomically(arguments.junit, junit_xml("glint compare", {test}));
}

// The --junit and --report files of a comparison that could not start: a failing case naming the file and why.
void write_unreadable_case(const CompareArguments& arguments, const InputError& error,
                           std::chrono::steady_clock::time_point started) {
  const bool missing = !error.file().empty() && !std::filesystem::exists(error.file());
  const std::string reason = missing ? "missing_input" : "unreadable_input";
  if (!arguments.junit.empty())
    write_junit_case(arguments, started, true, reason, error.what(), error.what() + std::string("\n"));
  const nlohmann::json report = {{"verdict", "fail"},
                                 {"reason", reason},
                                 {"message", error.what()},
                                 {"exit_code", static_cast<int>(error.code())},
                                 {"warnings", nlohmann::json::array()},
                                 {"actual", arguments.actual},
                                 {"expected", arguments.expected}};
  if (!arguments.report.empty()) write_text_atomically(arguments.report, json_text(report, 2) + "\n");
  // --json has its object too (issue 29: nothing on stdout), the same as --report's.
  if (arguments.json) std::printf("%s\n", json_text(report, 2).c_str());
}

int run_compare(const CompareArguments& arguments) {
  const auto started = std::chrono::steady_clock::now();
  const CompareThresholds thresholds = thresholds_from(arguments);
  // Every artefact's folder is checked before the images are read, so a typo costs nothing.
  AtomicOutputs outputs;
  std::filesystem::path diff_temporary, mask_temporary;
  if (!arguments.diff.empty()) {
    output_format(arguments.diff);
    diff_temporary = outputs.reserve(arguments.diff);
  }
  if (!arguments.mask.empty()) {
    output_format(arguments.mask);
    mask_temporary = outputs.reserve(arguments.mask);
  }
  ComparedImage actual, expected;
  try {
    actual = read_compared(arguments.actual);
    expected = read_compared(arguments.expected);
  } catch (const InputError& error) {
    // A missing or unreadable golden is still a test case CI must show: the --junit and --report files say so.
    write_unreadable_case(arguments, error, started);
    throw;
  }
  const CompareResult result = compare_images(actual, expected, thresholds);

  nlohmann::json artefacts = nlohmann::json::object();
  const bool write_artefacts =
      result.pixels_compared && (!arguments.artefacts_on_failure_only || result.verdict == Verdict::fail);
  // Why --diff and --mask were not written, when they were asked for and are not.
  std::string skipped;
  if (!write_artefacts && (!arguments.diff.empty() || !arguments.mask.empty())) {
    skipped = !result.pixels_compared ? "no pixels were compared (" + std::string(to_string(result.reason)) + ")"
                                      : "the images pass and --artefacts-on-failure is set";
    artefacts["skipped"] = skipped;
  }
  if (write_artefacts) {
    if (!arguments.diff.empty()) {
      write_image(heat_map(result, arguments.color_map), diff_temporary, output_format(arguments.diff),
                  exact_colours());
      artefacts["diff"] = arguments.diff;
    }
    if (!arguments.mask.empty()) {
      write_image(failure_mask(result, expected.image), mask_temporary, output_format(arguments.mask), exact_colours());
      artefacts["mask"] = arguments.mask;
    }
    outputs.commit();
  }
  if (!arguments.junit.empty()) artefacts["junit"] = arguments.junit;
  if (!arguments.report.empty()) artefacts["report"] = arguments.report;

  nlohmann::json report = compare_report(result, thresholds, actual, expected);
  report["artefacts"] = artefacts;
  const std::string text = compare_text_report(result, thresholds, actual, expected);
  if (!arguments.junit.empty()) {
    write_junit_case(arguments, started, result.verdict == Verdict::fail, std::string(to_string(result.reason)),
                     result.message, text);
  }
  if (!arguments.report.empty()) write_text_atomically(arguments.report, json_text(report, 2) + "\n");
  if (arguments.json) {
    std::printf("%s\n", json_text(report, 2).c_str());
    for (const std::string& warning : result.warnings) print_message("warning", warning);
  } else {
    std::fputs(text.c_str(), stdout);
    if (!skipped.empty()) std::printf("  --diff/--mask not written: %s\n", skipped.c_str());
    if (write_artefacts) {
      for (const auto& [kind, file] : artefacts.items()) {
        if (kind == "diff" || kind == "mask")
          std::printf("  %s image: %s\n", kind.c_str(), file.get<std::string>().c_str());
      }
    }
  }
  return result.verdict == Verdict::fail ? static_cast<int>(ExitCode::differ) : 0;
}

}  // namespace

void add_compare_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<CompareArguments>();
  CLI::App* command = app.add_subcommand(
      "compare",
      "compare an image with a golden one: exit 0 pass (warnings printed), 1 differ, 2 usage, 3 unreadable input, "
      "5 an artefact could not be written");
  command->add_option("ACTUAL", arguments->actual, "the image under test (any format OpenImageIO reads)")->required();
  command->add_option("EXPECTED", arguments->expected, "the golden image")->required();
  const char* units =
      "in units of the error space: 0.004, 1e-3 or 3/255 (one 8-bit level is 1/255 in the encoded space)";
  command->add_option("--fail", arguments->fail, fmt::format("a channel differing by more fails its pixel, {}", units))
      ->capture_default_str();
  command
      ->add_option("--failrelative", arguments->fail_relative,
                   "> 0: a channel fails only when it also differs by more than this share of the two values' mean")
      ->capture_default_str();
  command
      ->add_option("--failpercent", arguments->fail_percent,
                   "the image fails when more than this percentage of pixels fail (and more than --allowfailures)")
      ->capture_default_str();
  command
      ->add_option("--allowfailures", arguments->allow_failures,
                   "this many failing pixels are allowed whatever --failpercent says; never overrides --hardfail")
      ->capture_default_str();
  command->add_option("--hardfail", arguments->hard_fail, "one pixel over this fails the image")->capture_default_str();
  command->add_option("--warn", arguments->warn, "as --fail, for a warning (printed, exit 0)")->capture_default_str();
  command->add_option("--warnrelative", arguments->warn_relative, "as --failrelative, for a warning")
      ->capture_default_str();
  command->add_option("--warnpercent", arguments->warn_percent, "as --failpercent, for a warning")
      ->capture_default_str();
  command->add_option("--hardwarn", arguments->hard_warn, "one pixel over this gives a warning")->capture_default_str();
  command
      ->add_option("--space", arguments->space,
                   "where errors are measured: encoded (the files' own codes; float files sRGB-encoded), linear, or "
                   "auto (linear when both files hold float data)")
      ->check(CLI::IsMember({"auto", "encoded", "linear"}))
      ->capture_default_str();
  command->add_option("--diff", arguments->diff, "write a heat map of the errors (log-scaled) to FILE (.png, .exr)");
  command->add_option("--mask", arguments->mask, "write the failing pixels in red over the dimmed EXPECTED to FILE");
  std::vector<std::string> maps;
  for (const std::string_view name : color_map_names()) maps.emplace_back(name);
  command->add_option("--colormap", arguments->color_map, "OpenImageIO colour map of the heat map")
      ->check(CLI::IsMember(maps))
      ->capture_default_str();
  command->add_flag("--artefacts-on-failure", arguments->artefacts_on_failure_only,
                    "write --diff and --mask only when the verdict is a failure");
  command->add_option("--junit", arguments->junit, "write the verdict as a JUnit XML test case to FILE");
  command->add_option("--report", arguments->report, "write the --json object to FILE as well");
  command->add_option("--name", arguments->name, "the test case's name in --junit [default: ACTUAL]");
  command->add_flag("--no-perceptual", arguments->no_perceptual, "skip SSIM and FLIP (the slowest metrics)");
  command->add_flag("--json", arguments->json,
                    "print one JSON object: verdict, reason, thresholds, metrics, artefacts");
  command->callback([arguments, &run] { run = [arguments] { return run_compare(*arguments); }; });
}

}  // namespace glint::cli
