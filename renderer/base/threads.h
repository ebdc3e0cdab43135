#pragma once
// How many threads glint's parallel work starts: the reference engine's rows, the PNG encoder's deflate segments and
// the texture decoders ahead of upload. One place decides, so that a job given 2 CPUs of a 64-core node (taskset,
// a Slurm allocation, a Kubernetes CPU limit) starts 2 threads, not 64 (docs/cli.md, "Threads").
#include <optional>
#include <string_view>

namespace glint {

// The CPUs this process may run on: its affinity mask (sched_getaffinity: taskset, Slurm's and Kubernetes'
// cpusets), lowered to its cgroup's CPU quota rounded up (cgroup v2 cpu.max, or v1 cpu.cfs_quota_us, of its
// cgroup and each one above it: Kubernetes' CPU limits, docker --cpus); at least 1.
unsigned available_cpus();
// The affinity mask's CPUs alone (hardware_concurrency where the mask cannot be read), at least 1.
unsigned affinity_cpus();

// The threads for parallel work: `requested` (--threads N) where given, else available_cpus().
unsigned worker_threads(std::optional<int> requested);

// The CPUs a cgroup's quota allows, rounded up: cgroup v2's cpu.max text ("200000 100000": 2; "max 100000": no
// limit, nothing), or v1's quota and period in microseconds (a quota of -1: no limit). Nothing for text that says
// no limit or cannot be read.
std::optional<unsigned> cpus_from_cpu_max(std::string_view cpu_max);
std::optional<unsigned> cpus_from_cfs_quota(long long quota_us, long long period_us);

}  // namespace glint
