#pragma once
// Where the loaders read a scene's files from (README, "Bad and hostile files"): the filesystem for glint's
// commands, or a folder held in memory, through the same calls. The fuzz targets load from an in-memory folder, so
// a fuzzed glTF file reaches every check the loaders make on what they read (sizes, confinement, image headers)
// without touching the disk, and a test can build a scene's folder without writing one.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace glint {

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

// Why the file at `path` cannot be read as a regular file, or nullopt when it can (README, "Bad and hostile
// files"): it is opened once without blocking, so a FIFO with no writer cannot hang glint, and the descriptor itself
// is checked with fstat, so what was checked is what would be read. The reason is "it is a directory", "it is not a
// regular file (a FIFO)" or the system's ("No such file or directory").
std::optional<std::string> not_a_readable_regular_file(const std::filesystem::path& path);

// The first `limit` bytes of the regular file at `path` (all of it by default), opened and checked as
// not_a_readable_regular_file does, read with every error named: InputError(display_name, "", "cannot read: WHY").
// Never trusts the size fstat reports (files under /proc say 0), and a read error ("Input/output error") is named.
std::vector<unsigned char> read_regular_file(const std::filesystem::path& path, const std::string& display_name,
                                             std::size_t limit = std::numeric_limits<std::size_t>::max());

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
