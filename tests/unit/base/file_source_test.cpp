// The two FileSources: the disk (the words of its errors, limits, links resolved) and an in-memory folder, which
// must answer the same questions the same way, and confinement asked of either.
#include "renderer/base/file_source.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <random>
#include <string>
#include <thread>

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

// A FIFO with no writer would block an open for reading until one came: it is refused at once, as every kind of file
// that is not a regular file is, by the descriptor's own fstat (docs/robustness.md, "Bad and hostile files").
TEST_F(FileSourceTest, OnlyRegularFilesAreReadAndAFifoNeverBlocks) {
  const fs::path fifo = disk_ / "pipe.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(read_error(disk_files(), fifo), "shown.name: cannot read: it is not a regular file (a FIFO)");
  EXPECT_EQ(not_a_readable_regular_file(fifo), "it is not a regular file (a FIFO)");
  EXPECT_EQ(disk_files().regular_file_size(fifo), std::nullopt);
  EXPECT_EQ(not_a_readable_regular_file("/dev/null"), "it is not a regular file (a character device)");
  EXPECT_EQ(not_a_readable_regular_file(disk_ / "sub"), "it is a directory");
  EXPECT_EQ(not_a_readable_regular_file(disk_ / "sub/none"), "No such file or directory");
  EXPECT_EQ(not_a_readable_regular_file(disk_ / "sub/a.txt"), std::nullopt);
}

