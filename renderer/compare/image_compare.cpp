#include "renderer/compare/image_compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/compare/image_metrics.h"
#include "renderer/image/color.h"

namespace glint {
namespace {

// Thresholds are compared with this much slack, so that an error of exactly 3 levels computed as
// (c1 - c2) / 255 is not "over 3/255" because of the last bit of a division.
bool exceeds(double error, double threshold) {
  return error > threshold + 1e-9 * std::max(1.0, threshold);
}

std::string channel_description(const ImageFileInfo& info) {
  return fmt::format("{} colour channel{} ({}){}", info.color_channels, info.color_channels == 1 ? "" : "s",
                     info.color_channels == 1 ? "gray" : "RGB", info.has_alpha ? " and alpha" : "");
}

// How one image's premultiplied linear values (docs/dev/architecture.md, "Alpha") become the numbers that are
// compared: premultiplied colour in the linear space; in the encoded space the straight colour encoded (and snapped
// to the file's codes where the file stores it so), then multiplied by alpha.
struct Conversion {
  ErrorSpace space;
  bool quantise;        // snap alpha, and straight encoded colour, to the file's own codes (integer files)
  bool straight_codes;  // the file's colour codes are straight (PNG, unassociated TIFF): they are snapped
  double max_code;      // 255 or 65535
  Transfer transfer;    // the encoding curve in the encoded space
  double gamma;

  // `alpha` as read; `snapped_alpha` is alpha(alpha).
  double colour(double premultiplied, double alpha, double snapped_alpha) const {
    if (space == ErrorSpace::linear) return premultiplied;
    const double straight = alpha > 0.0 ? premultiplied / alpha : 0.0;
    const double clamped = std::clamp(straight, 0.0, 1.0);
    const double encoded = transfer == Transfer::srgb ? srgb_encode(clamped) : gamma_encode(clamped, gamma);
    return (quantise && straight_codes ? std::round(encoded * max_code) / max_code : encoded) * snapped_alpha;
  }
  double alpha(double value) const { return quantise ? std::round(value * max_code) / max_code : value; }
};

Conversion conversion_for(const ImageFileInfo& self, const ImageFileInfo& other, ErrorSpace space) {
  Conversion conversion{space, false, !self.associated_alpha, 255.0, Transfer::srgb, 2.2};
  if (!self.floating_point) {
    conversion.quantise = true;
    conversion.max_code = self.bits == 16 ? 65535.0 : 255.0;
    conversion.transfer = self.transfer;
    conversion.gamma = self.gamma;  // colour() ignores all of these in the linear space; alpha is snapped in both
  } else if (!other.floating_point) {
    // A float file meets an integer one in that file's encoding.
    conversion.transfer = other.transfer;
    conversion.gamma = other.gamma;
  }
  return conversion;
}

enum class Coverage { transparent, partial, opaque };

Coverage coverage(double alpha) {
  if (alpha <= 0.0) return Coverage::transparent;
  return alpha >= 1.0 ? Coverage::opaque : Coverage::partial;
}

bool same_nonfinite(float a, float b) {
  if (std::isnan(a)) return std::isnan(b);
  return std::isinf(a) && a == b;
}

std::string value_text(float value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  return fmt::format("{:g}", value);
}

// The first channel that is NaN or infinite in one image and not the same in the other, or an empty string.
std::string nonfinite_difference(const ComparedImage& actual, const ComparedImage& expected) {
  const Image& a = actual.image;
  const Image& e = expected.image;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const float* pa = a.pixel(x, y);
      const float* pe = e.pixel(x, y);
      for (int c = 0; c < 4; ++c) {
        const bool bad_a = !std::isfinite(pa[c]);
        const bool bad_e = !std::isfinite(pe[c]);
        if (!bad_a && !bad_e) continue;
        if (same_nonfinite(pa[c], pe[c])) continue;
        const bool actual_side = bad_a;
        return fmt::format("{} has {} at pixel (x {}, y {}) channel {} where {} has {}",
                           actual_side ? "ACTUAL" : "EXPECTED", value_text(actual_side ? pa[c] : pe[c]), x, y,
                           channel_name(c), actual_side ? "EXPECTED" : "ACTUAL",
                           value_text(actual_side ? pe[c] : pa[c]));
      }
    }
  }
  return {};
}

bool is_blank(const Image& image) {
  const float* first = image.pixel(0, 0);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    if (!std::equal(first, first + 4, image.rgba.data() + i)) return false;
  }
  return true;
}

std::string percent_text(double percent) {
  return fmt::format("{:.4g}%", percent);
}

