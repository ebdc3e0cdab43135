#pragma once
// How far a render is from the reference engine's (docs/dev/reference.md), in the measures `glint tradeoff` reports:
// the error in linear light, in 8-bit sRGB levels as a viewer's PNG shows it, SSIM and FLIP, and the error split into
// the pixels near geometric edges and the rest.
#include <vector>

#include "renderer/image/image.h"

namespace glint {

struct QualityMetrics {
  double rmse = 0.0;          // linear RGB, premultiplied (the image over black)
  double psnr = 0.0;          // 8-bit sRGB codes (exact curve, rounded), peak 255; infinity where equal
  double max_levels = 0.0;    // largest difference of an 8-bit code
  double over_one_level = 0;  // share of pixels with a channel more than one 8-bit level off
  double ssim = 1.0;
  double flip = 0.0;  // mean LDR-FLIP
  // PSNR over the interior and the edge pixels alone (edge_pixels in reference/reference_renderer.h); infinity
  // for a class without pixels or without error.
  double psnr_interior = 0.0;
  double psnr_edge = 0.0;
};

// `test` against `reference` (the same size, GLINT_CHECK), `edges` per pixel or empty (then psnr_edge is infinity).
QualityMetrics measure_quality(const Image& test, const Image& reference, const std::vector<bool>& edges = {});

// 10 log10(255^2 / mean squared error): infinity for 0.
double psnr_from_mse(double mean_squared_error);

}  // namespace glint
