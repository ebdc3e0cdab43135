// The same image pairs through `glint compare` and OpenImageIO's `idiff` (Debian 12's openimageio-tools 2.4), with
// the same thresholds: each case states both exit codes and, where they disagree, why glint's verdict is the
// intended one. idiff exits 0 pass, 1 warning, 2 failure, 4 unreadable input; glint 0 pass (warnings printed),
// 1 differ, 3 unreadable input. Skipped where idiff is absent or not 2.4 (its traps are that version's).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "renderer/image/color.h"
#include "renderer/image/image_io.h"
#include "tests/compare/generated_images.h"

namespace glint {
namespace {
namespace fs = std::filesystem;

struct CommandRun {
  int exit_code = -1;
  std::string output;
};

CommandRun run(const std::string& command, const fs::path& log) {
  const int status = std::system(fmt::format("{} >{} 2>&1", command, log.string()).c_str());
  std::ifstream stream(log);
  std::stringstream text;
  text << stream.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

using test::gradient;
using test::linear_of;
using test::nudge;

class IdiffComparisonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A folder per test and process: CTest runs these cases in parallel.
    folder_ = fs::temp_directory_path() / fmt::format("glint-idiff-{}-{}", ::getpid(),
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(folder_);
    const CommandRun version = run("idiff --version", folder_ / "version.txt");
    if (version.exit_code != 0) GTEST_SKIP() << "idiff not found (apt-get install openimageio-tools)";
    if (version.output.rfind("2.4", 0) != 0)
      GTEST_SKIP() << "idiff " << version.output << " is not 2.4: these cases record 2.4's behaviour";
  }
  void TearDown() override {
    std::error_code ignored;
    if (!folder_.empty()) fs::remove_all(folder_, ignored);
  }

  fs::path write(const std::string& name, const Image& image, bool alpha = false) {
    fs::path file = folder_ / name;
    EncodeOptions options;
    options.write_alpha = alpha;
    write_image(image, file, output_format(file), options);
    return file;
  }

  // A float RGB PFM, by hand: glint's own writers refuse NaN (its output policy), and a test of what a broken
  // renderer elsewhere leaves behind needs one. PFM rows run bottom to top; -1 means little-endian.
  fs::path write_pfm(const std::string& name, const Image& image) {
    fs::path file = folder_ / name;
    std::ofstream stream(file, std::ios::binary);
    stream << "PF\n" << image.width << " " << image.height << "\n-1.0\n";
    for (int y = image.height - 1; y >= 0; --y)
      for (int x = 0; x < image.width; ++x)
        stream.write(reinterpret_cast<const char*>(image.pixel(x, y)), 3 * sizeof(float));
    return file;
  }

  // Both tools on the pair, with the same thresholds (glint's defaults spelled out for idiff).
  // `glint_options`, when given, replaces `options` for glint (a threshold idiff cannot spell).
  void expect(const fs::path& actual, const fs::path& expected, const std::string& options, int glint_exit,
              int idiff_exit, const std::string& why, const std::string& glint_options = {}) {
    const std::string thresholds = options.empty() ? default_thresholds : options;
    const std::string glint_thresholds = glint_options.empty() ? thresholds : glint_options;
    const CommandRun glint = run(fmt::format("{}/glint compare --no-perceptual {} {} {}", GLINT_BINARY_DIR,
                                             actual.string(), expected.string(), dashes(glint_thresholds, "--")),
                                 folder_ / "glint.txt");
    const CommandRun idiff =
        run(fmt::format("idiff {} {} {}", dashes(thresholds, "-"), actual.string(), expected.string()),
            folder_ / "idiff.txt");
    EXPECT_EQ(glint.exit_code, glint_exit) << why << "\nglint compare said:\n" << glint.output;
    EXPECT_EQ(idiff.exit_code, idiff_exit) << why << "\nidiff said:\n" << idiff.output;
    last_glint_ = glint.output;
    last_idiff_ = idiff.output;
  }

  // "fail 0.01" -> "--fail 0.01" or "-fail 0.01": the two tools spell the same options with two or one dash.
  static std::string dashes(const std::string& thresholds, const std::string& dash) {
    std::istringstream words(thresholds);
    std::string word, out;
    bool name = true;
    while (words >> word) {
      if (!out.empty()) out += ' ';
      if (name) out += dash;
      out += word;
      name = !name;
    }
    return out;
  }

  static constexpr const char* default_thresholds =
      "fail 0.011764706 failpercent 0.01 hardfail 0.25 warn 0.003921569 warnpercent 0";
  fs::path folder_;
  std::string last_glint_, last_idiff_;
};

TEST_F(IdiffComparisonTest, IdenticalImagesPassInBoth) {
  const fs::path a = write("a.png", gradient());
  expect(a, a, "", 0, 0, "identical");
}

TEST_F(IdiffComparisonTest, AWarningIsReportedOnlyByGlint) {
  Image actual = gradient();
  nudge(actual, 4, 4, 0, 2);
  // Two levels: over --warn 1/255, under --fail 3/255. glint prints WARNING and exits 0 (a warning never fails
  // a CI step); idiff 2.4 says PASS and nothing else: it reports warnings only when something also fails.
  expect(write("a.png", actual), write("e.png", gradient()), "", 0, 0, "a warning");
  EXPECT_NE(last_glint_.find("WARNING"), std::string::npos) << last_glint_;
  EXPECT_EQ(last_idiff_.find("WARNING"), std::string::npos) << last_idiff_;
}

TEST_F(IdiffComparisonTest, FourLevelsOnOnePixelFailsInBoth) {
  Image actual = gradient();
  nudge(actual, 4, 4, 2, 4);
  expect(write("a.png", actual), write("e.png", gradient()), "", 1, 2, "1 of 768 pixels (0.13%) over 3/255");
}

TEST_F(IdiffComparisonTest, AWholeLevelThresholdIsExactInGlintOnly) {
  // Code 10 against 13: exactly 3 levels. idiff must be given 3/255 as a decimal (0.011764706, a little above
  // it) and still fails the pixel, because 13/255 - 10/255 in float comes out above that; at other codes the
  // same 3 levels pass. glint takes 3/255 itself and compares 8-bit files in whole codes.
  Image actual = gradient(), expected = gradient();
  expected.pixel(4, 4)[0] = linear_of(10);
  actual.pixel(4, 4)[0] = linear_of(13);
  expect(write("a.png", actual), write("e.png", expected),
         "fail 0.011764706 failpercent 0 hardfail 0.25 warn 0.011764706", 0, 2,
         "exactly 3 levels against a 3-level threshold", "fail 3/255 failpercent 0 hardfail 0.25 warn 3/255");
}

TEST_F(IdiffComparisonTest, AllowFailuresExcusesAHardFailureOnlyInIdiff) {
  Image actual = gradient();
  nudge(actual, 0, 0, 0, 100);
  // 100 levels on one pixel, over --hardfail 0.25. idiff 2.4 checks --allowfailures first and passes; in glint
  // --allowfailures only lifts the pixel count, never the hard limit.
  expect(write("a.png", actual), write("e.png", gradient()),
         "fail 0.011764706 failpercent 0 allowfailures 5 hardfail 0.25 warn 0.011764706", 1, 0,
         "one pixel far over the hard limit");
  EXPECT_NE(last_glint_.find("--allowfailures does not excuse"), std::string::npos) << last_glint_;
}

TEST_F(IdiffComparisonTest, ANanPixelFailsOnlyInGlint) {
  Image actual = gradient();
  actual.pixel(3, 5)[1] = std::numeric_limits<float>::quiet_NaN();
  // idiff 2.4 counts no error for a NaN (its difference is NaN, and NaN > threshold is false) and passes;
  // glint makes it a verdict of its own, with the position.
  expect(write_pfm("a.pfm", actual), write_pfm("e.pfm", gradient()), "", 1, 0, "a NaN pixel");
  EXPECT_NE(last_glint_.find("ACTUAL has NaN at pixel (x 3, y 5) channel G"), std::string::npos) << last_glint_;
}

TEST_F(IdiffComparisonTest, AnInfinitePixelFailsOnlyInGlint) {
  // What a half EXR holds where a renderer without glint's output policy wrote 65520 or more
  // (docs/dev/numerics.md, "Half floats"). idiff 2.4 passes it, as it does a NaN: it leaves non-finite values out of
  // its error counts. glint names the value and the pixel.
  Image overflow = gradient();
  overflow.pixel(6, 2)[0] = std::numeric_limits<float>::infinity();
  expect(write_pfm("a.pfm", overflow), write_pfm("e.pfm", gradient()), "", 1, 0, "an infinite pixel");
  EXPECT_NE(last_glint_.find("ACTUAL has +Inf at pixel (x 6, y 2) channel R"), std::string::npos) << last_glint_;
}

TEST_F(IdiffComparisonTest, AOnePixelShiftFailsInBoth) {
  const Image expected = gradient();
  Image actual(expected.width, expected.height);
  for (int y = 0; y < expected.height; ++y)
    for (int x = 0; x < expected.width; ++x)
      std::copy(expected.pixel(std::max(0, x - 1), y), expected.pixel(std::max(0, x - 1), y) + 4, actual.pixel(x, y));
  expect(write("a.png", actual), write("e.png", expected), "", 1, 2, "shifted by one pixel");
}

TEST_F(IdiffComparisonTest, DifferentSizesFailInBothButGlintSaysSo) {
  expect(write("a.png", gradient(32, 24)), write("e.png", gradient(33, 24)), "", 1, 2, "32x24 against 33x24");
  EXPECT_NE(last_glint_.find("sizes differ: ACTUAL is 32x24, EXPECTED 33x24"), std::string::npos) << last_glint_;
}

TEST_F(IdiffComparisonTest, RgbAgainstOpaqueRgbaPassesOnlyInGlint) {
  // A missing alpha channel means opaque in glint; idiff compares the channel counts and fails the pair.
  expect(write("a.png", gradient(), false), write("e.png", gradient(), true), "", 0, 2, "RGB against opaque RGBA");
}

TEST_F(IdiffComparisonTest, ColourUnderZeroAlphaIsIgnoredByBoth) {
  // Both compare premultiplied colour (OpenImageIO associates a PNG's alpha on reading): what hides under alpha 0
  // is not a difference.
  Image actual = gradient(), expected = gradient();
  for (int x = 0; x < 32; ++x) {
    actual.pixel(x, 7)[3] = expected.pixel(x, 7)[3] = 0.0f;
    actual.pixel(x, 7)[0] = 1.0f;
  }
  expect(write("a.png", actual, true), write("e.png", expected, true), "", 0, 0, "colour under alpha 0");
}

TEST_F(IdiffComparisonTest, ABlankImageFailsOnlyInGlintUnderALooseTolerance) {
  // A loose tolerance, as a golden of a noisy scene might carry: a black frame slips through idiff when the
  // image is dark enough; glint checks for a blank ACTUAL first.
  Image dark = gradient();
  for (float& v : dark.rgba) v = std::min(v, 0.05f);
  for (std::size_t i = 3; i < dark.rgba.size(); i += 4) dark.rgba[i] = 1.0f;
  Image black(dark.width, dark.height);
  for (std::size_t i = 3; i < black.rgba.size(); i += 4) black.rgba[i] = 1.0f;
  expect(write("a.png", black), write("e.png", dark), "fail 0.3 failpercent 0 hardfail 1 warn 0.3", 1, 0,
         "a black frame against a dark golden");
  EXPECT_NE(last_glint_.find("ACTUAL is blank"), std::string::npos) << last_glint_;
}

TEST_F(IdiffComparisonTest, AnUnreadableInputIsNotADifference) {
  const fs::path missing = folder_ / "missing.png";
  expect(write("a.png", gradient()), missing, "", 3, 4, "a missing golden");
}

}  // namespace
}  // namespace glint
