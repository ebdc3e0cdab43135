#include "renderer/base/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "renderer/base/errors.h"

namespace glint {
namespace {
namespace fs = std::filesystem;

// A fresh folder per test under the system temporary folder, removed afterwards.
class AtomicOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device entropy;
    folder_ = fs::temp_directory_path() / ("glint-atomic-" + std::string(info->name()) + "-" +
                                           std::to_string(::getpid()) + "-" + std::to_string(entropy()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(folder_, fs::perms::owner_all, fs::perm_options::add, ignored);
    fs::remove_all(folder_, ignored);
  }

  static void write_text(const fs::path& file, const std::string& text) {
    std::ofstream stream(file, std::ios::binary | std::ios::trunc);
    stream << text;
  }
  static std::string read_text(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
  }
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder_)) names.insert(entry.path().filename().string());
    return names;
  }

  fs::path folder_;
};

TEST_F(AtomicOutputsTest, ReservesAHiddenTemporaryBesideTheFinalPath) {
  AtomicOutputs outputs;
  const fs::path held = outputs.reserve(folder_ / "frame.png");
  // Writers get the held file itself (/proc/self/fd/N); by its name it lies beside the final path.
  const fs::path temporary = outputs.named_path(held);
  EXPECT_TRUE(fs::equivalent(held, temporary)) << held;
  EXPECT_EQ(temporary.parent_path(), folder_);
  EXPECT_EQ(final_path_for(held), folder_ / "frame.png");
  const std::string name = temporary.filename().string();
  EXPECT_EQ(name.rfind(".frame.glint-", 0), 0u) << name;
  EXPECT_EQ(temporary.extension(), ".png") << "the extension is kept so writers can still choose the format by it";
  EXPECT_TRUE(fs::exists(temporary));
  EXPECT_FALSE(fs::exists(folder_ / "frame.png"));
  EXPECT_EQ(final_path_for(temporary), folder_ / "frame.png");
}

TEST_F(AtomicOutputsTest, CommitRenamesIntoPlace) {
  AtomicOutputs outputs;
  const fs::path temporary = outputs.reserve(folder_ / "frame.png");
  write_text(temporary, "new pixels");
  outputs.commit();
  EXPECT_EQ(read_text(folder_ / "frame.png"), "new pixels");
  EXPECT_EQ(listing(), std::set<std::string>{"frame.png"});
}

TEST_F(AtomicOutputsTest, CommitReplacesAnExistingFile) {
  write_text(folder_ / "frame.png", "old pixels");
  AtomicOutputs outputs;
  write_text(outputs.reserve(folder_ / "frame.png"), "new pixels");
  outputs.commit();
  EXPECT_EQ(read_text(folder_ / "frame.png"), "new pixels");
  EXPECT_EQ(listing(), std::set<std::string>{"frame.png"});
}

TEST_F(AtomicOutputsTest, AnUncommittedSetLeavesTheExistingFileAndNoTemporaries) {
  write_text(folder_ / "frame.png", "old pixels");
  {
    AtomicOutputs outputs;
    write_text(outputs.reserve(folder_ / "frame.png"), "half-written");
    write_text(outputs.reserve(folder_ / "depth.exr"), "half-written");
  }  // a failed render: destroyed without commit
  EXPECT_EQ(read_text(folder_ / "frame.png"), "old pixels");
  EXPECT_EQ(listing(), std::set<std::string>{"frame.png"});
}

TEST_F(AtomicOutputsTest, TwoOutputsAreCommittedTogether) {
  AtomicOutputs outputs;
  write_text(outputs.reserve(folder_ / "frame.png"), "png");
  write_text(outputs.reserve(folder_ / "frame.exr"), "exr");
  EXPECT_FALSE(fs::exists(folder_ / "frame.png"));
  EXPECT_FALSE(fs::exists(folder_ / "frame.exr"));
  outputs.commit();
  EXPECT_EQ(read_text(folder_ / "frame.png"), "png");
  EXPECT_EQ(read_text(folder_ / "frame.exr"), "exr");
  EXPECT_EQ(listing(), (std::set<std::string>{"frame.exr", "frame.png"}));
}