// A verdict, its reason and its one-line message: what a pre-check or the verdict step decides.
struct Judgement {
  Verdict verdict = Verdict::pass;
  FailureReason reason = FailureReason::none;
  std::string message;
};

// Step 1, the pre-checks: sizes, colour channels, NaN/Inf and a blank ACTUAL, in that order. Each is a verdict of
// its own, decided before any pixel is measured; none when the pixels are to be measured.
std::optional<Judgement> pre_check(const ComparedImage& actual, const ComparedImage& expected) {
  const Image& a = actual.image;
  const Image& e = expected.image;
  if (a.width != e.width || a.height != e.height) {
    return Judgement{Verdict::fail, FailureReason::size_mismatch,
                     fmt::format("sizes differ: ACTUAL is {}x{}, EXPECTED {}x{}; no pixels were compared", a.width,
                                 a.height, e.width, e.height)};
  }
  if (actual.info.color_channels != expected.info.color_channels) {
    return Judgement{Verdict::fail, FailureReason::channel_mismatch,
                     fmt::format("channels differ: ACTUAL has {}, EXPECTED {}; no pixels were compared",
                                 channel_description(actual.info), channel_description(expected.info))};
  }
  if (std::string difference = nonfinite_difference(actual, expected); !difference.empty())
    return Judgement{Verdict::fail, FailureReason::nonfinite, std::move(difference)};
  if (is_blank(a) && !is_blank(e)) {
    const float* p = a.pixel(0, 0);
    return Judgement{Verdict::fail, FailureReason::blank,
                     fmt::format("ACTUAL is blank (every pixel is ({:g}, {:g}, {:g}, {:g})) and EXPECTED is not", p[0],
                                 p[1], p[2], p[3])};
  }
  return std::nullopt;
}

// What the measurement step hands on: every metric, the per-pixel maps behind the heat map and the mask, and the
// warnings about how the two files were made comparable.
struct Measurement {
  CompareMetrics metrics;
  std::vector<std::string> warnings;
  std::vector<float> pixel_error;
  std::vector<unsigned char> failed;
};

ErrorSpace error_space(ErrorSpace requested, const ImageFileInfo& actual, const ImageFileInfo& expected) {
  if (requested != ErrorSpace::automatic) return requested;
  return actual.floating_point && expected.floating_point ? ErrorSpace::linear : ErrorSpace::encoded;
}

// What the comparison of these two files in this space assumes or cannot see: printed even when it passes.
std::vector<std::string> comparability_warnings(ErrorSpace space, const ImageFileInfo& actual,
                                                const ImageFileInfo& expected) {
  std::vector<std::string> warnings;
  if (actual.has_alpha != expected.has_alpha) {
    warnings.push_back(
        fmt::format("{} has no alpha channel: its alpha is taken as opaque", actual.has_alpha ? "EXPECTED" : "ACTUAL"));
  }
  if (space == ErrorSpace::encoded && !actual.floating_point && !expected.floating_point &&
      actual.bits != expected.bits) {
    warnings.push_back(
        fmt::format("ACTUAL has {} bits per channel and EXPECTED {}: compared in encoded values, not in whole codes",
                    actual.bits, expected.bits));
  }
  if (space == ErrorSpace::encoded && (actual.floating_point || expected.floating_point)) {
    warnings.emplace_back(
        "a float image is compared with an integer one: its values are encoded and clamped to [0, 1] first, so "
        "differences above white are not seen");
  }
  return warnings;
}

// How each image's values become the compared numbers, and the thresholds they are held against.
struct PixelComparison {
  Conversion to_actual, to_expected;
  const CompareThresholds& thresholds;
};

// One pixel's largest colour or alpha error, and which thresholds it crosses.
struct PixelOutcome {
  double worst = 0.0;
  bool fails = false, warns = false, hard_fails = false, hard_warns = false;
};

// Sums over every colour sample, for the mean error, RMSE and PSNR.
struct ErrorSums {
  double sum = 0.0, sum_squares = 0.0;
};

