#pragma once
// Mipmap chains built on the CPU in linear light: each level averages 2x2 texels after sRGB decoding and
// re-encodes with the exact curve (averaging encoded values darkens). It also avoids the 75-140 ms llvmpipe
// spends compiling the internal shaders behind glGenerateMipmap in every process (docs/dev/numerics.md, "Platform
// facts"; measured against the CPU chain per size in docs/dev/architecture.md, "Textures decoded ahead").
#include <vector>

#include "renderer/image/image.h"

namespace glint {

// Level 0 is `base` itself; the last level is 1x1. Odd sizes round down (GL's rule), and the texels a
// halving drops are folded into their neighbours' average.
// `srgb` false: the codes are data (metallic-roughness, occlusion), averaged as they are.
std::vector<Rgba8Image> build_mip_chain(Rgba8Image base,
                                        bool srgb = true);  // by value: a caller done with it moves it in

// The 8-bit sRGB code the chain stores for a linear value: lround(srgb_encode(clamped) * 255), found by a table
// search rather than a pow (exposed for its test).
unsigned char mip_encode(double linear);

}  // namespace glint
