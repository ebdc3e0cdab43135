#include "renderer/base/file_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <system_error>
#include <utility>

#include "renderer/base/errors.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string system_reason(int error) {
  return std::generic_category().message(error);
}

// An open descriptor of a regular file, closed when it goes; `why` says why there is none.
struct OpenedFile {
  OpenedFile() = default;
  OpenedFile(const OpenedFile&) = delete;
  OpenedFile& operator=(const OpenedFile&) = delete;
  OpenedFile(OpenedFile&& other) noexcept
      : descriptor(std::exchange(other.descriptor, -1)), size(other.size), why(std::move(other.why)) {}
  OpenedFile& operator=(OpenedFile&&) = delete;
  ~OpenedFile() {
    if (descriptor >= 0) ::close(descriptor);
  }

  int descriptor = -1;
  std::uintmax_t size = 0;  // as fstat says: 0 for the files of /proc
  std::string why;
};

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "it is a directory";
  if (S_ISFIFO(mode)) return "it is not a regular file (a FIFO)";
  if (S_ISSOCK(mode)) return "it is not a regular file (a socket)";
  if (S_ISCHR(mode)) return "it is not a regular file (a character device)";
  if (S_ISBLK(mode)) return "it is not a regular file (a block device)";
  return "it is not a regular file";
}

// O_NONBLOCK: opening a FIFO for reading blocks until a writer comes, and a FIFO is refused anyway; on a regular
// file the flag changes nothing. O_NOCTTY: a terminal named as a texture must not become glint's.
OpenedFile open_regular_file(const fs::path& path) {
  OpenedFile opened;
  opened.descriptor = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (opened.descriptor < 0) {
    // EISDIR only where O_RDONLY opens of folders fail; everywhere else a folder opens and fstat names it.
    opened.why = errno == EISDIR ? "it is a directory" : system_reason(errno);
    return opened;
  }
  struct stat status {};
  if (::fstat(opened.descriptor, &status) != 0) {
    opened.why = system_reason(errno);
  } else if (!S_ISREG(status.st_mode)) {
    opened.why = kind_of(status.st_mode);
  } else {
    opened.size = static_cast<std::uintmax_t>(status.st_size);
  }
  if (!opened.why.empty()) {
    ::close(opened.descriptor);
    opened.descriptor = -1;
  }
  return opened;
}

class DiskFiles final : public FileSource {
 public:
  bool on_disk() const override { return true; }

  std::optional<std::uintmax_t> regular_file_size(const fs::path& path) const override {
    const OpenedFile opened = open_regular_file(path);
    if (!opened.why.empty()) return std::nullopt;
    return opened.size;
  }

  std::vector<unsigned char> read(const fs::path& path, const std::string& display_name,
                                  std::size_t limit) const override {
    return read_regular_file(path, display_name, limit);
  }

  std::optional<fs::path> resolved(const fs::path& path) const override {
    // Absolute first: weakly_canonical leaves a relative path that does not exist relative, and a relative path
    // cannot be compared with the resolved folder it should lie in.
    std::error_code error;
    const fs::path absolute = fs::absolute(path, error);
    if (error) return std::nullopt;
    fs::path real = fs::weakly_canonical(absolute, error);
    if (error) return std::nullopt;
    return real;
  }
};

}  // namespace

const FileSource& disk_files() {
  static const DiskFiles files;
  return files;
}

std::optional<std::string> not_a_readable_regular_file(const fs::path& path) {
  OpenedFile opened = open_regular_file(path);
  if (opened.why.empty()) return std::nullopt;
  return std::move(opened.why);
}

std::vector<unsigned char> read_regular_file(const fs::path& path, const std::string& display_name, std::size_t limit) {
  const auto cannot_read = [&](const std::string& why) { return InputError(display_name, "", "cannot read: " + why); };
  const OpenedFile opened = open_regular_file(path);
  if (!opened.why.empty()) throw cannot_read(opened.why);
  // The size fstat gave is where the reading starts, not a promise: a file under /proc says 0 and has more, a file
  // being truncated has less. Reading goes on until read() says the end (or `limit` is reached), 64 KiB at a time
  // past what fstat said.
  constexpr std::size_t step = std::size_t{64} << 10;
  const auto expected = static_cast<std::size_t>(std::min<std::uintmax_t>(opened.size, limit));
  std::vector<unsigned char> bytes;
  bytes.reserve(limit - expected < step ? limit : expected + step);  // the end-of-file read moves nothing
  bytes.resize(expected);
  std::size_t filled = 0;
  for (;;) {
    if (filled == bytes.size()) {
      if (filled == limit) break;
      bytes.resize(limit - filled < step ? limit : filled + step);
    }
    const ssize_t got = ::read(opened.descriptor, bytes.data() + filled, bytes.size() - filled);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw cannot_read(system_reason(errno));
    }
    if (got == 0) break;
    filled += static_cast<std::size_t>(got);
  }
  bytes.resize(filled);
  return bytes;
}

InMemoryFolder::InMemoryFolder(const fs::path& root) : root_(root.lexically_normal()) {
  GLINT_CHECK(root_.is_absolute());
}

fs::path InMemoryFolder::key(const fs::path& path) const {
  return (root_ / path).lexically_normal();
}

bool InMemoryFolder::is_folder(const fs::path& folder) const {
  const auto below = files_.upper_bound(folder);
  if (below == files_.end()) return false;
  const fs::path inside = below->first.lexically_relative(folder);
  return !inside.empty() && *inside.begin() != "..";
}

void InMemoryFolder::add(const fs::path& name, std::vector<unsigned char> bytes) {
  const fs::path at = key(name);
  const fs::path inside = at.lexically_relative(root_);
  GLINT_CHECK(!inside.empty() && *inside.begin() != ".." && inside != ".");
  files_[at] = std::move(bytes);
}

std::optional<std::uintmax_t> InMemoryFolder::regular_file_size(const fs::path& path) const {
  const auto found = files_.find(key(path));
  if (found == files_.end()) return std::nullopt;
  return found->second.size();
}

std::vector<unsigned char> InMemoryFolder::read(const fs::path& path, const std::string& display_name,
                                                std::size_t limit) const {
  const fs::path at = key(path);
  const auto found = files_.find(at);
  if (found == files_.end()) {
    throw InputError(
        display_name, "",
        std::string("cannot read: ") + (is_folder(at) ? "it is a directory" : std::generic_category().message(ENOENT)));
  }
  const std::vector<unsigned char>& bytes = found->second;
  return {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(std::min(bytes.size(), limit))};
}

std::optional<fs::path> InMemoryFolder::resolved(const fs::path& path) const {
  return key(path);
}

}  // namespace glint