// One pixel, colour (premultiplied by alpha) and alpha separately: records its largest errors and coverage change
// in `metrics` and adds its colour errors to `sums`.
PixelOutcome measure_pixel(const PixelComparison& comparison, int x, int y, const float* pa, const float* pe,
                           CompareMetrics& metrics, ErrorSums& sums) {
  const CompareThresholds& thresholds = comparison.thresholds;
  const auto over = [](double error, double absolute, double relative, double mean) {
    return exceeds(error, absolute) && (relative <= 0.0 || exceeds(error, relative * mean));
  };
  const auto finite_or_zero = [](float v) { return std::isfinite(v) ? static_cast<double>(v) : 0.0; };
  const double read_alpha_a = finite_or_zero(pa[3]);
  const double read_alpha_e = finite_or_zero(pe[3]);
  const double alpha_a = comparison.to_actual.alpha(read_alpha_a);
  const double alpha_e = comparison.to_expected.alpha(read_alpha_e);
  bool fails = false, warns = false, hard_fails = false, hard_warns = false;
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double va = comparison.to_actual.colour(finite_or_zero(pa[c]), read_alpha_a, alpha_a);
    const double ve = comparison.to_expected.colour(finite_or_zero(pe[c]), read_alpha_e, alpha_e);
    const double error = std::abs(va - ve);
    const double mean = 0.5 * (std::abs(va) + std::abs(ve));
    sums.sum += error;
    sums.sum_squares += error * error;
    worst = std::max(worst, error);
    fails = fails || over(error, thresholds.fail, thresholds.fail_relative, mean);
    warns = warns || over(error, thresholds.warn, thresholds.warn_relative, mean);
    hard_fails = hard_fails || exceeds(error, thresholds.hard_fail);
    hard_warns = hard_warns || exceeds(error, thresholds.hard_warn);
    if (error > metrics.max_colour.error) metrics.max_colour = {error, x, y, c, va, ve};
  }
  const double alpha_error = std::abs(alpha_a - alpha_e);
  if (alpha_error > metrics.max_alpha.error) metrics.max_alpha = {alpha_error, x, y, 3, alpha_a, alpha_e};
  worst = std::max(worst, alpha_error);
  fails = fails || exceeds(alpha_error, thresholds.fail);
  warns = warns || exceeds(alpha_error, thresholds.warn);
  hard_fails = hard_fails || exceeds(alpha_error, thresholds.hard_fail);
  hard_warns = hard_warns || exceeds(alpha_error, thresholds.hard_warn);
  const Coverage coverage_a = coverage(alpha_a);
  const Coverage coverage_e = coverage(alpha_e);
  if (coverage_a != coverage_e) {
    // Geometry appearing or vanishing is a failure whatever its size in alpha; a full flip between
    // transparent and opaque is a hard one.
    ++metrics.alpha_coverage_changes;
    fails = warns = true;
    if (coverage_a != Coverage::partial && coverage_e != Coverage::partial) {
      ++metrics.alpha_coverage_flips;
      hard_fails = true;
    }
  }
  return {worst, fails, warns, hard_fails, hard_warns};
}

// The per-pixel error pass: the maxima, the counts over each threshold, the histogram, mean, RMSE and PSNR, and
// the per-pixel maps.
void measure_pixels(const Image& a, const Image& e, const PixelComparison& comparison, Measurement& measurement) {
  CompareMetrics& metrics = measurement.metrics;
  const auto pixel_count = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  metrics.pixels = static_cast<long>(pixel_count);
  measurement.pixel_error.assign(pixel_count, 0.0f);
  measurement.failed.assign(pixel_count, 0);
  ErrorSums sums;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const PixelOutcome pixel = measure_pixel(comparison, x, y, a.pixel(x, y), e.pixel(x, y), metrics, sums);
      const std::size_t index =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) + static_cast<std::size_t>(x);
      measurement.pixel_error[index] = static_cast<float>(pixel.worst);
      measurement.failed[index] = pixel.fails ? 1 : 0;
      metrics.failing += pixel.fails;
      metrics.warning += pixel.warns;
      metrics.hard_failing += pixel.hard_fails;
      metrics.hard_warning += pixel.hard_warns;
      const double levels = std::round(pixel.worst * 255.0);
      ++metrics.histogram[levels > 255.0 ? 256 : static_cast<std::size_t>(levels)];
    }
  }
  const double samples = 3.0 * static_cast<double>(pixel_count);
  metrics.mean_error = sums.sum / samples;
  metrics.rmse = std::sqrt(sums.sum_squares / samples);
  if (sums.sum_squares > 0.0) metrics.psnr = 10.0 * std::log10(1.0 / (sums.sum_squares / samples));
}

void add_perceptual_metrics(const Image& a, const Image& e, CompareMetrics& metrics) {
  // Both on the display-encoded images (premultiplied, clamped, sRGB): what a viewer of the two files sees.
  const DisplayImage shown_actual = to_display(a);
  const DisplayImage shown_expected = to_display(e);
  metrics.ssim = ssim(shown_actual, shown_expected).mean;
  const FlipResult flip = ldr_flip(shown_expected, shown_actual);
  metrics.flip = CompareMetrics::Flip{flip.mean, flip.max, flip.max_x, flip.max_y};
}

