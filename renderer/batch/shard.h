#pragma once
// Shards (docs/batch.md, "Sharding"): which jobs of a batch one process takes, so that the same command runs as a GNU
// parallel task, a Slurm array task or a Kubernetes Indexed Job, and the shards together take every job once.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace glint {

struct Shard {
  int index = 0;  // from 0
  int count = 1;
  // Shard I of N takes jobs I, I + N, I + 2N, ...
  bool takes(std::size_t job) const { return job % static_cast<std::size_t>(count) == static_cast<std::size_t>(index); }
};

using Environment = std::function<std::optional<std::string>(const char* name)>;

// The process's own environment.
std::optional<std::string> process_environment(const char* name);

// `--shard I/N` (0 <= I < N), or `--shard auto`: in a Slurm array task, SLURM_ARRAY_TASK_ID's place in
// SLURM_ARRAY_TASK_MIN-MAX:STEP (an array need not start at 0), or with SLURM_ARRAY_TASK_COUNT alone the id itself;
// else JOB_COMPLETION_INDEX with `shard_count` (--shard-count N: a Kubernetes Indexed Job's completions). A missing
// or malformed variable, or an array that is not a range, is a UsageError that names it: never shard 0 by default.
Shard parse_shard(std::string_view spec, std::optional<int> shard_count, const Environment& environment);

}  // namespace glint
