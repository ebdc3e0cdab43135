#include "renderer/batch/shard.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdlib>

#include "renderer/base/errors.h"

namespace glint {
namespace {

std::optional<long> parse_integer(std::string_view text) {
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

long variable(const Environment& environment, const char* name, const std::string& why) {
  const std::optional<std::string> text = environment(name);
  if (!text) throw UsageError(fmt::format("--shard auto: {} is not set ({})", name, why));
  const std::optional<long> value = parse_integer(*text);
  if (!value || *value < 0) throw UsageError(fmt::format("--shard auto: {} is '{}', not a whole number", name, *text));
  return *value;
}

Shard checked(long index, long count, const std::string& what) {
  if (count < 1 || count > 1000000)
    throw UsageError(fmt::format("{}: the shard count must be between 1 and 1000000, got {}", what, count));
  if (index < 0 || index >= count)
    throw UsageError(fmt::format("{}: shard {} is outside 0 to {}", what, index, count - 1),
                     "shards count from 0: --shard 0/4 to --shard 3/4");
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

}  // namespace

std::optional<std::string> process_environment(const char* name) {
  const char* value = std::getenv(name);
  if (!value) return std::nullopt;
  return std::string(value);
}

Shard parse_shard(std::string_view spec, std::optional<int> shard_count, const Environment& environment) {
  if (spec != "auto") {
    if (shard_count) throw UsageError("--shard-count goes with --shard auto only (--shard I/N names the count)");
    const std::size_t slash = spec.find('/');
    const std::optional<long> index = parse_integer(spec.substr(0, slash));
    const std::optional<long> count =
        slash == std::string_view::npos ? std::nullopt : parse_integer(spec.substr(slash + 1));
    if (!index || !count)
      throw UsageError(fmt::format("--shard '{}': expected I/N (shard I of N, from 0) or auto", spec),
                       "e.g. --shard 0/4 ... --shard 3/4, or --shard auto in a Slurm array or Kubernetes Indexed Job");
    return checked(*index, *count, fmt::format("--shard {}", spec));
  }
  if (environment("SLURM_ARRAY_TASK_ID")) {
    const long id = variable(environment, "SLURM_ARRAY_TASK_ID", "");
    if (shard_count) throw UsageError("--shard-count is for Kubernetes: a Slurm array says its own size");
    if (environment("SLURM_ARRAY_TASK_MIN") && environment("SLURM_ARRAY_TASK_MAX")) {
      // --array=MIN-MAX[:STEP]: the tasks' ids are MIN, MIN + STEP, ... MAX.
      const long min = variable(environment, "SLURM_ARRAY_TASK_MIN", "");
      const long max = variable(environment, "SLURM_ARRAY_TASK_MAX", "");
      const long step = environment("SLURM_ARRAY_TASK_STEP") ? variable(environment, "SLURM_ARRAY_TASK_STEP", "") : 1;
      if (step < 1 || max < min || id < min || (id - min) % step != 0)
        throw UsageError(fmt::format("--shard auto: Slurm array task {} is not one of {}-{}:{}", id, min, max, step));
      const long count = (max - min) / step + 1;
      // A list such as --array=0,3,7 has fewer tasks than its range: some shards would never run.
      if (environment("SLURM_ARRAY_TASK_COUNT") && variable(environment, "SLURM_ARRAY_TASK_COUNT", "") != count)
        throw UsageError("--shard auto: the Slurm array is not a range (its task count differs from MIN-MAX:STEP)",
                         "submit the shards as a range: sbatch --array=0-N");
      return checked((id - min) / step, count, "--shard auto (Slurm array)");
    }
    const long count = variable(environment, "SLURM_ARRAY_TASK_COUNT",
                                "a Slurm array task sets it, or SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX");
    return checked(id, count, "--shard auto (Slurm array)");
  }
  if (environment("JOB_COMPLETION_INDEX")) {
    const long index = variable(environment, "JOB_COMPLETION_INDEX", "");
    if (!shard_count)
      throw UsageError("--shard auto in a Kubernetes Indexed Job needs --shard-count N (the Job's completions)");
    return checked(index, *shard_count, "--shard auto (Kubernetes Indexed Job)");
  }
  throw UsageError(
      "--shard auto: neither SLURM_ARRAY_TASK_ID (a Slurm array task) nor JOB_COMPLETION_INDEX (a Kubernetes "
      "Indexed Job) is set",
      "outside those, give the shard yourself: --shard I/N");
}

}  // namespace glint
