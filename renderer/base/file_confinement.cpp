#include "renderer/base/file_confinement.h"

#include <fmt/format.h>

#include <optional>
#include <system_error>

#include "renderer/base/errors.h"

namespace glint {

namespace fs = std::filesystem;

bool lies_inside(const fs::path& path, const fs::path& folder, const FileSource& files) {
  const fs::path lexical = path.lexically_normal().lexically_relative(folder.lexically_normal());
  if (lexical.empty() || *lexical.begin() == "..") return false;
  // A symbolic link inside the folder may still point outside it: compare the resolved paths too.
  // A path that cannot be resolved (a loop of links, a component that cannot be searched) is not known to be inside.
  const std::optional<fs::path> real_folder = files.resolved(folder);
  if (!real_folder) return false;
  const std::optional<fs::path> real_path = files.resolved(path);
  if (!real_path) return false;
  const fs::path inside = real_path->lexically_relative(*real_folder);
  return !inside.empty() && *inside.begin() != "..";
}

void refuse_nul(std::string_view name, const std::string& file, const std::string& pointer) {
  const std::size_t at = name.find('\0');
  if (at == std::string_view::npos) return;
  // The system's calls end a name at its first NUL: checked as written, it would be opened as something else.
  throw InputError(file, pointer,
                   fmt::format("the path holds a NUL byte (\\u0000, at byte {}); no file name can hold one", at));
}

fs::path confine_path(const fs::path& name, const FileConfinement& confinement, const std::string& file,
                      const std::string& pointer, const std::string& quoted) {
  refuse_nul(name.native(), file, pointer);
  const fs::path folder = confinement.folder.empty() ? fs::path(".") : confinement.folder;
  fs::path joined = (folder / name).lexically_normal();
  if (confinement.allow_external) return joined;
  // Compared as absolute paths, so that an absolute name inside the folder is accepted.
  std::error_code folder_error, joined_error;
  const fs::path absolute_folder = fs::absolute(folder, folder_error);
  const fs::path absolute_joined = fs::absolute(joined, joined_error);
  if (folder_error || joined_error || !lies_inside(absolute_joined, absolute_folder, *confinement.files)) {
    const fs::path lexical = absolute_joined.lexically_normal().lexically_relative(absolute_folder.lexically_normal());
    const bool through_link = !lexical.empty() && *lexical.begin() != "..";
    throw InputError(file, pointer,
                     through_link ? fmt::format("{} resolves, through a symbolic link, to a file outside {}", quoted,
                                                confinement.folder_name)
                                  : fmt::format("{} lies outside {} ({})", quoted, confinement.folder_name,
                                                absolute_folder.lexically_normal().string()),
                     confinement.hint);
  }
  return joined;
}

std::optional<fs::path> file_url_path(std::string_view url) {
  constexpr std::string_view scheme = "file://";
  if (!url.starts_with(scheme)) return std::nullopt;
  std::string_view rest = url.substr(scheme.size());
  if (rest.starts_with("localhost/")) rest.remove_prefix(std::string_view("localhost").size());
  if (!rest.starts_with('/')) return std::nullopt;
  return fs::path(rest);
}

}  // namespace glint
