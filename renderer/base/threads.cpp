#include "renderer/base/threads.h"

#include <sched.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace glint {
namespace {

std::optional<std::string> first_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  return line;
}

std::optional<long long> whole_number(std::string_view text) {
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// The lowest quota of the process's cgroup and those above it: a limit set on a parent holds for its children.
std::optional<unsigned> cgroup_quota_cpus() {
  std::ifstream memberships("/proc/self/cgroup");
  std::optional<unsigned> lowest;
  const auto lower = [&lowest](std::optional<unsigned> cpus) {
    if (cpus && (!lowest || *cpus < *lowest)) lowest = cpus;
  };
  for (std::string line; std::getline(memberships, line);) {
    // "0::/path" is cgroup v2; "N:cpu,cpuacct:/path" a v1 hierarchy with the cpu controller.
    const std::size_t first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    std::filesystem::path group = line.substr(second + 1);
    const bool v2 = line.substr(0, first) == "0" && controllers.empty();
    std::stringstream list(controllers);
    bool has_cpu = false;
    for (std::string controller; std::getline(list, controller, ',');) has_cpu = has_cpu || controller == "cpu";
    if (!v2 && !has_cpu) continue;
    const std::filesystem::path root = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/cpu";
    for (;; group = group.parent_path()) {
      const std::filesystem::path folder = root / group.relative_path();
      if (v2) {
        if (auto text = first_line(folder / "cpu.max")) lower(cpus_from_cpu_max(*text));
      } else {
        const auto quota = first_line(folder / "cpu.cfs_quota_us");
        const auto period = first_line(folder / "cpu.cfs_period_us");
        const auto quota_us = quota ? whole_number(*quota) : std::nullopt;
        const auto period_us = period ? whole_number(*period) : std::nullopt;
        if (quota_us && period_us) lower(cpus_from_cfs_quota(*quota_us, *period_us));
      }
      if (group == group.parent_path() || group.relative_path().empty()) break;
    }
  }
  return lowest;
}

}  // namespace

std::optional<unsigned> cpus_from_cfs_quota(long long quota_us, long long period_us) {
  if (quota_us <= 0 || period_us <= 0) return std::nullopt;
  return static_cast<unsigned>(std::max(1LL, (quota_us + period_us - 1) / period_us));
}

std::optional<unsigned> cpus_from_cpu_max(std::string_view cpu_max) {
  const std::size_t blank = cpu_max.find(' ');
  if (blank == std::string_view::npos) return std::nullopt;
  const std::string_view quota = cpu_max.substr(0, blank);
  std::string_view period = cpu_max.substr(blank + 1);
  while (!period.empty() && (period.back() == '\n' || period.back() == ' ')) period.remove_suffix(1);
  if (quota == "max") return std::nullopt;
  const auto quota_us = whole_number(quota), period_us = whole_number(period);
  if (!quota_us || !period_us) return std::nullopt;
  return cpus_from_cfs_quota(*quota_us, *period_us);
}

unsigned affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max(1, CPU_COUNT(&set)));
}

unsigned available_cpus() {
  // Read once: neither the mask nor the quota of a render changes while it runs, and each job asks again.
  static const unsigned cpus = [] {
    const unsigned affinity = affinity_cpus();
    const std::optional<unsigned> quota = cgroup_quota_cpus();
    return quota ? std::min(affinity, *quota) : affinity;
  }();
  return cpus;
}

unsigned worker_threads(std::optional<int> requested) {
  if (requested && *requested > 0) return static_cast<unsigned>(*requested);
  return available_cpus();
}

}  // namespace glint
