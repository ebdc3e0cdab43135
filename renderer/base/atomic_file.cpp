#include "renderer/base/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <ctime>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <system_error>

#include "renderer/base/errors.h"
#include "renderer/base/file_source.h"

namespace glint {
namespace {
namespace fs = std::filesystem;

constexpr std::string_view temporary_marker = ".glint-";
constexpr std::size_t random_suffix_length = 6;

std::string errno_message(int error) {
  return std::error_code(error, std::generic_category()).message();
}

std::string random_suffix(std::mt19937& generator) {
  static constexpr std::string_view alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::string suffix;
  for (std::size_t i = 0; i < random_suffix_length; ++i) suffix += alphabet[pick(generator)];
  return suffix;
}

// The output each held temporary's descriptor stands for, for final_path_for: writers are handed the temporary as
// "/proc/self/fd/N" and name the output the user asked for in their errors.
// Also what an interrupted command removes (abandon_unfinished_outputs): every temporary not yet renamed into place.
struct HeldFolders {
  struct Held {
    fs::path final_path;
    int folder = -1;             // the held output folder
    std::string temporary_name;  // in that folder
  };
  std::mutex mutex;
  std::map<int, Held> outputs;  // the temporary's descriptor -> what it stands for
};

HeldFolders& held_folders() {
  static HeldFolders held;
  return held;
}

constexpr std::string_view descriptor_folder = "/proc/self/fd/";

// Whether a path through /proc/self/fd reaches a held file here: true where /proc is mounted, as on any Linux that
// runs glint; where it is not, writers are given the temporary's name in its folder.
bool descriptor_paths_work() {
  static const bool work = ::access("/proc/self/fd", X_OK) == 0;
  return work;
}

// The output folder `folder`, opened to be held: beneath `root` with no symbolic link followed out of it when
// confined, by its name otherwise. -1 with `why` set when it cannot be.
// The folders of `relative` that do not exist yet made beneath the held `root_descriptor`, one component at a time,
// each opened beneath the one before (no link followed out), and the last returned opened; -1 with `error` set.
int create_folders_beneath(int root_descriptor, const fs::path& relative, int& error) {
  int at = ::fcntl(root_descriptor, F_DUPFD_CLOEXEC, 0);
  if (at < 0) {
    error = errno;
    return -1;
  }
  for (const fs::path& part : relative) {
    if (part.empty() || part == ".") continue;
    int next = file_source_detail::open_folder_beneath(at, part, error);
    if (next < 0 && error == ENOENT) {
      // EEXIST: another writer made it first, which is as good.
      if (::mkdirat(at, part.c_str(), 0777) != 0 && errno != EEXIST) {
        error = errno;
        ::close(at);
        return -1;
      }
      next = file_source_detail::open_folder_beneath(at, part, error);
    }
    ::close(at);
    if (next < 0) return -1;
    at = next;
  }
  return at;
}

// The output folder `folder`, opened to be held, and made first where it does not exist (as Blender's `-o //out/`
// and batch tools do; docs/cli.md, "Output files"): beneath `root` with no symbolic link followed out of it when
// confined, by its name otherwise. -1 with `why` set when it cannot be.
int open_output_folder(const fs::path& folder, const std::optional<fs::path>& root, std::string& why) {
  constexpr int flags = O_PATH | O_DIRECTORY | O_CLOEXEC;
  if (!root) {
    int descriptor = ::open(folder.c_str(), flags);
    if (descriptor < 0 && errno == ENOENT) {
      std::error_code error;
      fs::create_directories(folder, error);
      if (error) {
        why = "cannot make the folder " + folder.string() + ": " + errno_message(error.value());
        return -1;
      }
      descriptor = ::open(folder.c_str(), flags);
    }
    if (descriptor < 0) why = errno_message(errno);
    return descriptor;
  }
  const fs::path base = root->empty() ? fs::path(".") : root->lexically_normal();
  const int root_descriptor = ::open(base.c_str(), flags);
  if (root_descriptor < 0) {
    why = errno_message(errno);
    return -1;
  }
  const auto resolve = [](const fs::path& path) { return disk_files().resolved(path); };
  file_source_detail::OpenedBeneath opened =
      file_source_detail::open_path_beneath(root_descriptor, base, folder, resolve, true);
  if (opened.descriptor < 0 && opened.error == ENOENT) {
    // Lexically inside (a folder that does not exist yet cannot be reached through a link): made beneath the root.
    const fs::path relative = folder.lexically_normal().lexically_relative(base);
    if (!relative.empty() && *relative.begin() != ".." && !relative.is_absolute())
      opened.descriptor = create_folders_beneath(root_descriptor, relative, opened.error);
  }
  ::close(root_descriptor);
  if (opened.outside) {
    why = "it lies outside the working folder";
  } else if (opened.descriptor < 0) {
    why = opened.error == EXDEV ? "a symbolic link on its path leads out of the working folder"
                                : file_source_detail::why_not_beneath(opened.error);
  }
  return opened.descriptor;
}

// Whether `name` is one of AtomicOutputs' temporaries: ".NAME.glint-XXXXXX.EXT".
bool is_temporary_name(std::string_view name) {
  if (name.size() < 1 + temporary_marker.size() + random_suffix_length || name.front() != '.') return false;
  const std::size_t marker = name.rfind(temporary_marker);
  if (marker == std::string_view::npos || marker == 0) return false;
  const std::size_t after_suffix = marker + temporary_marker.size() + random_suffix_length;
  return after_suffix <= name.size() && (after_suffix == name.size() || name[after_suffix] == '.');
}

// A temporary younger than this is left alone whatever its lock says: its writer may be between creating and locking
// it (glint locks at once; an older glint never did).
constexpr std::time_t stale_after_seconds = 10;

// The temporaries of writers that are gone (a kill -9, a power cut) in the held folder `folder`, removed once per
// folder and process before the first output is reserved there (docs/cli.md, "Interrupted commands"). Gone is proved by
// the kernel: the writer holds a lock on its temporary while it lives, and the lock is granted here only once no
// process holds the file open with it. Over NFS, flock is a whole-file lock its server arbitrates.
void remove_stale_temporaries(int folder) {
  struct stat folder_status {};
  if (::fstat(folder, &folder_status) != 0) return;
  {
    static std::mutex mutex;
    static std::set<std::pair<dev_t, ino_t>> swept;
    const std::lock_guard lock(mutex);
    if (!swept.emplace(folder_status.st_dev, folder_status.st_ino).second) return;
  }
  const int listing = ::openat(folder, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (listing < 0) return;
  DIR* entries = ::fdopendir(listing);
  if (entries == nullptr) {
    ::close(listing);
    return;
  }
  const std::time_t now = std::time(nullptr);
  while (const dirent* entry = ::readdir(entries)) {
    const std::string_view name = entry->d_name;
    if (!is_temporary_name(name)) continue;
    const int file = ::openat(folder, entry->d_name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (file < 0) continue;
    struct stat opened {
    }, named{};
    const bool stale = ::fstat(file, &opened) == 0 && S_ISREG(opened.st_mode) &&
                       now - opened.st_mtime >= stale_after_seconds && ::flock(file, LOCK_EX | LOCK_NB) == 0 &&
                       ::fstatat(folder, entry->d_name, &named, AT_SYMLINK_NOFOLLOW) == 0 &&
                       named.st_dev == opened.st_dev && named.st_ino == opened.st_ino;
    if (stale) ::unlinkat(folder, entry->d_name, 0);
    ::close(file);
  }
  ::closedir(entries);
}

}  // namespace

AtomicOutputs::~AtomicOutputs() {
  for (const Entry& entry : entries_) ::unlinkat(entry.folder, entry.temporary_name.c_str(), 0);
  release_folders();
}

void AtomicOutputs::release_folders() noexcept {
  HeldFolders& held = held_folders();
  const std::lock_guard lock(held.mutex);
  for (const Entry& entry : entries_) {
    held.outputs.erase(entry.file);
    ::close(entry.file);
    ::close(entry.folder);
  }
  entries_.clear();
}

fs::path AtomicOutputs::reserve(const fs::path& final_path, const std::optional<fs::path>& beneath) {
  // The last line of defence: every path from a file is refused with its JSON pointer before it gets here
  // (refuse_nul, renderer/base/file_confinement.h); a NUL would make the open below write another file.
  if (final_path.native().find('\0') != std::string::npos)
    throw OutputError(final_path.string(), "cannot write: the name holds a NUL byte");
  const fs::path folder_path = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
  const std::string final_name = final_path.filename().string();
  if (final_name.empty() || final_name == "." || final_name == "..")
    throw OutputError(final_path.string(), "cannot write: is a folder");

  // The folder is opened once and held: the temporary is made, written (through /proc/self/fd/N), renamed and
  // removed in that folder, whatever its name comes to mean meanwhile (docs/robustness.md, "Bad and hostile files").
  std::string why;
  const int folder = open_output_folder(folder_path, beneath, why);
  if (folder < 0) throw OutputError(final_path.string(), "cannot write: " + why);
  struct stat status {};
  if (::fstatat(folder, final_name.c_str(), &status, 0) == 0 && S_ISDIR(status.st_mode)) {
    ::close(folder);
    throw OutputError(final_path.string(), "cannot write: is a folder");
  }

  remove_stale_temporaries(folder);
  std::string stem = final_path.stem().string();
  const std::string extension = final_path.extension().string();
  // The temporary's name must fit wherever the final name fits (issue 29: a legal 242-255-byte name failed with
  // "File name too long"): the stem is shortened, at a UTF-8 character boundary, by what the marker and the random
  // suffix add. Messages still name the final path, which the registry keeps.
  const long name_max = ::fpathconf(folder, _PC_NAME_MAX);
  const std::size_t longest = name_max > 0 ? static_cast<std::size_t>(name_max) : 255;
  const std::size_t added = 1 + temporary_marker.size() + random_suffix_length + extension.size();
  if (added + stem.size() > longest) {
    stem.resize(longest > added ? longest - added : 0);
    while (!stem.empty() && (static_cast<unsigned char>(stem.back()) & 0xC0) == 0x80) stem.pop_back();
    if (!stem.empty() && static_cast<unsigned char>(stem.back()) >= 0xC0) stem.pop_back();  // a lead byte alone
    if (stem.empty()) stem = "~";  // ".glint-..." alone would not read as a temporary
  }
  // Not mkstemp: its files are mode 0600, and fixing that with fchmod means reading the umask, which can only
  // be done by changing it (racy in a threaded process). O_EXCL with 0666 lets the kernel apply the umask (and
  // a default ACL) exactly as for any new file.
  std::random_device entropy;
  std::mt19937 generator(entropy());
  constexpr int attempts = 100;
  int last_error = EEXIST;
  const std::string prefix = "." + stem + std::string(temporary_marker);
  for (int attempt = 0; attempt < attempts && last_error == EEXIST; ++attempt) {
    std::string name = prefix;
    name += random_suffix(generator);
    name += extension;
    // Made and registered in one step: an interrupt (abandon_unfinished_outputs) finds every temporary there is.
    HeldFolders& held = held_folders();
    const std::lock_guard lock(held.mutex);
    const int fd = ::openat(folder, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      // Locked while it lives: a later glint's sweep (remove_stale_temporaries) removes only temporaries whose writer
      // is gone, which the kernel proves by granting the lock. Where the filesystem has no locks, none is removed.
      ::flock(fd, LOCK_EX | LOCK_NB);
      // Held open: writers reopen the file itself through /proc/self/fd/N, never its name, so a link or another file
      // put in its place in the folder is neither written through nor (checked at commit) renamed into place.
      struct stat created {};
      ::fstat(fd, &created);
      fs::path written =
          descriptor_paths_work() ? fs::path(std::string(descriptor_folder) + std::to_string(fd)) : folder_path / name;
      try {
        held.outputs[fd] = HeldFolders::Held{final_path, folder, name};
        entries_.push_back({written, final_path, folder, fd, name, final_name, created.st_dev, created.st_ino});
      } catch (...) {
        ::unlinkat(folder, name.c_str(), 0);
        ::close(fd);
        ::close(folder);
        throw;
      }
      return written;
    }
    last_error = errno;
  }
  ::close(folder);
  throw OutputError(final_path.string(), "cannot write: " + errno_message(last_error));
}

fs::path AtomicOutputs::named_path(const fs::path& temporary) const {
  for (const Entry& entry : entries_) {
    if (entry.temporary == temporary) return entry.final_path.parent_path() / entry.temporary_name;
  }
  return temporary;
}

void AtomicOutputs::commit() {
  const auto fail = [this](std::size_t first_unrenamed, const fs::path& final_path, const std::string& why) {
    OutputError error(final_path.string(), why);  // before release_folders clears the entry it names
    for (std::size_t i = first_unrenamed; i < entries_.size(); ++i)
      ::unlinkat(entries_[i].folder, entries_[i].temporary_name.c_str(), 0);
    for (std::size_t i = 0; i < first_unrenamed; ++i) entries_[i].temporary_name.clear();
    release_folders();
    throw error;
  };

  // Check what can be checked before the first rename, so that a set fails as a whole where it can (a rename
  // failing half-way cannot be undone for the outputs already in place).
  for (const Entry& entry : entries_) {
    struct stat status {};
    if (::fstatat(entry.folder, entry.final_name.c_str(), &status, 0) == 0 && S_ISDIR(status.st_mode))
      fail(0, entry.final_path, "cannot write: is a folder");
    const std::string temporary = (entry.final_path.parent_path() / entry.temporary_name).string();
    if (::fstatat(entry.folder, entry.temporary_name.c_str(), &status, AT_SYMLINK_NOFOLLOW) != 0)
      fail(0, entry.final_path, "cannot write: the temporary file " + temporary + " has gone");
    // Another writer in the folder may not slip its own file, or a link, in under the temporary's name.
    if (!S_ISREG(status.st_mode) || status.st_dev != entry.device || status.st_ino != entry.inode)
      fail(0, entry.final_path, "cannot write: the temporary file " + temporary + " was replaced while it was written");
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& entry = entries_[i];
    int error = 0;
    {
      // Renamed and unregistered in one step: an interrupt removes a temporary or finds it in place, never both.
      HeldFolders& held = held_folders();
      const std::lock_guard lock(held.mutex);
      if (::renameat(entry.folder, entry.temporary_name.c_str(), entry.folder, entry.final_name.c_str()) == 0) {
        held.outputs.erase(entry.file);
      } else {
        error = errno;
      }
    }
    if (error != 0) fail(i, entry.final_path, "cannot move the finished file into place: " + errno_message(error));
  }
  release_folders();
}

std::string message_naming_output(std::string message, const fs::path& temporary) {
  const std::string path = temporary.string(), name = output_display_name(temporary);
  for (std::size_t at = message.find(path); !path.empty() && at != std::string::npos;
       at = message.find(path, at + name.size())) {
    message.replace(at, path.size(), name);
  }
  std::replace(message.begin(), message.end(), '\n', ' ');
  return message;
}

void write_whole_file(const fs::path& file, std::span<const unsigned char> bytes) {
  const auto fail = [&file](int error) {
    throw OutputError(output_display_name(file), "cannot write: " + errno_message(error));
  };
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail(errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t written = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      const int error = written < 0 ? errno : ENOSPC;
      ::close(fd);
      fail(error);
    }
    done += static_cast<std::size_t>(written);
  }
  if (::close(fd) != 0) fail(errno);
}

namespace {

// ".NAME.glint-XXXXXX.EXT" -> "NAME.EXT" in the same folder; any other path as it is.
fs::path final_path_by_name(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.size() < 1 + temporary_marker.size() + random_suffix_length || name.front() != '.') return file;
  const std::size_t marker = name.rfind(temporary_marker);
  if (marker == std::string::npos || marker == 0) return file;
  const std::size_t after_suffix = marker + temporary_marker.size() + random_suffix_length;
  if (after_suffix > name.size()) return file;
  const std::string extension = name.substr(after_suffix);
  if (!extension.empty() && extension.front() != '.') return file;
  return file.parent_path() / (name.substr(1, marker - 1) + extension);
}

}  // namespace

fs::path final_path_for(const fs::path& file) {
  const std::string& text = file.native();
  if (text.starts_with(descriptor_folder)) {
    int descriptor = -1;
    const char* digits = text.data() + descriptor_folder.size();
    const auto [end, error] = std::from_chars(digits, text.data() + text.size(), descriptor);
    if (error == std::errc() && end == text.data() + text.size()) {
      {
        HeldFolders& held = held_folders();
        const std::lock_guard lock(held.mutex);
        if (const auto found = held.outputs.find(descriptor); found != held.outputs.end())
          return found->second.final_path;
      }
      // Not reserved by this copy of glint's base (the OpenImageIO module links its own): the file the descriptor
      // holds, by the absolute name it has in its folder.
      std::error_code link_error;
      const fs::path held_file = fs::read_symlink(file, link_error);
      if (!link_error) return final_path_by_name(held_file);
    }
  }
  return final_path_by_name(file);
}

std::string output_display_name(const std::filesystem::path& file) {
  return final_path_for(file).string();
}

std::vector<fs::path> abandon_unfinished_outputs() {
  HeldFolders& held = held_folders();
  // Locked for good: no temporary is made or renamed after this, in any thread, before the process ends.
  held.mutex.lock();  // NOLINT(bugprone-unused-return-value): never unlocked, by design
  std::vector<fs::path> removed;
  for (const auto& [descriptor, output] : held.outputs) {
    if (::unlinkat(output.folder, output.temporary_name.c_str(), 0) == 0) removed.push_back(output.final_path);
  }
  return removed;
}

}  // namespace glint
