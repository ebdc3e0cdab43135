#include "renderer/base/errors.h"

#include <cstdio>
#include <cstdlib>

namespace glint {
namespace {
std::string compose(const std::string& file, const std::string& path, const std::string& message) {
  std::string out;
  for (const std::string* part : {&file, &path}) {
    if (!part->empty()) out += *part + ": ";
  }
  return out + message;
}
}  // namespace

Error::Error(ExitCode code, std::string file, std::string path, std::string message, std::string hint)
    : std::runtime_error(compose(file, path, message)),
      code_(code),
      file_(std::move(file)),
      path_(std::move(path)),
      message_(std::move(message)),
      hint_(std::move(hint)) {}

std::string message_with_file(const Error& error) {
  return error.file().empty() ? error.message() : error.file() + ": " + error.message();
}

void check_failed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "glint: internal error: check failed: %s at %s:%d\n", expression, file, line);
  std::abort();
}

}  // namespace glint
