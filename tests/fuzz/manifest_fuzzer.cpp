// libFuzzer target: a stranger's bytes as a glint batch manifest (JSON lines), parsed whole as glint batch checks
// it before anything renders (parse_manifest: every line a job, its options, its output templates). Either glint's
// own error, or jobs that each write at least one output.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "renderer/base/errors.h"
#include "renderer/batch/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    for (const glint::BatchJob& job : glint::parse_manifest(in, "fuzz.jsonl")) {
      if (job.outputs.empty()) {
        std::fprintf(stderr, "fuzz invariant violated: a job without outputs\n");
        std::abort();
      }
    }
  } catch (const glint::Error&) {
  }
  return 0;
}
