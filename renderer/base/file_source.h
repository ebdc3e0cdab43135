#pragma once
// Where the loaders read a scene's files from (docs/robustness.md, "Bad and hostile files"): the filesystem for glint's
// commands, or a folder held in memory, through the same calls. The fuzz targets load from an in-memory folder, so
// a fuzzed glTF file reaches every check the loaders make on what they read (sizes, confinement, image headers)
// without touching the disk, and a test can build a scene's folder without writing one.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace glint {

struct InputError;

class FileSource {
 public:
  virtual ~FileSource() = default;

  // Whether paths read from here can be read again later from the filesystem: a Scene names its textures by path
  // and the renderer decodes them from disk, so a loader reading from elsewhere keeps a texture's bytes instead.
  virtual bool on_disk() const = 0;

  // The size of the regular file at `path`; nullopt when there is none (missing, a directory, unreadable).
  virtual std::optional<std::uintmax_t> regular_file_size(const std::filesystem::path& path) const = 0;

  // The first `limit` bytes of the file (all of it by default). InputError(display_name, "", "cannot read: WHY")
  // when it cannot be read, with the system's reason.
  virtual std::vector<unsigned char> read(const std::filesystem::path& path, const std::string& display_name,
                                          std::size_t limit = std::numeric_limits<std::size_t>::max()) const = 0;

  // `path` with its symbolic links followed and made absolute, as std::filesystem::weakly_canonical gives it;
  // nullopt when it cannot be resolved (a loop of links, a folder that cannot be searched).
  virtual std::optional<std::filesystem::path> resolved(const std::filesystem::path& path) const = 0;
};

// The filesystem, as the process sees it.
const FileSource& disk_files();

// Why the file at `path` cannot be read as a regular file, or nullopt when it can (docs/robustness.md, "Bad and hostile
// files"): it is opened once without blocking, so a FIFO with no writer cannot hang glint, and the descriptor itself is
// checked with fstat, so what was checked is what would be read. The reason is "it is a directory", "it is not a
// regular file (a FIFO)" or the system's ("No such file or directory").
std::optional<std::string> not_a_readable_regular_file(const std::filesystem::path& path);

// The first `limit` bytes of the regular file at `path` (all of it by default), opened and checked as
// not_a_readable_regular_file does, read with every error named: InputError(display_name, "", "cannot read: WHY").
// Never trusts the size fstat reports (files under /proc say 0), and a read error ("Input/output error") is named.
std::vector<unsigned char> read_regular_file(const std::filesystem::path& path, const std::string& display_name,
                                             std::size_t limit = std::numeric_limits<std::size_t>::max());

// The files one scene (or one glTF model) names, read beneath the folder they are confined to (docs/robustness.md, "Bad
// and hostile files"). The folder is opened once, when this is made, and held; each file is opened relative to that
// descriptor with openat2(RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS), so no symbolic link, however it changes while
// glint runs, leads out of it (a link that stays inside is followed). Where the kernel has no openat2 (before Linux
// 5.6, or a seccomp filter that hides it) the path is walked a component at a time with O_NOFOLLOW, and then no link
// is followed at all. A file is opened once for its checks and its first whole read: its size, a prefix and then
// the whole of it come from the same open, and its bytes, not its name, go on to the decoders (on_disk() is false,
// so loaders keep them in the Scene). With --allow-external, files outside the folder are opened by their names.
// Over a source that is not on disk (an InMemoryFolder) it only keeps that source's answers.
class ConfinedFiles final : public FileSource {
 public:
  // `folder_name` is how messages call the folder ("the scene's folder").
  ConfinedFiles(const FileSource& files, const std::filesystem::path& folder, bool allow_external,
                std::string folder_name = "the scene's folder");
  ConfinedFiles(const ConfinedFiles&) = delete;
  ConfinedFiles& operator=(const ConfinedFiles&) = delete;
  ~ConfinedFiles() override;

  const FileSource& source() const { return files_; }  // where the files are read from