// fstat's size is where reading starts, not where it ends: /proc's files say 0 and hold more; and a file that
// opens but cannot be read (/proc/self/mem at offset 0) is a read error with the system's words, not a crash.
TEST_F(FileSourceTest, ReadsGoToTheEndWhateverTheSizeSaidAndNameReadErrors) {
  const std::vector<unsigned char> status = read_regular_file("/proc/self/status", "status");
  const std::string text(status.begin(), status.end());
  EXPECT_NE(text.find("Name:"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(read_regular_file("/proc/self/status", "status", 5).size(), 5u);
  EXPECT_EQ(read_error(disk_files(), "/proc/self/mem"), "shown.name: cannot read: Input/output error");
  // Larger than one step past what fstat says, and exactly as long as the limit.
  std::string big(200'000, 'x');
  big[123'456] = 'y';
  std::ofstream(disk_ / "big.bin", std::ios::binary) << big;
  const std::vector<unsigned char> read = read_regular_file(disk_ / "big.bin", "big");
  EXPECT_EQ(std::string(read.begin(), read.end()), big);
  EXPECT_EQ(read_regular_file(disk_ / "big.bin", "big", big.size()).size(), big.size());
  EXPECT_EQ(read_regular_file(disk_ / "big.bin", "big", 0).size(), 0u);
}

// A NUL ends a name for the system's calls, so a path that holds one is refused as written, whatever else would have
// allowed it (--allow-external).
TEST_F(FileSourceTest, APathWithANulIsRefusedBeforeAnythingElse) {
  const std::string name("../escaped.png\0/../sub/a.txt", 28);
  for (const bool allow_external : {false, true}) {
    const FileConfinement confinement{disk_ / "sub", "the scene's folder", allow_external, "hint", &disk_files()};
    try {
      confine_path(name, confinement, "jobs.jsonl:3", "/outputs/0", "'x'");
      ADD_FAILURE() << "a NUL passed";
    } catch (const InputError& error) {
      EXPECT_STREQ(error.what(),
                   "jobs.jsonl:3: /outputs/0: the path holds a NUL byte (\\u0000, at byte 14); no file name can hold "
                   "one");
    }
  }
}

// ConfinedFiles: a scene's files opened once, beneath the folder it holds (docs/robustness.md, "Bad and hostile
// files").
class ConfinedFilesTest : public FileSourceTest {
 protected:
  void SetUp() override {
    FileSourceTest::SetUp();
    std::ofstream(disk_ / "outside.txt", std::ios::binary) << "outside";
    std::ofstream(disk_ / "sub/inside.txt", std::ios::binary) << "inside";
  }
};

TEST_F(ConfinedFilesTest, ReadsAFileOnceAndHandsItsBytesOver) {
  const ConfinedFiles files(disk_files(), disk_ / "sub", false);
  EXPECT_FALSE(files.on_disk());  // loaders keep what they read
  EXPECT_EQ(files.regular_file_size(disk_ / "sub/a.txt"), 6u);
  // The file changes after its first open: its size check, a prefix and the whole read all see the bytes then read.
  std::ofstream(disk_ / "sub/a.txt", std::ios::binary) << "changed!";
  EXPECT_EQ(files.read(disk_ / "sub/a.txt", "a", 3), bytes_of("abc"));
  EXPECT_EQ(files.read(disk_ / "sub/./a.txt", "a"), bytes_of("abcdef"));
  // A second whole read opens it again, beneath the folder as before.
  EXPECT_EQ(files.read(disk_ / "sub/a.txt", "a"), bytes_of("changed!"));
}

TEST_F(ConfinedFilesTest, LinksAreFollowedOnlyWhileTheyStayInside) {
  fs::create_directories(disk_ / "sub/deeper");
  fs::create_symlink("../inside.txt", disk_ / "sub/deeper/relative-in.txt");
  fs::create_symlink(disk_ / "sub/inside.txt", disk_ / "sub/absolute-in.txt");
  fs::create_symlink("../outside.txt", disk_ / "sub/relative-out.txt");
  fs::create_symlink(disk_ / "outside.txt", disk_ / "sub/absolute-out.txt");
  fs::create_symlink(disk_, disk_ / "sub/up");
  const ConfinedFiles files(disk_files(), disk_ / "sub", false);
  EXPECT_EQ(files.read(disk_ / "sub/deeper/relative-in.txt", "x"), bytes_of("inside"));
  EXPECT_EQ(files.read(disk_ / "sub/absolute-in.txt", "x"), bytes_of("inside"));
  for (const char* out : {"relative-out.txt", "absolute-out.txt", "up/outside.txt"}) {
    EXPECT_EQ(read_error(files, disk_ / "sub" / out),
              "shown.name: cannot read: a symbolic link on its path leads out of the folder")
        << out;
  }
  EXPECT_EQ(read_error(files, disk_ / "outside.txt"), "shown.name: cannot read: it lies outside the scene's folder");
  EXPECT_FALSE(files.regular_file_size(disk_ / "sub/relative-out.txt"));
  // --allow-external: no confinement, names opened as they are.
  const ConfinedFiles external(disk_files(), disk_ / "sub", true);
  EXPECT_EQ(external.read(disk_ / "sub/relative-out.txt", "x"), bytes_of("outside"));
  EXPECT_EQ(external.read(disk_ / "outside.txt", "x"), bytes_of("outside"));
}

// A folder inside a confined one (a glTF model's inside a JSON scene's) is opened beneath the held parent: swapped for
// a link out, it cannot be read through.
TEST_F(ConfinedFilesTest, ANestedFolderIsOpenedBeneathItsParent) {
  fs::create_directories(disk_ / "sub/model");
  std::ofstream(disk_ / "sub/model/m.txt", std::ios::binary) << "model";
  fs::create_directories(disk_ / "elsewhere");
  std::ofstream(disk_ / "elsewhere/m.txt", std::ios::binary) << "outside";
  const ConfinedFiles scene(disk_files(), disk_ / "sub", false);
  {
    const ConfinedFiles model(scene, disk_ / "sub/model", false);
    EXPECT_EQ(&model.source(), &disk_files());
    EXPECT_EQ(model.read(disk_ / "sub/model/m.txt", "m"), bytes_of("model"));
  }
  fs::rename(disk_ / "sub/model", disk_ / "sub/model-was");
  fs::create_directory_symlink("../elsewhere", disk_ / "sub/model");
  const ConfinedFiles model(scene, disk_ / "sub/model", false);
  const std::string error = read_error(model, disk_ / "sub/model/m.txt");
  EXPECT_NE(error.find("leads out of the folder"), std::string::npos) << error;
}

// Where the kernel has no openat2 the walk refuses every link, inside or not, and still reads plain paths.
TEST_F(ConfinedFilesTest, TheWalkWithoutOpenat2FollowsNoLinkAtAll) {
  fs::create_directories(disk_ / "sub/deeper");
  std::ofstream(disk_ / "sub/deeper/plain.txt", std::ios::binary) << "plain";
  fs::create_symlink("../inside.txt", disk_ / "sub/deeper/link.txt");
  fs::create_symlink(disk_ / "sub/deeper", disk_ / "sub/folder-link");
  const int folder = ::open((disk_ / "sub").c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
  ASSERT_GE(folder, 0);
  int error = 0;
  const int plain = file_source_detail::open_beneath(folder, "deeper/plain.txt", error, true);
  EXPECT_GE(plain, 0);
  if (plain >= 0) ::close(plain);
  for (const char* refused : {"deeper/link.txt", "folder-link/plain.txt"}) {
    error = 0;
    EXPECT_EQ(file_source_detail::open_beneath(folder, refused, error, true), -1) << refused;
    EXPECT_EQ(error, ENOLINK) << refused;
  }
  EXPECT_EQ(file_source_detail::open_beneath(folder, "../outside.txt", error, true), -1);
  EXPECT_EQ(error, EXDEV);
  EXPECT_EQ(file_source_detail::open_beneath(folder, "deeper/missing.txt", error, true), -1);
  EXPECT_EQ(error, ENOENT);
  EXPECT_NE(file_source_detail::why_not_beneath(ENOLINK).find("symbolic link"), std::string::npos);
  ::close(folder);
}

// The race of issue 28: a name that flips between a file inside and a link to one outside while it is read. Checked
// by path and then opened by name, the outside file was read in about one run in fifteen; opened beneath the held
// folder, never. Bounded: a few hundred reads, well under a second.
TEST_F(ConfinedFilesTest, ANameFlippingToALinkOutsideIsNeverReadThroughIt) {
  const fs::path name = disk_ / "sub/flip.txt";
  std::ofstream(name, std::ios::binary) << "inside";
  std::atomic<bool> done{false};
  std::thread flipper([&] {
    const fs::path as_file = disk_ / "sub/.flip-file", as_link = disk_ / "sub/.flip-link";
    while (!done) {
      std::ofstream(as_file, std::ios::binary) << "inside";
      std::error_code ignored;
      fs::rename(as_file, name, ignored);
      fs::create_symlink("../outside.txt", as_link, ignored);
      fs::rename(as_link, name, ignored);
    }
  });
  int inside = 0, refused = 0;
  for (int i = 0; i < 400; ++i) {
    const ConfinedFiles files(disk_files(), disk_ / "sub", false);
    try {
      const std::vector<unsigned char> bytes = files.read(name, "flip.txt");
      ASSERT_EQ(bytes, bytes_of("inside")) << "read through the link, run " << i;
      ++inside;
    } catch (const InputError& error) {
      ++refused;
    }
  }
  done = true;
  flipper.join();
  EXPECT_EQ(inside + refused, 400);
}

}  // namespace
}  // namespace glint
