#include "cli/memory.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace glint::cli {
namespace {

constexpr const char* tunable = "glibc.malloc.hugetlb";

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

// "always [madvise] never": huge pages on request (madvise) or for everything, unless "never" is chosen.
bool kernel_offers_huge_pages() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(in, modes)) return false;
  return modes.find("[never]") == std::string::npos;
}

}  // namespace

void reexec_with_huge_pages(char** argv) {
  const std::string tunables = environment("GLIBC_TUNABLES");
  if (tunables.find(tunable) != std::string::npos || environment("GLINT_HUGE_PAGES") == "0") return;
  if (!kernel_offers_huge_pages()) return;
  const std::string extended = (tunables.empty() ? "" : tunables + ":") + tunable + "=1";
  if (setenv("GLIBC_TUNABLES", extended.c_str(), 1) != 0) return;
  // The executable's own path rather than /proc/self/exe, which the kernel would name the process after: ps,
  // top and perf would show "exe" instead of "glint".
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) execv(self.c_str(), argv);
  execv("/proc/self/exe", argv);
  // Exec failed (no /proc, say): run on as this process, and say so to nothing that inherits the environment.
  if (tunables.empty()) {
    unsetenv("GLIBC_TUNABLES");
  } else {
    setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  }
}

bool malloc_huge_pages() {
  const std::string tunables = environment("GLIBC_TUNABLES");
  const std::size_t at = tunables.find(std::string(tunable) + "=");
  return at != std::string::npos && tunables.compare(at + std::string(tunable).size() + 1, 1, "0") != 0;
}

MemoryReport memory_report() {
  MemoryReport report;
  report.malloc_huge_pages = malloc_huge_pages();
  // "VmHWM:   123456 kB" and "AnonHugePages:   2048 kB": the number after the key.
  const auto read_kb = [](const char* file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(key, 0) == 0) return std::strtol(line.c_str() + key.size(), nullptr, 10);
    }
    return -1L;
  };
  report.peak_rss_kb = read_kb("/proc/self/status", "VmHWM:");
  report.anon_huge_pages_kb = read_kb("/proc/self/smaps_rollup", "AnonHugePages:");
  return report;
}

}  // namespace glint::cli
