#pragma once
// Outputs are written to temporary files in their target folders and renamed into place only when every
// output of the render has been written, so a failed render never leaves a partial file or clobbers an
// existing one. A set that is destroyed without commit() removes its temporary files.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace glint {

class AtomicOutputs {
 public:
  AtomicOutputs() = default;
  AtomicOutputs(const AtomicOutputs&) = delete;
  AtomicOutputs& operator=(const AtomicOutputs&) = delete;
  ~AtomicOutputs();

  // Reserves a temporary file beside `final_path` and returns the path to write it by; throws OutputError when
  // the folder is missing or not writable (before any rendering work is wasted). The temporary is named
  // ".STEM.glint-XXXXXX.EXT": hidden, and keeping the extension so writers that choose a format by
  // extension (OpenImageIO) still can. The folder is opened once and held until commit (docs/robustness.md, "Bad and
  // hostile files"): the temporary is created, renamed and removed relative to that descriptor, and is itself held
  // open; the path returned, /proc/self/fd/N, reaches that file and no other, so swapping the folder for a symbolic
  // link mid-render, or the temporary for a link, moves nothing elsewhere. `beneath`: the folder (a batch's working
  // folder) that the output folder is opened beneath, with no symbolic link followed out of it; none for outputs the
  // command line names.
  std::filesystem::path reserve(const std::filesystem::path& final_path,
                                const std::optional<std::filesystem::path>& beneath = std::nullopt);

  // Renames every temporary file onto its final path; throws OutputError (and removes what is left) when a
  // rename fails. What can be checked first (a final path that has become a folder, a vanished temporary)
  // is checked before the first rename, so such a set fails as a whole. The set is empty afterwards.
  void commit();

  // A temporary from reserve as its folder's name reaches it, for another process (the plot script of `glint
  // tradeoff`), which cannot reach this one's descriptors; the folder is then not held for what it writes.
  std::filesystem::path named_path(const std::filesystem::path& temporary) const;

 private:
  struct Entry {
    std::filesystem::path temporary, final_path;  // as reserve returned it; as asked for
    int folder = -1;                              // the held output folder
    int file = -1;                                // the temporary, held open
    std::string temporary_name, final_name;       // in that folder
    dev_t device = 0;                             // the temporary as created, checked before the rename
    ino_t inode = 0;
  };
  void release_folders() noexcept;  // closes the held folders; the set is empty afterwards
  std::vector<Entry> entries_;
};

// For a command interrupted by a signal, just before it ends (cli/interrupts.h): removes every temporary of every
// AtomicOutputs of the process that is not yet renamed into place, and returns the outputs they stood for. Outputs
// already in place are kept. From then on no temporary is made or renamed in this process: call it only to end it.
std::vector<std::filesystem::path> abandon_unfinished_outputs();

// A library's error message about writing `temporary`, as one line that names the output the user asked for.
std::string message_naming_output(std::string message, const std::filesystem::path& temporary);

// Writes `bytes` as the whole of `file` (a temporary from reserve), every write checked: an OutputError naming the
// output and the system's reason (a full disk: "No space left on device") when one fails.
void write_whole_file(const std::filesystem::path& file, std::span<const unsigned char> bytes);

// The final path that a temporary made by AtomicOutputs::reserve stands for, or `file` itself when it is not
// such a temporary. Writers use it so that an error names the file the user asked for, not ".x.glint-Ab12Cd.png".
std::filesystem::path final_path_for(const std::filesystem::path& file);

// final_path_for(file) as error messages write it: the name the user asked for, never the temporary's.
std::string output_display_name(const std::filesystem::path& file);

}  // namespace glint