  bool on_disk() const override { return false; }
  std::optional<std::uintmax_t> regular_file_size(const std::filesystem::path& path) const override;
  // A whole read hands over the bytes kept since the file was opened; a second whole read of the same path opens
  // it again, beneath the folder as the first time.
  std::vector<unsigned char> read(const std::filesystem::path& path, const std::string& display_name,
                                  std::size_t limit = std::numeric_limits<std::size_t>::max()) const override;
  std::optional<std::filesystem::path> resolved(const std::filesystem::path& path) const override;

 private:
  struct Kept {
    std::vector<unsigned char> bytes;
    std::uintmax_t size = 0;
    std::string why;     // why it cannot be read; empty when it can
    bool taken = false;  // the bytes went to a whole read
  };
  Kept& kept(const std::filesystem::path& path, bool bytes_needed) const;  // under mutex_
  Kept open_and_read(const std::filesystem::path& path) const;

  const FileSource& files_;
  std::filesystem::path folder_;
  bool allow_external_;
  std::string folder_name_;
  int folder_descriptor_ = -1;
  std::string folder_why_;  // why the folder could not be opened
  mutable std::mutex mutex_;
  mutable std::map<std::filesystem::path, Kept> kept_;
};

// Why a FileSource::read failed, without the "cannot read: " its message starts with, for a message of the caller's
// own ("cannot open textures/wood.png: it is not a regular file (a FIFO)").
std::string read_failure_reason(const InputError& error);

namespace file_source_detail {
// A descriptor of `relative` beneath the folder `folder_descriptor`, opened for reading without blocking, with no
// symbolic link followed out of the folder; -1 with `error` set when it cannot be (EXDEV: a link or ".." leads out;
// ENOLINK: the walk met a link, which it never follows). `walk` forces the O_NOFOLLOW walk that stands in for openat2
// where the kernel lacks it (tests use it).
int open_beneath(int folder_descriptor, const std::filesystem::path& relative, int& error, bool walk = false);
// The same for a folder (O_PATH | O_DIRECTORY), to be held: an output folder, a glTF model's folder inside a scene's.
// "." or an empty path is the folder itself, duplicated.
int open_folder_beneath(int folder_descriptor, const std::filesystem::path& relative, int& error, bool walk = false);
// The reason a message gives for open_beneath's `error`.
std::string why_not_beneath(int error);

// `path` opened beneath the held `folder_descriptor` of `folder` (as a folder to hold, or a file to read): relative to
// the folder lexically, else as both resolve now through `resolve` (an absolute path through a link to the folder).
// RESOLVE_BENEATH refuses every absolute link, even one that names a file inside, so a refusal (EXDEV) is retried
// once by the path as it resolves now; a link changed in between is refused the same way. `outside`: the path lies
// outside the folder either way, and nothing was opened.
struct OpenedBeneath {
  int descriptor = -1;
  int error = 0;
  bool outside = false;
};
using Resolver = std::function<std::optional<std::filesystem::path>(const std::filesystem::path&)>;
OpenedBeneath open_path_beneath(int folder_descriptor, const std::filesystem::path& folder,
                                const std::filesystem::path& path, const Resolver& resolve, bool as_folder);
}  // namespace file_source_detail

// Files held in memory under an absolute root, as if that folder held them; a relative path starts at the root.
// There are no symbolic links and no folders of their own: a folder exists where a file lies under it.
class InMemoryFolder final : public FileSource {
 public:
  explicit InMemoryFolder(const std::filesystem::path& root);

  // Adds or replaces the file at `name` (relative to the root, or absolute inside it).
  void add(const std::filesystem::path& name, std::vector<unsigned char> bytes);

  const std::filesystem::path& root() const { return root_; }

  bool on_disk() const override { return false; }
  std::optional<std::uintmax_t> regular_file_size(const std::filesystem::path& path) const override;
  std::vector<unsigned char> read(const std::filesystem::path& path, const std::string& display_name,
                                  std::size_t limit = std::numeric_limits<std::size_t>::max()) const override;
  std::optional<std::filesystem::path> resolved(const std::filesystem::path& path) const override;

 private:
  std::filesystem::path key(const std::filesystem::path& path) const;
  bool is_folder(const std::filesystem::path& key) const;

  std::filesystem::path root_;
  std::map<std::filesystem::path, std::vector<unsigned char>> files_;
};

}  // namespace glint