// Step 2, the measurement: every pixel in the error space the thresholds ask for (automatic: the files' kind),
// then SSIM and FLIP unless they are off.
Measurement measure(const ComparedImage& actual, const ComparedImage& expected, const CompareThresholds& thresholds) {
  Measurement measurement;
  const ErrorSpace space = error_space(thresholds.space, actual.info, expected.info);
  measurement.metrics.space = space;
  measurement.metrics.integer_levels = space == ErrorSpace::encoded && !actual.info.floating_point &&
                                       !expected.info.floating_point && actual.info.bits == 8 &&
                                       expected.info.bits == 8;
  measurement.warnings = comparability_warnings(space, actual.info, expected.info);
  const PixelComparison comparison{conversion_for(actual.info, expected.info, space),
                                   conversion_for(expected.info, actual.info, space), thresholds};
  measure_pixels(actual.image, expected.image, comparison, measurement);
  if (thresholds.perceptual_metrics) add_perceptual_metrics(actual.image, expected.image, measurement.metrics);
  return measurement;
}

// "max error 3/255 at (x 1, y 2) channel R: 0.5 vs 0.488", of the larger of the colour and alpha maxima.
std::string worst_error_text(const CompareMetrics& metrics) {
  const PixelError& worst = metrics.max_alpha.error > metrics.max_colour.error ? metrics.max_alpha : metrics.max_colour;
  return fmt::format("max error {} at (x {}, y {}) channel {}: {:g} vs {:g}", describe_threshold(worst.error), worst.x,
                     worst.y, channel_name(worst.channel), worst.actual, worst.expected);
}

// "; N pixels change coverage ...", or nothing when none do.
std::string coverage_text(const CompareMetrics& metrics) {
  if (metrics.alpha_coverage_changes == 0) return {};
  return fmt::format("; {} pixels change coverage (transparent/partial/opaque), {} of them fully",
                     metrics.alpha_coverage_changes, metrics.alpha_coverage_flips);
}

// Step 3, the verdict: the image-wide thresholds applied to the metrics. A hard failure first (no allowance
// excuses it), then too many failing pixels, then the warnings; else a pass.
Judgement judge(const CompareMetrics& metrics, const CompareThresholds& thresholds) {
  const double pixels = static_cast<double>(metrics.pixels);
  const double failing_percent = 100.0 * static_cast<double>(metrics.failing) / pixels;
  const double warning_percent = 100.0 * static_cast<double>(metrics.warning) / pixels;
  const std::string worst_text = worst_error_text(metrics);
  if (metrics.hard_failing > 0) {
    return {Verdict::fail, FailureReason::hard_fail,
            fmt::format("{} pixel{} over the hard limit {} ({}{}); --allowfailures does not excuse them",
                        metrics.hard_failing, metrics.hard_failing == 1 ? "" : "s",
                        describe_threshold(thresholds.hard_fail), worst_text, coverage_text(metrics))};
  }
  if (metrics.failing > thresholds.allow_failures && exceeds(failing_percent, thresholds.fail_percent)) {
    return {Verdict::fail, FailureReason::too_many_failures,
            fmt::format("{} pixels ({}) over {}: more than {} of the pixels and more than {} allowed ({}{})",
                        metrics.failing, percent_text(failing_percent), describe_threshold(thresholds.fail),
                        percent_text(thresholds.fail_percent), thresholds.allow_failures, worst_text,
                        coverage_text(metrics))};
  }
  const bool warn_count = metrics.warning > 0 && exceeds(warning_percent, thresholds.warn_percent);
  if (metrics.hard_warning > 0 || warn_count) {
    return {Verdict::warn, FailureReason::none,
            fmt::format(
                "within tolerance, with warnings: {} pixels ({}) over {}, {} over the hard warning limit {} ({}{})",
                metrics.warning, percent_text(warning_percent), describe_threshold(thresholds.warn),
                metrics.hard_warning, describe_threshold(thresholds.hard_warn), worst_text, coverage_text(metrics))};
  }
  if (metrics.max_colour.error == 0.0 && metrics.max_alpha.error == 0.0)
    return {Verdict::pass, FailureReason::none, "identical"};
  return {Verdict::pass, FailureReason::none,
          fmt::format("within tolerance: {} pixels ({}) over {} ({})", metrics.failing, percent_text(failing_percent),
                      describe_threshold(thresholds.fail), worst_text)};
}

