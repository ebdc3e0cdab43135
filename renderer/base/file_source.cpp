#include "renderer/base/file_source.h"

#include <fcntl.h>
#include <linux/openat2.h>
#include <sys/stat.h>
#include <sys/syscall.h>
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
  OpenedFile& operator=(OpenedFile&& other) noexcept {
    if (this != &other) {
      if (descriptor >= 0) ::close(descriptor);
      descriptor = std::exchange(other.descriptor, -1);
      size = other.size;
      why = std::move(other.why);
    }
    return *this;
  }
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

// Checks a descriptor just opened (or -1, with errno saying why) as a regular file, with fstat on the descriptor
// itself, so that what was checked is what will be read.
OpenedFile checked(int descriptor) {
  OpenedFile opened;
  opened.descriptor = descriptor;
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

// O_NONBLOCK: opening a FIFO for reading blocks until a writer comes, and a FIFO is refused anyway; on a regular
// file the flag changes nothing. O_NOCTTY: a terminal named as a texture must not become glint's.
constexpr int read_flags = O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC;

OpenedFile open_regular_file(const fs::path& path) {
  return checked(::open(path.c_str(), read_flags));
}

// The first `limit` bytes of an opened regular file. The size fstat gave is where the reading starts, not a
// promise: a file under /proc says 0 and has more, a file being truncated has less. Reading goes on until read()
// says the end (or `limit` is reached), 64 KiB at a time past what fstat said.
std::vector<unsigned char> read_opened(const OpenedFile& opened, std::size_t limit, const std::string& display_name) {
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
      throw InputError(display_name, "", "cannot read: " + system_reason(errno));
    }
    if (got == 0) break;
    filled += static_cast<std::size_t>(got);
  }
  bytes.resize(filled);
  return bytes;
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
  const OpenedFile opened = open_regular_file(path);
  if (!opened.why.empty()) throw InputError(display_name, "", "cannot read: " + opened.why);
  return read_opened(opened, limit, display_name);
}

std::string read_failure_reason(const InputError& error) {
  constexpr std::string_view prefix = "cannot read: ";
  const std::string_view message = error.message();
  return std::string(message.substr(message.starts_with(prefix) ? prefix.size() : 0));
}

namespace file_source_detail {

namespace {

int open_beneath_with(int folder_descriptor, const fs::path& relative, int& error, bool walk, int final_flags) {
  if (!walk) {
    open_how how{};
    how.flags = static_cast<std::uint64_t>(final_flags);
    how.resolve = RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS;
    // EAGAIN: a rename elsewhere in the filesystem raced the lookup, which the kernel will not vouch for; a few tries.
    for (int attempt = 0; attempt < 8; ++attempt) {
      const auto descriptor =
          static_cast<int>(::syscall(SYS_openat2, folder_descriptor, relative.c_str(), &how, sizeof how));
      if (descriptor >= 0) return descriptor;
      error = errno;
      if (error != EAGAIN && error != EINTR) break;
    }
    // ENOSYS: no openat2 (Linux before 5.6); EPERM: a seccomp filter that refuses calls it does not know.
    if (error != ENOSYS && error != EPERM) return -1;
  }
  // Component by component from the held folder, refusing every symbolic link: without openat2 there is no way
  // to follow one and know, atomically, that it stayed inside.
  std::vector<fs::path> parts;
  for (const fs::path& part : relative) {
    if (part.empty() || part == ".") continue;
    if (part == "..") {
      error = EXDEV;
      return -1;
    }
    parts.push_back(part);
  }
  if (parts.empty()) {
    error = EISDIR;
    return -1;
  }
  int at = folder_descriptor;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    const int flags = last ? final_flags | O_NOFOLLOW : O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC;
    const int next = ::openat(at, parts[i].c_str(), flags);
    error = errno;
    // O_NOFOLLOW on a link: ELOOP for the file, ENOTDIR for a folder on the way (O_PATH opens the link itself).
    struct stat status {};
    if (next < 0 && (error == ELOOP || error == ENOTDIR) &&
        ::fstatat(at, parts[i].c_str(), &status, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(status.st_mode)) {
      error = ENOLINK;  // glint's own meaning: a link the walk will not follow
    }
    if (at != folder_descriptor) ::close(at);
    if (next < 0) return -1;
    at = next;
  }
  return at;
}

}  // namespace

int open_beneath(int folder_descriptor, const fs::path& relative, int& error, bool walk) {
  return open_beneath_with(folder_descriptor, relative, error, walk, read_flags);
}

int open_folder_beneath(int folder_descriptor, const fs::path& relative, int& error, bool walk) {
  if (relative.empty() || relative == ".") {
    const int descriptor = ::fcntl(folder_descriptor, F_DUPFD_CLOEXEC, 0);
    if (descriptor < 0) error = errno;
    return descriptor;
  }
  return open_beneath_with(folder_descriptor, relative, error, walk, O_PATH | O_DIRECTORY | O_CLOEXEC);
}

OpenedBeneath open_path_beneath(int folder_descriptor, const fs::path& folder, const fs::path& path,
                                const Resolver& resolve, bool as_folder) {
  const auto inside = [](const fs::path& relative) {
    return !relative.empty() && *relative.begin() != ".." && !relative.is_absolute();
  };
  const auto resolved_relative = [&]() -> fs::path {
    const std::optional<fs::path> real = resolve(path), real_folder = resolve(folder);
    return real && real_folder ? real->lexically_relative(*real_folder) : fs::path();
  };
  const auto open = [&](const fs::path& relative, int& error) {
    return as_folder ? open_folder_beneath(folder_descriptor, relative, error)
                     : open_beneath(folder_descriptor, relative, error);
  };
  OpenedBeneath opened;
  fs::path relative = path.lexically_normal().lexically_relative(folder.lexically_normal());
  if (!inside(relative)) relative = resolved_relative();
  if (!inside(relative)) {
    opened.outside = true;
    return opened;
  }
  opened.descriptor = open(relative, opened.error);
  if (opened.descriptor < 0 && opened.error == EXDEV) {
    const fs::path again = resolved_relative();
    if (inside(again) && again != relative) opened.descriptor = open(again, opened.error);
  }
  return opened;
}

std::string why_not_beneath(int error) {
  if (error == EXDEV) return "a symbolic link on its path leads out of the folder";
  if (error == ENOLINK)
    return "it goes through a symbolic link, which this kernel (no openat2) cannot follow without leaving the folder";
  return system_reason(error);
}

}  // namespace file_source_detail

