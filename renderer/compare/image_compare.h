#pragma once
// The judgement behind `glint compare` and the golden tests (docs/compare.md, "Comparing images"): two
// images, each read once into linear float, compared in one pass with idiff's tolerance vocabulary but sound semantics.
// The explicit checks come first and are verdicts of their own (sizes, colour channels, NaN/Inf, a blank image); then
// every pixel, colour (premultiplied by alpha) and alpha separately. The traps of idiff 2.4 this avoids are listed in
// docs/compare.md, "Where glint departs from idiff"; tests/compare/idiff_test.cpp runs the same pairs through both. The
// reports of a comparison, JSON and text, are in compare_report.h.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/image/image_io.h"

namespace glint {

// Where differences are measured.
// encoded: in the values the files were quantised in (code / max code for PNG, TIFF, JPEG; a float file's
//   linear values sRGB-encoded and clamped to [0, 1] to meet them), so that 1/255 is one 8-bit level anywhere
//   in the range, as idiff and Blender's render tests mean it. A one-level step near black is 3e-4 in linear
//   terms and near white 9e-3: no linear threshold treats both alike.
// linear: in linear values, HDR kept (an EXR against an EXR).
// automatic: linear when both files hold float data, encoded otherwise.
enum class ErrorSpace { automatic, encoded, linear };

// All thresholds are in units of the error space ([0, 1] is the whole encoded range).
struct CompareThresholds {
  double fail = 3.0 / 255.0;   // a channel differing by more than this fails its pixel...
  double fail_relative = 0.0;  // ...when, if this is > 0, it also differs by more than this share of
                               // the two values' mean (idiff's symmetric relative error)
  double fail_percent = 0.01;  // the image fails when more than this percentage of its pixels fail
  long allow_failures = 0;     // and more than this many (the image passes when either allows)
  double hard_fail = 0.25;     // one pixel over this fails the image, whatever the two above allow
  double warn = 1.0 / 255.0;
  double warn_relative = 0.0;
  double warn_percent = 0.0;
  double hard_warn = std::numeric_limits<double>::infinity();
  ErrorSpace space = ErrorSpace::automatic;
  // SSIM and FLIP cost more than the rest of the comparison together (~0.3 s for 800x600); off, they are null.
  bool perceptual_metrics = true;
};

struct ComparedImage {
  Image image;
  ImageFileInfo info;
  std::string name;  // what messages call it (the file)
};

enum class Verdict { pass, warn, fail };
enum class FailureReason { none, size_mismatch, channel_mismatch, nonfinite, blank, hard_fail, too_many_failures };

struct PixelError {
  double error = 0.0;                   // |actual - expected| in the error space
  int x = 0, y = 0, channel = 0;        // channel 0..2 colour, 3 alpha
  double actual = 0.0, expected = 0.0;  // the compared (premultiplied) values
};

struct CompareMetrics {
  ErrorSpace space = ErrorSpace::encoded;  // the one used
  bool integer_levels = false;             // both files 8-bit integer: every opaque error is a whole level
  long pixels = 0;
  PixelError max_colour;  // over the colour channels
  double mean_error = 0.0, rmse = 0.0;
  std::optional<double> psnr;  // peak 1; none when the images are identical (infinite)
  PixelError max_alpha;
  long alpha_coverage_changes = 0;  // pixels that change between transparent, partial and opaque
  long alpha_coverage_flips = 0;    // of which between transparent and opaque
  long failing = 0, warning = 0, hard_failing = 0, hard_warning = 0;
  // Pixels by their largest colour or alpha error in 8-bit levels of the error space (255 x error, rounded);
  // the last bin holds everything over 255 levels (linear HDR differences).
  std::array<long, 257> histogram{};
  std::optional<double> ssim;  // mean SSIM of the display-encoded luma
  struct Flip {
    double mean = 0.0, max = 0.0;
    int x = 0, y = 0;
  };
  std::optional<Flip> flip;  // LDR-FLIP of the display-encoded images
};

struct CompareResult {
  Verdict verdict = Verdict::pass;
  FailureReason reason = FailureReason::none;
  std::string message;                // one line: what was found
  std::vector<std::string> warnings;  // printed even when the verdict is a pass
  bool pixels_compared = false;       // false when an explicit check decided before the pixels
  CompareMetrics metrics;
  int width = 0, height = 0;
  std::vector<float> pixel_error;     // per pixel its largest colour or alpha error (for the heat map)
  std::vector<unsigned char> failed;  // per pixel 1 when it failed
};

CompareResult compare_images(const ComparedImage& actual, const ComparedImage& expected,
                             const CompareThresholds& thresholds);

// The heat map of a compared pair: log2(1 + 255 e) / 8 through `color_map` (black at 0; 1 level 1/8, 3 levels
// 1/4, 15 levels 1/2, 255 and more the top of the map). Requires result.pixels_compared.
Image heat_map(const CompareResult& result, const std::string& color_map);

// The failing pixels in red over the dimmed expected image, dilated so that a single pixel is visible.
// Requires result.pixels_compared.
Image failure_mask(const CompareResult& result, const Image& expected);

std::string_view to_string(Verdict verdict);
std::string_view to_string(FailureReason reason);
std::string_view to_string(ErrorSpace space);

// A threshold as a user reads it: "3/255" when it is a whole number of levels, else "%g".
std::string describe_threshold(double value);

// "R", "G", "B" or "A": a PixelError's channel as messages and reports name it.
const char* channel_name(int channel);

}  // namespace glint
