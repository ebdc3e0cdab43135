#pragma once
// Perceptual image metrics for `glint compare` (docs/compare.md, "Comparing images"): SSIM and LDR-FLIP
// judge what a viewer sees, so both work on display-referred sRGB values rather than the linear floats that the
// per-channel error statistics use. A golden test can then tolerate invisible differences (a changed rasteriser's
// dithering) while still failing on a visible shift of an edge.
#include <vector>

#include "renderer/image/image.h"

namespace glint {

// A display-referred RGB image: each channel in [0,1], sRGB-encoded, 3 floats per pixel, top row first.
// The metrics clamp stray values into [0,1] (NaN reads as 0) rather than trusting every producer.
struct DisplayImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // width * height * 3
};

// From a linear float RGBA Image, whose colour is premultiplied by alpha (the image composited over black):
// clamped to [0,1], sRGB-encoded with the exact curve (srgb_encode).
DisplayImage to_display(const Image& linear);

// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) over the luma Y' = 0.2126R' + 0.7152G' + 0.0722B' of the
// encoded values: 11x11 circular-symmetric Gaussian window, sigma 1.5, K1 0.01, K2 0.03, L 1. Windows are
// clipped at the image border and their weights renormalised, so every pixel has a value (images smaller
// than the window work) and the mean is over all pixels. Exactly 1 for identical images.
// Both images must have the same size (GLINT_CHECK); empty images give the vacuous result (1, no map).
struct SsimResult {
  double mean = 1.0;
  std::vector<float> map;  // per pixel, row-major, top row first
};
SsimResult ssim(const DisplayImage& a, const DisplayImage& b);

// LDR-FLIP (Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström, Fairchild: "FLIP: A Difference Evaluator
// for Alternating Images", HPG 2020): per-pixel error in [0,1], 0 where the images agree.
// Both images must have the same size (GLINT_CHECK); empty images give all zeros and empty maps.
struct FlipResult {
  std::vector<float> map;  // the error dE = dE_c ^ (1 - dE_f), row-major, top row first
  double mean = 0.0;
  double max = 0.0;
  int max_x = 0, max_y = 0;  // the first maximum in row-major order
  // Percentiles of the error weighted by the error itself (as the FLIP tool's weighted percentiles): the
  // smallest error e such that the errors up to e hold more than that share of the summed error, so that
  // large errors are not drowned by a sea of zeros. 0 when the images agree.
  double weighted_median = 0.0;
  double weighted_p95 = 0.0;
  // The two factors of the error, for diagnosis: the colour difference dE_c and the feature difference dE_f.
  std::vector<float> color_map;
  std::vector<float> feature_map;
};
FlipResult ldr_flip(const DisplayImage& reference, const DisplayImage& test, double pixels_per_degree = 67.0206);

// Pixels per degree of visual angle for a monitor monitor_width_m metres wide showing monitor_width_px
// pixels, seen from distance_m: the paper's small-angle formula, distance * px / width * pi / 180. Its
// default viewer (0.7 m from a 0.7 m wide 3840 px monitor) gives 67.0206.
double pixels_per_degree(double distance_m, double monitor_width_m, double monitor_width_px);

}  // namespace glint
