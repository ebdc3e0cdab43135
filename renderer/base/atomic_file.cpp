#include "renderer/base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <random>
#include <string>
#include <string_view>
#include <system_error>

#include "renderer/base/errors.h"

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

void remove_quietly(const fs::path& file) noexcept {
  std::error_code ignored;
  fs::remove(file, ignored);
}
}  // namespace

AtomicOutputs::~AtomicOutputs() {
  for (const Entry& entry : entries_) remove_quietly(entry.temporary);
}

fs::path AtomicOutputs::reserve(const fs::path& final_path) {
  // The last line of defence: every path from a file is refused with its JSON pointer before it gets here
  // (refuse_nul, renderer/base/file_confinement.h); a NUL would make the open below write another file.
  if (final_path.native().find('\0') != std::string::npos)
    throw OutputError(final_path.string(), "cannot write: the name holds a NUL byte");
  std::error_code status_error;
  if (fs::is_directory(final_path, status_error)) throw OutputError(final_path.string(), "cannot write: is a folder");

  const fs::path folder = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
  const std::string stem = final_path.stem().string();
  const std::string extension = final_path.extension().string();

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
    fs::path candidate = folder / name;
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);  // writers reopen it by name; the empty file only holds the name
      entries_.push_back({candidate, final_path});
      return candidate;
    }
    last_error = errno;
  }
  throw OutputError(final_path.string(), "cannot write: " + errno_message(last_error));
}

void AtomicOutputs::commit() {
  std::vector<Entry> pending;
  pending.swap(entries_);  // whatever happens below, the destructor has nothing left to clean up twice

  const auto fail = [&pending](std::size_t first_unrenamed, const fs::path& final_path, const std::string& why) {
    for (std::size_t i = first_unrenamed; i < pending.size(); ++i) remove_quietly(pending[i].temporary);
    throw OutputError(final_path.string(), why);
  };

  // Check what can be checked before the first rename, so that a set fails as a whole where it can (a rename
  // failing half-way cannot be undone for the outputs already in place).
  for (const Entry& entry : pending) {
    std::error_code status_error;
    if (fs::is_directory(entry.final_path, status_error)) fail(0, entry.final_path, "cannot write: is a folder");
    if (!fs::exists(entry.temporary, status_error))
      fail(0, entry.final_path, "cannot write: the temporary file " + entry.temporary.string() + " has gone");
  }
  for (std::size_t i = 0; i < pending.size(); ++i) {
    std::error_code rename_error;
    fs::rename(pending[i].temporary, pending[i].final_path, rename_error);
    if (rename_error)
      fail(i, pending[i].final_path, "cannot move the finished file into place: " + rename_error.message());
  }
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

fs::path final_path_for(const fs::path& file) {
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

std::string output_display_name(const std::filesystem::path& file) {
  return final_path_for(file).string();
}

}  // namespace glint