void record(Judgement judgement, CompareResult& result) {
  result.verdict = judgement.verdict;
  result.reason = judgement.reason;
  result.message = std::move(judgement.message);
}

}  // namespace

const char* channel_name(int channel) {
  static constexpr const char* names[] = {"R", "G", "B", "A"};
  return names[channel];
}

std::string describe_threshold(double value) {
  if (std::isinf(value)) return "inf";
  const double levels = value * 255.0;
  if (levels >= 1.0 && std::abs(levels - std::round(levels)) < 1e-9) return fmt::format("{:g}/255", std::round(levels));
  return fmt::format("{:g}", value);
}

CompareResult compare_images(const ComparedImage& actual, const ComparedImage& expected,
                             const CompareThresholds& thresholds) {
  CompareResult result;
  if (std::optional<Judgement> explicit_verdict = pre_check(actual, expected)) {
    record(std::move(*explicit_verdict), result);
    return result;
  }
  Measurement measurement = measure(actual, expected, thresholds);
  const Judgement judgement = judge(measurement.metrics, thresholds);
  record(judgement, result);
  result.pixels_compared = true;
  result.width = actual.image.width;
  result.height = actual.image.height;
  result.metrics = measurement.metrics;
  result.warnings = std::move(measurement.warnings);
  // A warning verdict is a warning too, so that it is printed where warnings are (stderr under --json).
  if (judgement.verdict == Verdict::warn) result.warnings.push_back(judgement.message);
  result.pixel_error = std::move(measurement.pixel_error);
  result.failed = std::move(measurement.failed);
  return result;
}

Image heat_map(const CompareResult& result, const std::string& color_map) {
  GLINT_CHECK(result.pixels_compared);
  std::vector<float> values(result.pixel_error.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double levels = static_cast<double>(result.pixel_error[i]) * 255.0;
    values[i] = static_cast<float>(std::min(1.0, std::log2(1.0 + levels) / 8.0));
  }
  return color_map_image(values, result.width, result.height, color_map);
}

Image failure_mask(const CompareResult& result, const Image& expected) {
  GLINT_CHECK(result.pixels_compared && expected.width == result.width && expected.height == result.height);
  const int width = result.width, height = result.height;
  // One pixel in 256 of the shorter side, at least one: a lone failure stays visible when the image is scaled
  // down to fit a report.
  const int radius = std::max(1, std::min(width, height) / 256);
  std::vector<unsigned char> near(result.failed.size(), 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!result.failed[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)])
        continue;
      for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          near[static_cast<std::size_t>(ny) * static_cast<std::size_t>(width) + static_cast<std::size_t>(nx)] = 1;
        }
      }
    }
  }
  Image mask(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t index =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      float* out = mask.pixel(x, y);
      out[3] = 1.0f;
      if (result.failed[index]) {
        out[0] = 1.0f;
        out[1] = out[2] = 0.0f;
        continue;
      }
      if (near[index]) {
        out[0] = static_cast<float>(srgb_decode(0.75));
        out[1] = out[2] = 0.0f;
        continue;
      }
      // The expected image (premultiplied: composited over black) at a third of its display brightness.
      const float* in = expected.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        const double linear = std::isfinite(in[c]) ? std::clamp(static_cast<double>(in[c]), 0.0, 1.0) : 0.0;
        out[c] = static_cast<float>(srgb_decode(srgb_encode(linear) / 3.0));
      }
    }
  }
  return mask;
}

std::string_view to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::pass:
      return "pass";
    case Verdict::warn:
      return "warn";
    case Verdict::fail:
      return "fail";
  }
  return "fail";
}

std::string_view to_string(FailureReason reason) {
  switch (reason) {
    case FailureReason::none:
      return "none";
    case FailureReason::size_mismatch:
      return "size_mismatch";
    case FailureReason::channel_mismatch:
      return "channel_mismatch";
    case FailureReason::nonfinite:
      return "nonfinite";
    case FailureReason::blank:
      return "blank";
    case FailureReason::hard_fail:
      return "hard_fail";
    case FailureReason::too_many_failures:
      return "too_many_failures";
  }
  return "none";
}

std::string_view to_string(ErrorSpace space) {
  switch (space) {
    case ErrorSpace::automatic:
      return "auto";
    case ErrorSpace::encoded:
      return "encoded";
    case ErrorSpace::linear:
      return "linear";
  }
  return "auto";
}

}  // namespace glint
