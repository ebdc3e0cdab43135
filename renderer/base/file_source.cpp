#include "renderer/base/file_source.h"

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <system_error>
#include <utility>

#include "renderer/base/errors.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

class DiskFiles final : public FileSource {
 public:
  bool on_disk() const override { return true; }

  std::optional<std::uintmax_t> regular_file_size(const fs::path& path) const override {
    std::error_code error;
    if (!fs::is_regular_file(path, error)) return std::nullopt;
    const std::uintmax_t size = fs::file_size(path, error);
    if (error) return std::nullopt;
    return size;
  }

  std::vector<unsigned char> read(const fs::path& path, const std::string& display_name,
                                  std::size_t limit) const override {
    const auto cannot_read = [&](const std::string& why) {
      return InputError(display_name, "", "cannot read: " + why);
    };
    std::error_code status;
    if (fs::is_directory(path, status)) throw cannot_read("it is a directory");
    // The whole file in one read (istreambuf_iterator goes byte by byte: 10x slower on a 24 MB .glb).
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw cannot_read(std::generic_category().message(errno));
    const std::streamoff size = in.tellg();
    if (size < 0) throw cannot_read(std::generic_category().message(errno));
    std::vector<unsigned char> bytes(std::min(static_cast<std::size_t>(size), limit));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
      throw cannot_read(in.eof() ? "the file became shorter while it was read"
                                 : std::generic_category().message(errno));
    }
    return bytes;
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