// A missing output folder is made, as Blender's -o //out/ and batch tools make theirs (docs/cli.md, "Output files"),
// the command line's by its name and a batch's beneath the working folder, one folder at a time with no link followed
// out.
// A final name of up to NAME_MAX bytes is written: the temporary's longer name is shortened to fit (issue 29).
TEST_F(AtomicOutputsTest, ANameOfNameMaxBytesIsWritten) {
  // ASCII, and a stem whose cut falls inside a two-byte character (é).
  const std::string accents = "\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9";
  for (const std::string& stem : {std::string(251, 'n'), std::string(240, 'n') + accents + "a"}) {
    const fs::path final_path = folder_ / (stem + ".png");
    ASSERT_EQ(final_path.filename().string().size(), 255u);
    {
      AtomicOutputs outputs;
      const fs::path temporary = outputs.reserve(final_path);
      EXPECT_EQ(output_display_name(temporary), final_path.string());
      write_text(temporary, "long");
      outputs.commit();
    }
    EXPECT_EQ(read_text(final_path), "long");
  }
  for (const auto& entry : fs::directory_iterator(folder_)) {
    EXPECT_EQ(entry.path().filename().string().find(".glint-"), std::string::npos) << entry.path();
  }
}

TEST_F(AtomicOutputsTest, AMissingFolderIsMadeAtReserve) {
  {
    AtomicOutputs outputs;
    write_text(outputs.reserve(folder_ / "new/deeper/frame.png"), "png");
    outputs.commit();
  }
  EXPECT_EQ(read_text(folder_ / "new/deeper/frame.png"), "png");
  fs::create_directories(folder_ / "work");
  fs::create_directories(folder_ / "outside");
  fs::create_directory_symlink("../outside", folder_ / "work/outside-link");
  {
    AtomicOutputs outputs;
    write_text(outputs.reserve(folder_ / "work/turn/a/frame.png", folder_ / "work"), "beneath");
    outputs.commit();
  }
  EXPECT_EQ(read_text(folder_ / "work/turn/a/frame.png"), "beneath");
  AtomicOutputs outputs;
  for (const fs::path& refused : {folder_ / "work/outside-link/made/frame.png", folder_ / "elsewhere/frame.png"}) {
    try {
      outputs.reserve(refused, folder_ / "work");
      ADD_FAILURE() << "made a folder outside the working folder for " << refused;
    } catch (const OutputError& error) {
      EXPECT_EQ(error.code(), ExitCode::output_failed);
      EXPECT_NE(error.message().find("working folder"), std::string::npos) << error.what();
    }
  }
  EXPECT_TRUE(fs::is_empty(folder_ / "outside"));
  EXPECT_FALSE(fs::exists(folder_ / "elsewhere"));
}

TEST_F(AtomicOutputsTest, AFolderThatIsAFileIsAnOutputErrorAtReserve) {
  write_text(folder_ / "plain-file", "not a folder");
  AtomicOutputs outputs;
  try {
    outputs.reserve(folder_ / "plain-file" / "frame.png");
    FAIL() << "reserve under a plain file succeeded";
  } catch (const OutputError& error) {
    EXPECT_NE(error.message().find("Not a directory"), std::string::npos) << error.what();
  }
}

