#pragma once
// Transfer functions. The exact sRGB curve (IEC 61966-2-1) is the default output encoding; pow(c, 1/G) is
// the tutorial's gamma (docs/dev/shading.md, "Gamma"), kept as an option (docs/dev/numerics.md, "Colour curves": the
// two differ by up to 8.5 levels at 8 bits).
#include <array>

namespace glint {

struct Image;

double srgb_encode(double linear);   // [0,1] -> [0,1]; inputs outside are clamped
double srgb_decode(double encoded);  // [0,1] -> [0,1]; inputs outside are clamped
// srgb_decode(code / 255) as float for every 8-bit code, built once (safe from any thread).
const std::array<float, 256>& srgb_decode_table8();
double gamma_encode(double linear, double gamma);
double gamma_decode(double encoded, double gamma);

// Alpha (docs/dev/architecture.md, "Alpha"): an Image holds premultiplied (associated) linear colour, as GL blending
// and the MSAA resolve produce it and as OpenEXR stores it. PNG, TIFF and JPEG store straight colour: their
// writers un-premultiply, their readers premultiply.
void premultiply_alpha(Image& image);
// Colour divided by alpha, in double; alpha 0 gives colour 0 (what a straight file stores where nothing is), and
// a quotient beyond the float range saturates to the largest float.
void unpremultiply_alpha(Image& image);

}  // namespace glint
