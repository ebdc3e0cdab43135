// A small golden-image comparator for the test suite (the full `glint compare` is a later issue).
// Usage: glint_golden_compare ACTUAL EXPECTED --fail L --failpercent P --hardfail H [--diff FILE]
// Both images are read into linear float and compared per colour channel in 8-bit sRGB levels (values
// clamped to [0,1], so PNG and EXR goldens share one scale); alpha is compared in levels of straight alpha.
// Verdict: pass when no channel differs by more than H levels and at most P % of pixels differ by more than
// L levels. Exit 0 pass, 1 differ (sizes too), 3 unreadable input.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "renderer/color.h"
#include "renderer/errors.h"
#include "renderer/image_io.h"

namespace {

double level(float linear) { return glint::srgb_encode(std::clamp(static_cast<double>(linear), 0.0, 1.0)) * 255.0; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: glint_golden_compare ACTUAL EXPECTED [--fail L] [--failpercent P] [--hardfail H] [--diff FILE]\n");
    return 2;
  }
  double fail_levels = 1, fail_percent = 0.1, hard_levels = 8;
  std::string diff_file;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--fail") fail_levels = std::stod(argv[i + 1]);
    else if (flag == "--failpercent") fail_percent = std::stod(argv[i + 1]);
    else if (flag == "--hardfail") hard_levels = std::stod(argv[i + 1]);
    else if (flag == "--diff") diff_file = argv[i + 1];
    else {
      std::fprintf(stderr, "glint_golden_compare: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  glint::Image actual, expected;
  try {
    actual = glint::read_image(argv[1]);
    expected = glint::read_image(argv[2]);
  } catch (const glint::Error& failure) {
    std::fprintf(stderr, "glint_golden_compare: %s\n", failure.what());
    return 3;
  }
  if (actual.width != expected.width || actual.height != expected.height) {
    std::printf("FAIL: size %dx%d, expected %dx%d\n", actual.width, actual.height, expected.width, expected.height);
    return 1;
  }
  double worst = 0;
  int worst_x = 0, worst_y = 0;
  long failing = 0;
  glint::Image diff(actual.width, actual.height);
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      const float* a = actual.pixel(x, y);
      const float* e = expected.pixel(x, y);
      double pixel_worst = 0;
      for (int c = 0; c < 4; ++c) {
        if (!std::isfinite(a[c])) pixel_worst = 1e9;
        const double difference = c < 3 ? std::abs(level(a[c]) - level(e[c])) : std::abs(a[c] - e[c]) * 255.0;
        pixel_worst = std::max(pixel_worst, difference);
      }
      if (pixel_worst > worst) {
        worst = pixel_worst;
        worst_x = x;
        worst_y = y;
      }
      failing += pixel_worst > fail_levels;
      float* d = diff.pixel(x, y);
      d[0] = d[1] = d[2] = static_cast<float>(std::min(1.0, pixel_worst / 16.0));
      d[3] = 1.0f;
    }
  }
  const double percent = 100.0 * static_cast<double>(failing) / (static_cast<double>(actual.width) * actual.height);
  const bool pass = worst <= hard_levels && percent <= fail_percent;
  std::printf("%s: max %.2f levels at (%d, %d); %ld pixels (%.4f%%) over %.2f levels; limits: %.4f%% over %.2f, none over %.2f\n",
              pass ? "PASS" : "FAIL", worst, worst_x, worst_y, failing, percent, fail_levels, fail_percent,
              fail_levels, hard_levels);
  if (!pass && !diff_file.empty()) {
    try {
      glint::write_image(diff, diff_file, glint::output_format(diff_file), glint::EncodeOptions{});
      std::printf("diff image: %s\n", diff_file.c_str());
    } catch (const glint::Error& failure) {
      std::fprintf(stderr, "glint_golden_compare: %s\n", failure.what());
    }
  }
  return pass ? 0 : 1;
}
