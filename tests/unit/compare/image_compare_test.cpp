// The comparator on generated images: each case says what verdict the semantics of
// docs/compare.md, "Comparing images" demand.
#include "renderer/compare/image_compare.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "renderer/base/errors.h"
#include "renderer/compare/compare_report.h"
#include "renderer/image/color.h"
#include "tests/compare/generated_images.h"

namespace glint {
namespace {

// What an 8-bit sRGB PNG holding these codes reads as.
ImageFileInfo png8(bool alpha = false) {
  return ImageFileInfo{"png", 3, alpha, 8, false, Transfer::srgb, 2.2, false};
}
ImageFileInfo exr_half(bool alpha = false) {
  return ImageFileInfo{"exr", 3, alpha, 16, true, Transfer::gamma, 1.0, alpha};
}

using test::gradient;
using test::linear_of;
using test::nudge;

ComparedImage as_png(Image image, bool alpha = false) {
  return {std::move(image), png8(alpha), "image.png"};
}
ComparedImage as_exr(Image image, bool alpha = false) {
  return {std::move(image), exr_half(alpha), "image.exr"};
}

CompareThresholds fast_defaults() {
  CompareThresholds thresholds;
  thresholds.perceptual_metrics = false;
  return thresholds;
}

TEST(ImageCompareTest, IdenticalImagesPassWithZeroErrorAndNoPsnr) {
  const CompareResult result = compare_images(as_png(gradient()), as_png(gradient()), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::pass);
  EXPECT_EQ(result.message, "identical");
  EXPECT_EQ(result.metrics.max_colour.error, 0.0);
  EXPECT_FALSE(result.metrics.psnr.has_value());
  EXPECT_EQ(result.metrics.histogram[0], 32 * 24);
  EXPECT_TRUE(result.metrics.integer_levels);
}

TEST(ImageCompareTest, OneLevelOnOnePixelPassesWithoutWarningAtTheDefaults) {
  Image actual = gradient();
  nudge(actual, 5, 6, 1, 1);
  const CompareResult result = compare_images(as_png(actual), as_png(gradient()), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::pass);
  EXPECT_NEAR(result.metrics.max_colour.error * 255.0, 1.0, 1e-9);
  EXPECT_EQ(result.metrics.max_colour.x, 5);
  EXPECT_EQ(result.metrics.max_colour.y, 6);
  EXPECT_EQ(result.metrics.max_colour.channel, 1);
  EXPECT_EQ(result.metrics.histogram[1], 1);
  ASSERT_TRUE(result.metrics.psnr.has_value());
  // One error of 1/255 in 3 * 768 samples: MSE = (1/255)^2 / 2304.
  EXPECT_NEAR(*result.metrics.psnr, 10.0 * std::log10(2304.0 * 255.0 * 255.0), 1e-6);
}

TEST(ImageCompareTest, ExactlyTheThresholdIsNotOverItInWholeLevels) {
  // Three levels against --fail 3/255: the error is computed from decoded floats, yet must count as exactly 3.
  Image actual = gradient();
  for (int x = 0; x < 32; ++x) nudge(actual, x, 10, 0, 3);
  CompareThresholds thresholds = fast_defaults();
  thresholds.fail_percent = 0.0;
  const CompareResult at = compare_images(as_png(actual), as_png(gradient()), thresholds);
  EXPECT_EQ(at.metrics.failing, 0);
  EXPECT_EQ(at.verdict, Verdict::warn);  // over --warn 1/255, so printed, exit 0
  thresholds.fail = 2.0 / 255.0;
  EXPECT_EQ(compare_images(as_png(actual), as_png(gradient()), thresholds).metrics.failing, 32);
}

TEST(ImageCompareTest, FourLevelsOnOnePixelFailsOnlyWhenNoPixelMayFail) {
  Image actual = gradient();
  nudge(actual, 3, 3, 2, 4);
  CompareThresholds thresholds = fast_defaults();
  // 1 pixel of 768 is 0.13%: more than the default 0.01%.
  const CompareResult strict = compare_images(as_png(actual), as_png(gradient()), thresholds);
  EXPECT_EQ(strict.verdict, Verdict::fail);
  EXPECT_EQ(strict.reason, FailureReason::too_many_failures);
  EXPECT_EQ(strict.metrics.failing, 1);
  thresholds.allow_failures = 1;
  EXPECT_EQ(compare_images(as_png(actual), as_png(gradient()), thresholds).verdict, Verdict::warn);
  thresholds.allow_failures = 0;
  thresholds.fail_percent = 0.2;
  EXPECT_EQ(compare_images(as_png(actual), as_png(gradient()), thresholds).verdict, Verdict::warn);
}

TEST(ImageCompareTest, AllowFailuresNeverOverridesHardFail) {
  Image actual = gradient();
  nudge(actual, 0, 0, 0, 100);  // 100 levels: over --hardfail 0.25 (63.75 levels)
  CompareThresholds thresholds = fast_defaults();
  thresholds.allow_failures = 1000;
  thresholds.fail_percent = 100.0;
  const CompareResult result = compare_images(as_png(actual), as_png(gradient()), thresholds);
  EXPECT_EQ(result.verdict, Verdict::fail);
  EXPECT_EQ(result.reason, FailureReason::hard_fail);
  EXPECT_NE(result.message.find("--allowfailures does not excuse"), std::string::npos) << result.message;
}

TEST(ImageCompareTest, ANanInActualFailsWithItsPosition) {
  Image actual = gradient();
  actual.pixel(7, 2)[1] = std::numeric_limits<float>::quiet_NaN();
  const CompareResult result = compare_images(as_exr(actual), as_exr(gradient()), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::fail);
  EXPECT_EQ(result.reason, FailureReason::nonfinite);
  EXPECT_EQ(result.message, fmt::format("ACTUAL has NaN at pixel (x 7, y 2) channel G where EXPECTED has {:g}",
                                        gradient().pixel(7, 2)[1]));
  EXPECT_FALSE(result.pixels_compared);
}

TEST(ImageCompareTest, TheSameNanInBothImagesIsNoDifference) {
  Image actual = gradient();
  actual.pixel(1, 1)[0] = std::numeric_limits<float>::quiet_NaN();
  actual.pixel(2, 1)[2] = std::numeric_limits<float>::infinity();
  const CompareResult result = compare_images(as_exr(actual), as_exr(actual), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::pass);
  EXPECT_EQ(result.metrics.max_colour.error, 0.0);
}

TEST(ImageCompareTest, AnInfinityOfTheOtherSignIsADifference) {
  Image actual = gradient(), expected = gradient();
  actual.pixel(4, 4)[0] = -std::numeric_limits<float>::infinity();
  expected.pixel(4, 4)[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(compare_images(as_exr(actual), as_exr(expected), fast_defaults()).reason, FailureReason::nonfinite);
  // A NaN only in EXPECTED is a broken golden: also its own verdict.
  Image golden = gradient();
  golden.pixel(0, 3)[3] = std::numeric_limits<float>::quiet_NaN();
  const CompareResult broken = compare_images(as_exr(gradient()), as_exr(golden), fast_defaults());
  EXPECT_EQ(broken.reason, FailureReason::nonfinite);
  EXPECT_EQ(broken.message.rfind("EXPECTED has NaN at pixel (x 0, y 3) channel A", 0), 0u) << broken.message;
}

TEST(ImageCompareTest, AShiftByOnePixelFails) {
  const Image expected = gradient();
  Image actual(expected.width, expected.height);
  for (int y = 0; y < expected.height; ++y) {
    for (int x = 0; x < expected.width; ++x) {
      const float* from = expected.pixel(std::max(0, x - 1), y);
      std::copy(from, from + 4, actual.pixel(x, y));
    }
  }
  const CompareResult result = compare_images(as_png(actual), as_png(expected), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::fail);
  EXPECT_GT(result.metrics.failing, 700);  // every column's step of 7 or 11 levels
}

TEST(ImageCompareTest, DifferentSizesAreTheirOwnVerdictWithoutPixelCounts) {
  const CompareResult result = compare_images(as_png(gradient(32, 24)), as_png(gradient(32, 25)), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::fail);
  EXPECT_EQ(result.reason, FailureReason::size_mismatch);
  EXPECT_EQ(result.message, "sizes differ: ACTUAL is 32x24, EXPECTED 32x25; no pixels were compared");
  EXPECT_FALSE(result.pixels_compared);
  EXPECT_TRUE(result.pixel_error.empty());
}

TEST(ImageCompareTest, GrayAgainstRgbIsAChannelMismatch) {
  ComparedImage gray = as_png(gradient());
  gray.info.color_channels = 1;
  const CompareResult result = compare_images(gray, as_png(gradient()), fast_defaults());
  EXPECT_EQ(result.reason, FailureReason::channel_mismatch);
  EXPECT_NE(result.message.find("1 colour channel (gray)"), std::string::npos) << result.message;
}

TEST(ImageCompareTest, RgbAgainstOpaqueRgbaPassesWithAWarning) {
  // A missing alpha channel means opaque (idiff 2.4 reads it as 0, failing every pixel).
  const CompareResult result = compare_images(as_png(gradient(), false), as_png(gradient(), true), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::pass);
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_EQ(result.warnings[0], "ACTUAL has no alpha channel: its alpha is taken as opaque");
}

TEST(ImageCompareTest, RgbAgainstRgbaWithTransparentPixelsFails) {
  Image expected = gradient();
  for (int x = 0; x < 32; ++x) expected.pixel(x, 0)[3] = 0.0f;
  const CompareResult result = compare_images(as_png(gradient(), false), as_png(expected, true), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::fail);
  EXPECT_EQ(result.reason, FailureReason::hard_fail);  // opaque <-> transparent
  EXPECT_EQ(result.metrics.alpha_coverage_flips, 32);
}

TEST(ImageCompareTest, StraightColourUnderZeroAlphaIsNothing) {
  // A straight file (PNG) cannot hold colour where alpha is 0: in the encoded space it compares as 0.
  Image actual = gradient(), expected = gradient();
  for (Image* image : {&actual, &expected}) image->pixel(9, 9)[3] = 0.0f;
  actual.pixel(9, 9)[0] = 1.0f;
  expected.pixel(9, 9)[0] = 0.0f;
  const CompareResult result = compare_images(as_png(actual, true), as_png(expected, true), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::pass);
  EXPECT_EQ(result.metrics.max_colour.error, 0.0);
}

TEST(ImageCompareTest, PremultipliedColourUnderZeroAlphaCounts) {
  // In an EXR, colour at alpha 0 is light added without covering (premultiplied): compared as it is.
  Image actual = gradient(), expected = gradient();
  for (Image* image : {&actual, &expected}) image->pixel(9, 9)[3] = 0.0f;
  actual.pixel(9, 9)[0] = 0.5f;
  expected.pixel(9, 9)[0] = 0.0f;
  const CompareResult result = compare_images(as_exr(actual, true), as_exr(expected, true), fast_defaults());
  EXPECT_EQ(result.verdict, Verdict::fail);
  EXPECT_FLOAT_EQ(result.metrics.max_colour.error, 0.5);
}

TEST(ImageCompareTest, HalfCoveredExrIsNotMultipliedByAlphaAgain) {
  // EXR colour is premultiplied already: 0.5 at alpha 0.5 against 0.25 at alpha 0.5 differs by 0.25, not 0.125.
  Image actual = gradient(), expected = gradient();
  for (Image* image : {&actual, &expected}) image->pixel(3, 3)[3] = 0.5f;
  actual.pixel(3, 3)[0] = 0.5f;
  expected.pixel(3, 3)[0] = 0.25f;
  const CompareResult result = compare_images(as_exr(actual, true), as_exr(expected, true), fast_defaults());
  EXPECT_FLOAT_EQ(result.metrics.max_colour.error, 0.25);
}

TEST(ImageCompareTest, HalfCoverageComparesColourTimesAlpha) {
  // Straight colour 200 at alpha 128/255 against 204 at the same alpha: premultiplied the difference is
  // 4 * 128 / 255 = 2.01 levels, under --fail 3/255; straight it would be 4 levels and fail.
  // Images are premultiplied (docs/dev/architecture.md, "Alpha"), as read_image returns a straight PNG.
  Image actual = gradient(), expected = gradient();
  const float alpha = 128.0f / 255.0f;
  for (Image* image : {&actual, &expected}) {
    float* p = image->pixel(2, 2);
    for (int c = 0; c < 3; ++c) p[c] *= alpha;
    p[3] = alpha;
  }
  actual.pixel(2, 2)[0] = linear_of(200) * alpha;
  expected.pixel(2, 2)[0] = linear_of(204) * alpha;
  CompareThresholds thresholds = fast_defaults();
  thresholds.fail_percent = 0.0;
  const CompareResult result = compare_images(as_png(actual, true), as_png(expected, true), thresholds);
  EXPECT_EQ(result.metrics.failing, 0);
  EXPECT_NEAR(result.metrics.max_colour.error * 255.0, 4.0 * 128.0 / 255.0, 1e-9);
}

TEST(ImageCompareTest, AlphaIsJudgedApartFromColour) {
  // The same premultiplied colour (black) with alpha 250 against 255: colour equal, alpha 5 levels apart and a
  // coverage change from opaque to partial.
  Image actual = gradient(), expected = gradient();
  for (Image* image : {&actual, &expected}) std::fill(image->pixel(6, 1), image->pixel(6, 1) + 3, 0.0f);
  actual.pixel(6, 1)[3] = 250.0f / 255.0f;
  const CompareResult result = compare_images(as_png(actual, true), as_png(expected, true), fast_defaults());
  EXPECT_EQ(result.metrics.max_colour.error, 0.0);
  EXPECT_NEAR(result.metrics.max_alpha.error * 255.0, 5.0, 1e-9);
  EXPECT_EQ(result.metrics.alpha_coverage_changes, 1);
  EXPECT_EQ(result.metrics.alpha_coverage_flips, 0);
  EXPECT_EQ(result.verdict, Verdict::fail);
}

TEST(ImageCompareTest, APartialToPartialAlphaChangeUnderTheThresholdPasses) {
  Image actual = gradient(), expected = gradient();
  actual.pixel(6, 1)[3] = 100.0f / 255.0f;
  expected.pixel(6, 1)[3] = 101.0f / 255.0f;
  for (Image* image : {&actual, &expected}) std::fill(image->pixel(6, 1), image->pixel(6, 1) + 3, 0.0f);
  const CompareResult result = compare_images(as_png(actual, true), as_png(expected, true), fast_defaults());
  EXPECT_EQ(result.metrics.alpha_coverage_changes, 0);
  EXPECT_EQ(result.verdict, Verdict::pass);
}

TEST(ImageCompareTest, ABlankActualAgainstAStructuredGoldenIsItsOwnVerdict) {
  Image blank(32, 24);
  const CompareResult result = compare_images(as_png(blank), as_png(gradient()), fast_defaults());
  EXPECT_EQ(result.reason, FailureReason::blank);
  // Blank against blank is simply identical.
  EXPECT_EQ(compare_images(as_png(blank), as_png(blank), fast_defaults()).verdict, Verdict::pass);
}

TEST(ImageCompareTest, FloatImagesAreComparedInLinearValuesWithHdrKept) {
  Image actual = gradient(), expected = gradient();
  actual.pixel(0, 0)[0] = 100.0f;
  expected.pixel(0, 0)[0] = 102.0f;
  CompareThresholds thresholds = fast_defaults();
  const CompareResult linear = compare_images(as_exr(actual), as_exr(expected), thresholds);
  EXPECT_EQ(linear.metrics.space, ErrorSpace::linear);
  EXPECT_EQ(linear.reason, FailureReason::hard_fail);  // 2.0 over 0.25
  EXPECT_EQ(linear.metrics.histogram[256], 1);         // over 255 levels
  // --failrelative: 2 in ~101 is 1.98% relative; with the hard limit lifted, a 2% relative threshold excuses it.
  thresholds.hard_fail = std::numeric_limits<double>::infinity();
  thresholds.fail_relative = 0.02;
  EXPECT_EQ(compare_images(as_exr(actual), as_exr(expected), thresholds).metrics.failing, 0);
  thresholds.fail_relative = 0.005;
  EXPECT_EQ(compare_images(as_exr(actual), as_exr(expected), thresholds).metrics.failing, 1);
  // Encoded, both clamp to white: no difference.
  thresholds.space = ErrorSpace::encoded;
  EXPECT_EQ(compare_images(as_exr(actual), as_exr(expected), thresholds).metrics.max_colour.error, 0.0);
}

TEST(ImageCompareTest, AnExrMeetsAPngInThePngsCodes) {
  const CompareResult result = compare_images(as_png(gradient()), as_exr(gradient()), fast_defaults());
  EXPECT_EQ(result.metrics.space, ErrorSpace::encoded);
  EXPECT_FALSE(result.metrics.integer_levels);
  EXPECT_LT(result.metrics.max_colour.error, 1e-6);
  EXPECT_EQ(result.verdict, Verdict::pass);
}

TEST(ImageCompareTest, HeatMapAndMaskMarkTheFailingPixelVisibly) {
  Image actual = gradient(64, 64), expected = gradient(64, 64);
  nudge(actual, 20, 30, 0, 40);
  const CompareResult result = compare_images(as_png(actual), as_png(expected), fast_defaults());
  ASSERT_EQ(result.verdict, Verdict::fail);
  const Image mask = failure_mask(result, expected);
  EXPECT_EQ(mask.pixel(20, 30)[0], 1.0f);
  EXPECT_EQ(mask.pixel(20, 30)[1], 0.0f);
  // Dilated: the neighbours are red too, and a pixel two away is the dimmed expected image.
  EXPECT_GT(mask.pixel(21, 31)[0], 0.4f);
  EXPECT_EQ(mask.pixel(21, 31)[1], 0.0f);
  EXPECT_LT(mask.pixel(22, 30)[0], expected.pixel(22, 30)[0] + 1e-6f);
  const Image heat = heat_map(result, "inferno");
  // inferno is black at 0: unchanged pixels stay (near) black, the failing one is bright.
  EXPECT_LT(heat.pixel(0, 0)[0] + heat.pixel(0, 0)[1] + heat.pixel(0, 0)[2], 0.01f);
  EXPECT_GT(heat.pixel(20, 30)[0], 0.2f);
  EXPECT_THROW(heat_map(result, "no-such-map"), UsageError);
}

TEST(ImageCompareTest, TheReportCarriesVerdictThresholdsAndMetrics) {
  Image actual = gradient();
  nudge(actual, 1, 2, 0, 2);
  const ComparedImage a = as_png(actual), e = as_png(gradient());
  const CompareThresholds thresholds = fast_defaults();
  const CompareResult result = compare_images(a, e, thresholds);
  const nlohmann::json report = compare_report(result, thresholds, a, e);
  EXPECT_EQ(report["verdict"], "warn");
  EXPECT_EQ(report["reason"], "none");
  EXPECT_DOUBLE_EQ(report["thresholds"]["fail"].get<double>(), 3.0 / 255.0);
  EXPECT_TRUE(report["thresholds"]["hardwarn"].is_null());  // infinite
  EXPECT_NEAR(report["metrics"]["max_error"]["levels"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(report["metrics"]["histogram_levels"], nlohmann::json::parse("[[0, 767], [2, 1]]"));
  EXPECT_EQ(report["metrics"]["over_threshold"]["warn"]["pixels"], 1);
  EXPECT_TRUE(report["metrics"]["ssim"].is_null());  // perceptual metrics off
  const CompareResult sized = compare_images(as_png(gradient(2, 2)), e, thresholds);
  EXPECT_TRUE(compare_report(sized, thresholds, as_png(gradient(2, 2)), e)["metrics"].is_null());
}

TEST(ImageCompareTest, PerceptualMetricsAreOneAndZeroForIdenticalImagesAndMoveForAShift) {
  CompareThresholds thresholds = fast_defaults();
  thresholds.perceptual_metrics = true;
  const CompareResult same = compare_images(as_png(gradient()), as_png(gradient()), thresholds);
  ASSERT_TRUE(same.metrics.ssim && same.metrics.flip);
  EXPECT_EQ(*same.metrics.ssim, 1.0);
  EXPECT_EQ(same.metrics.flip->max, 0.0);
  Image actual = gradient();
  nudge(actual, 10, 10, 1, 60);
  const CompareResult changed = compare_images(as_png(actual), as_png(gradient()), thresholds);
  ASSERT_TRUE(changed.metrics.ssim && changed.metrics.flip);
  EXPECT_LT(*changed.metrics.ssim, 1.0);
  EXPECT_GT(changed.metrics.flip->max, 0.05);
  // FLIP's worst pixel is the changed one.
  EXPECT_EQ(changed.metrics.flip->x, 10);
  EXPECT_EQ(changed.metrics.flip->y, 10);
}

TEST(ImageCompareTest, ThresholdsAreDescribedInLevelsWhenWhole) {
  EXPECT_EQ(describe_threshold(3.0 / 255.0), "3/255");
  EXPECT_EQ(describe_threshold(0.25), "0.25");
  EXPECT_EQ(describe_threshold(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace glint
