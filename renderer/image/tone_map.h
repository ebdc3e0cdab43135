#pragma once
// Tone maps for display outputs (docs/tone-mapping.md): linear colour of any brightness into [0, 1] before
// the transfer curve, for PNG, TIFF and JPEG; EXR stays linear. Each operator as published, in double:
// - reinhard: c / (1 + c) on each channel (Reinhard et al. 2002's global operator, per channel as engines ship it);
// - aces: Narkowicz's 2015 fit of the ACES RRT + ODT, x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14) on each channel,
//   clamped to [0, 1], without his 0.6 pre-exposure (give --exposure -0.737 for it);
// - khronos-neutral: the Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024): hue-preserving, exact below
//   0.76 but for a small offset near black, and desaturating highlights.
// Negative inputs are 0 first: every operator is defined for non-negative colour only.
#include <glm/glm.hpp>

#include "renderer/base/settings.h"

namespace glint {

struct Image;

glm::dvec3 tone_mapped(ToneMap tone_map, const glm::dvec3& linear);
// Every pixel's colour of `image` (straight, not premultiplied) through `tone_map`, rounded once to float; alpha as
// it is.
void apply_tone_map(Image& image, ToneMap tone_map);

}  // namespace glint