namespace {
// A glTF model named by a JSON scene is confined to its own folder, not the scene's: its ConfinedFiles reads from
// what the scene's reads from.
const FileSource& underneath(const FileSource& files) {
  const auto* confined = dynamic_cast<const ConfinedFiles*>(&files);
  return confined ? confined->source() : files;
}
}  // namespace

ConfinedFiles::ConfinedFiles(const FileSource& files, const fs::path& folder, bool allow_external,
                             std::string folder_name)
    : files_(underneath(files)),
      folder_(folder.empty() ? fs::path(".") : folder.lexically_normal()),
      allow_external_(allow_external),
      folder_name_(std::move(folder_name)) {
  if (!files_.on_disk() || allow_external_) return;
  const auto* parent = dynamic_cast<const ConfinedFiles*>(&files);
  if (!parent || parent->allow_external_ || parent->folder_descriptor_ < 0) {
    folder_descriptor_ = ::open(folder_.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
    if (folder_descriptor_ < 0) folder_why_ = "cannot open " + folder_name_ + ": " + system_reason(errno);
    return;
  }
  // A glTF model's folder inside a JSON scene's, a scene's folder inside a batch's working folder: opened beneath the
  // held parent, so that the folder swapped for a link cannot lead out of it either.
  const file_source_detail::OpenedBeneath opened = file_source_detail::open_path_beneath(
      parent->folder_descriptor_, parent->folder_, folder_,
      [this](const fs::path& path) { return files_.resolved(path); }, true);
  folder_descriptor_ = opened.descriptor;
  if (opened.outside) {
    folder_why_ = "cannot open " + folder_name_ + ": it lies outside " + parent->folder_name_;
  } else if (folder_descriptor_ < 0) {
    folder_why_ = "cannot open " + folder_name_ + ": " + file_source_detail::why_not_beneath(opened.error);
  }
}

ConfinedFiles::~ConfinedFiles() {
  if (folder_descriptor_ >= 0) ::close(folder_descriptor_);
}

ConfinedFiles::Kept ConfinedFiles::open_and_read(const fs::path& path) const {
  Kept kept;
  if (!files_.on_disk()) {
    try {
      kept.bytes = files_.read(path, path.string());
    } catch (const InputError& error) {
      kept.why = read_failure_reason(error);
    }
    kept.size = kept.bytes.size();
    return kept;
  }
  OpenedFile opened;
  if (allow_external_) {
    opened = open_regular_file(path);  // no confinement: by its name, links followed wherever they lead
  } else {
    const file_source_detail::OpenedBeneath beneath = file_source_detail::open_path_beneath(
        folder_descriptor_, folder_, path, [this](const fs::path& at) { return files_.resolved(at); }, false);
    if (beneath.outside) {
      kept.why = "it lies outside " + folder_name_;
      return kept;
    }
    if (folder_descriptor_ < 0) {
      kept.why = folder_why_;
      return kept;
    }
    if (beneath.descriptor < 0) {
      kept.why = file_source_detail::why_not_beneath(beneath.error);
      return kept;
    }
    opened = checked(beneath.descriptor);
  }
  if (!opened.why.empty()) {
    kept.why = opened.why;
    return kept;
  }
  try {
    kept.bytes = read_opened(opened, std::numeric_limits<std::size_t>::max(), path.string());
  } catch (const InputError& error) {
    kept.why = read_failure_reason(error);
  }
  kept.size = kept.bytes.size();
  return kept;
}

ConfinedFiles::Kept& ConfinedFiles::kept(const fs::path& path, bool bytes_needed) const {
  const fs::path key = path.lexically_normal();
  auto found = kept_.find(key);
  if (found == kept_.end()) return kept_.emplace(key, open_and_read(key)).first->second;
  if (bytes_needed && found->second.taken) found->second = open_and_read(key);
  return found->second;
}

std::optional<std::uintmax_t> ConfinedFiles::regular_file_size(const fs::path& path) const {
  const std::lock_guard lock(mutex_);
  const Kept& file = kept(path, false);
  if (!file.why.empty()) return std::nullopt;
  return file.size;
}

std::vector<unsigned char> ConfinedFiles::read(const fs::path& path, const std::string& display_name,
                                               std::size_t limit) const {
  const std::lock_guard lock(mutex_);
  Kept& file = kept(path, true);
  if (!file.why.empty()) throw InputError(display_name, "", "cannot read: " + file.why);
  if (limit == std::numeric_limits<std::size_t>::max()) {
    file.taken = true;
    return std::move(file.bytes);
  }
  return {file.bytes.begin(), file.bytes.begin() + static_cast<std::ptrdiff_t>(std::min(limit, file.bytes.size()))};
}

std::optional<fs::path> ConfinedFiles::resolved(const fs::path& path) const {
  return files_.resolved(path);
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
