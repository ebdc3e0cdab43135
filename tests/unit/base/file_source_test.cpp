// The two FileSources: the disk (the words of its errors, limits, links resolved) and an in-memory folder, which
// must answer the same questions the same way, and confinement asked of either.
#include "renderer/base/file_source.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>

#include "renderer/base/errors.h"
#include "renderer/base/file_confinement.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

std::vector<unsigned char> bytes_of(std::string_view text) {
  return {text.begin(), text.end()};
}

std::string read_error(const FileSource& files, const fs::path& path) {
  try {
    files.read(path, "shown.name");
  } catch (const InputError& error) {
    return error.file() + ": " + error.message();
  }
  return "read";
}

class FileSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    disk_ = fs::temp_directory_path() / ("glint-file-source-" + std::to_string(std::random_device{}()));
    fs::create_directories(disk_ / "sub");
    std::ofstream(disk_ / "sub/a.txt", std::ios::binary) << "abcdef";
    memory_.add("sub/a.txt", bytes_of("abcdef"));
  }
  void TearDown() override { fs::remove_all(disk_); }

  fs::path disk_;
  const fs::path memory_root_ = "/glint-memory-root";
  InMemoryFolder memory_{memory_root_};
};

TEST_F(FileSourceTest, BothSourcesReadWholeFilesAndPrefixes) {
  for (const auto& [files, root] : {std::pair<const FileSource*, fs::path>{&disk_files(), disk_},
                                    std::pair<const FileSource*, fs::path>{&memory_, memory_root_}}) {
    SCOPED_TRACE(root.string());
    EXPECT_EQ(files->read(root / "sub/a.txt", "a"), bytes_of("abcdef"));
    EXPECT_EQ(files->read(root / "sub/a.txt", "a", 2), bytes_of("ab"));
    EXPECT_EQ(files->read(root / "sub/a.txt", "a", 100), bytes_of("abcdef"));
    EXPECT_EQ(files->regular_file_size(root / "sub/a.txt"), 6u);
    EXPECT_EQ(files->regular_file_size(root / "sub"), std::nullopt);
    EXPECT_EQ(files->regular_file_size(root / "sub/b.txt"), std::nullopt);
    EXPECT_EQ(read_error(*files, root / "sub"), "shown.name: cannot read: it is a directory");
    EXPECT_EQ(read_error(*files, root / "sub/b.txt"), "shown.name: cannot read: No such file or directory");
    EXPECT_EQ(files->resolved(root / "sub/../sub/./a.txt"), root / "sub/a.txt");
  }
  EXPECT_TRUE(disk_files().on_disk());
  EXPECT_FALSE(memory_.on_disk());
}

TEST_F(FileSourceTest, AnInMemoryFolderTakesRelativePathsFromItsRootAndNothingFromDisk) {
  EXPECT_EQ(memory_.read("sub/a.txt", "a"), bytes_of("abcdef"));
  EXPECT_EQ(memory_.resolved("sub/x"), memory_root_ / "sub/x");
  memory_.add(memory_root_ / "sub/a.txt", bytes_of("new"));  // absolute inside the root: the same file
  EXPECT_EQ(memory_.read("sub/a.txt", "a"), bytes_of("new"));
  // A file on disk is not in the folder, even under the same name.
  EXPECT_EQ(memory_.regular_file_size(disk_ / "sub/a.txt"), std::nullopt);
  // A folder is where a file lies, and only there: "su" is neither a file nor a folder.
  EXPECT_EQ(read_error(memory_, memory_root_ / "su"), "shown.name: cannot read: No such file or directory");
  EXPECT_DEATH(memory_.add("../outside.txt", {}), "check failed");
}

TEST_F(FileSourceTest, DiskReadsFollowSymbolicLinksAndConfinementSeesWhereTheyLead) {
  fs::create_directories(disk_ / "outside");
  std::ofstream(disk_ / "outside/secret.txt") << "x";
  fs::create_symlink(disk_ / "outside/secret.txt", disk_ / "sub/link.txt");
  EXPECT_EQ(disk_files().resolved(disk_ / "sub/link.txt"), disk_ / "outside/secret.txt");
  EXPECT_TRUE(lies_inside(disk_ / "sub/a.txt", disk_ / "sub", disk_files()));
  EXPECT_FALSE(lies_inside(disk_ / "sub/link.txt", disk_ / "sub", disk_files()));
  // In memory there are no links: the path is where it lies.
  EXPECT_TRUE(lies_inside(memory_root_ / "sub/a.txt", memory_root_ / "sub", memory_));
  EXPECT_FALSE(lies_inside(memory_root_ / "sub/../a.txt", memory_root_ / "sub", memory_));
}

// A relative path that does not exist still lies in its folder: resolved() makes it absolute first (a relative scene
// path with a missing buffer was once refused as "outside the scene's folder" instead of "not found").
TEST_F(FileSourceTest, AMissingRelativePathResolvesInsideTheWorkingFolder) {
  EXPECT_EQ(disk_files().resolved("glint-no-such-file.bin"), fs::current_path() / "glint-no-such-file.bin");
  EXPECT_TRUE(lies_inside("glint-no-such-file.bin", ".", disk_files()));
  EXPECT_TRUE(lies_inside("sub/../glint-no-such-file.bin", ".", disk_files()));
  EXPECT_FALSE(lies_inside("../glint-no-such-file.bin", ".", disk_files()));
}

TEST_F(FileSourceTest, ConfinementAsksItsOwnSource) {
  const FileConfinement confinement{memory_root_ / "sub", "the scene's folder", false, "hint", &memory_};
  EXPECT_EQ(confine_path("a.txt", confinement, "scene.json", "/textures/t/file", "'a.txt'"),
            memory_root_ / "sub/a.txt");
  try {
    confine_path("../a.txt", confinement, "scene.json", "/textures/t/file", "'../a.txt'");
    ADD_FAILURE() << "left the folder";
  } catch (const InputError& error) {
    EXPECT_EQ(error.message(), "'../a.txt' lies outside the scene's folder (/glint-memory-root/sub)");
  }
}

}  // namespace
}  // namespace glint