TEST_F(AtomicOutputsTest, AnUnwritableFolderIsAnOutputErrorAtReserve) {
  if (::geteuid() == 0)
    GTEST_SKIP() << "root may write into a read-only folder; a folder under a plain file covers the path";
  const fs::path locked = folder_ / "locked";
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  AtomicOutputs outputs;
  EXPECT_THROW(outputs.reserve(locked / "frame.png"), OutputError);
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(AtomicOutputsTest, AFinalPathThatIsAFolderIsRefusedAtReserve) {
  fs::create_directory(folder_ / "frame.png");
  AtomicOutputs outputs;
  EXPECT_THROW(outputs.reserve(folder_ / "frame.png"), OutputError);
  EXPECT_EQ(listing(), std::set<std::string>{"frame.png"});
}

TEST_F(AtomicOutputsTest, AFailedCommitMovesNothingAndRemovesTheTemporaries) {
  AtomicOutputs outputs;
  write_text(outputs.reserve(folder_ / "frame.png"), "png");
  write_text(outputs.reserve(folder_ / "frame.exr"), "exr");
  fs::create_directory(folder_ / "frame.exr");  // appears while the render runs
  try {
    outputs.commit();
    FAIL() << "commit onto a folder succeeded";
  } catch (const OutputError& error) {
    EXPECT_EQ(error.file(), (folder_ / "frame.exr").string());
  }
  EXPECT_FALSE(fs::exists(folder_ / "frame.png")) << "the set failed as a whole";
  EXPECT_EQ(listing(), std::set<std::string>{"frame.exr"});
}

TEST_F(AtomicOutputsTest, TemporariesGetTheModeOfANormalNewFile) {
  const mode_t previous = ::umask(022);
  AtomicOutputs outputs;
  const fs::path temporary = outputs.reserve(folder_ / "frame.png");
  ::umask(previous);
  struct stat status {};
  ASSERT_EQ(::stat(temporary.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0644u);
}

TEST_F(AtomicOutputsTest, TheDestructorToleratesATemporaryRemovedByHand) {
  {
    AtomicOutputs outputs;
    fs::remove(outputs.named_path(outputs.reserve(folder_ / "frame.png")));
  }
  EXPECT_TRUE(listing().empty());
}

// Issue 28: an output folder swapped for a symbolic link while the render runs. The folder was opened once, at
// reserve, and the temporary is written, renamed and removed in it: the output lands in the folder reserved, and
// nothing reaches where the link points (by name, it went there, and the temporaries stayed behind).
TEST_F(AtomicOutputsTest, AFolderSwappedForALinkMidRenderKeepsEverythingInTheFolderReserved) {
  fs::create_directories(folder_ / "out");
  fs::create_directories(folder_ / "elsewhere");
  {
    AtomicOutputs outputs;
    const fs::path temporary = outputs.reserve(folder_ / "out/frame.png");
    fs::rename(folder_ / "out", folder_ / "reserved");
    fs::create_directory_symlink("elsewhere", folder_ / "out");
    write_text(temporary, "pixels");
    EXPECT_EQ(output_display_name(temporary), (folder_ / "out/frame.png").string());
    outputs.commit();
  }
  EXPECT_EQ(read_text(folder_ / "reserved/frame.png"), "pixels");
  EXPECT_TRUE(fs::is_empty(folder_ / "elsewhere"));
  {
    AtomicOutputs outputs;  // a failed render in the swapped folder: its temporary goes from the folder reserved
    write_text(outputs.reserve(folder_ / "reserved/second.png"), "half");
    fs::rename(folder_ / "reserved", folder_ / "moved");
    fs::create_directory_symlink("elsewhere", folder_ / "reserved");
  }
  EXPECT_EQ(fs::directory_iterator(folder_ / "moved")->path().filename(), "frame.png");
  EXPECT_TRUE(fs::is_empty(folder_ / "elsewhere"));
}

TEST_F(AtomicOutputsTest, BeneathAFolderNoLinkLeadsOut) {
  fs::create_directories(folder_ / "work/out");
  fs::create_directories(folder_ / "outside");
  fs::create_directory_symlink("out", folder_ / "work/inside-link");
  fs::create_directory_symlink(folder_ / "work/out", folder_ / "work/absolute-inside-link");
  fs::create_directory_symlink("../outside", folder_ / "work/outside-link");
  AtomicOutputs outputs;
  EXPECT_NO_THROW(outputs.reserve(folder_ / "work/out/a.png", folder_ / "work"));
  EXPECT_NO_THROW(outputs.reserve(folder_ / "work/inside-link/b.png", folder_ / "work"));
  EXPECT_NO_THROW(outputs.reserve(folder_ / "work/absolute-inside-link/b2.png", folder_ / "work"));
  try {
    outputs.reserve(folder_ / "work/outside-link/c.png", folder_ / "work");
    ADD_FAILURE() << "reserved through a link out of the folder";
  } catch (const OutputError& error) {
    EXPECT_EQ(error.message(), "cannot write: a symbolic link on its path leads out of the working folder");
  }
  EXPECT_THROW(outputs.reserve(folder_ / "outside/d.png", folder_ / "work"), OutputError);
  EXPECT_NO_THROW(outputs.reserve(folder_ / "work/outside-link/e.png"));  // not confined: the command line's own
  EXPECT_TRUE(fs::is_empty(folder_ / "outside") ||
              fs::directory_iterator(folder_ / "outside")->path().filename().string().find(".e.glint-") == 0);
}

// A temporary replaced under its name while it was written (by a link or another file) is neither written through nor
// renamed into place.
TEST_F(AtomicOutputsTest, ATemporaryReplacedWhileWrittenIsNotMovedIntoPlace) {
  write_text(folder_ / "target.txt", "untouched");
  AtomicOutputs outputs;
  const fs::path temporary = outputs.reserve(folder_ / "frame.png");
  const fs::path by_name = outputs.named_path(temporary);
  fs::remove(by_name);
  fs::create_symlink("target.txt", by_name);
  write_whole_file(temporary, std::vector<unsigned char>{1, 2, 3});  // into the held file, not through the link
  try {
    outputs.commit();
    ADD_FAILURE() << "a replaced temporary was committed";
  } catch (const OutputError& error) {
    EXPECT_NE(error.message().find("was replaced while it was written"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(folder_ / "frame.png"));
  EXPECT_EQ(read_text(folder_ / "target.txt"), "untouched");
}

TEST(AtomicFinalPath, LeavesOrdinaryNamesAlone) {
  EXPECT_EQ(final_path_for("out/frame.png"), fs::path("out/frame.png"));
  EXPECT_EQ(final_path_for("out/.hidden.png"), fs::path("out/.hidden.png"));
  EXPECT_EQ(final_path_for("out/.frame.glint-Ab12Cd.png"), fs::path("out/frame.png"));
  EXPECT_EQ(final_path_for(".frame.v2.glint-Ab12Cd.exr"), fs::path("frame.v2.exr"));
  EXPECT_EQ(final_path_for(".frame.glint-Ab12Cd"), fs::path("frame"));
}

TEST_F(AtomicOutputsTest, WholeFilesAreWrittenWithEveryWriteChecked) {
  AtomicOutputs outputs;
  const fs::path temporary = outputs.reserve(folder_ / "frame.jpg");
  const std::vector<unsigned char> bytes(100000, 0x5A);
  write_whole_file(temporary, bytes);
  EXPECT_EQ(fs::file_size(temporary), bytes.size());
  // /dev/full accepts the open and refuses every write: a full disk, named as the system names it.
  try {
    write_whole_file("/dev/full", bytes);
    ADD_FAILURE() << "wrote to /dev/full";
  } catch (const OutputError& error) {
    EXPECT_NE(error.message().find("No space left on device"), std::string::npos) << error.what();
  }
}

TEST_F(AtomicOutputsTest, LibraryMessagesNameTheOutputNotItsTemporary) {
  AtomicOutputs outputs;
  const fs::path temporary = outputs.reserve(folder_ / "frame.exr");
  const std::string message =
      message_naming_output("Failed to write \"" + temporary.string() + "\".\nNo space left on device.", temporary);
  EXPECT_EQ(message, "Failed to write \"" + (folder_ / "frame.exr").string() + "\". No space left on device.");
  EXPECT_EQ(message_naming_output("about x.exr", "x.exr"), "about x.exr");  // not a temporary: left as it is
}

}  // namespace
}  // namespace glint
