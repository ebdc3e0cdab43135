#pragma once
// Box filtering in linear light, for supersampling (FrameSettings::ssaa): each output pixel is the mean of a
// factor x factor block of input pixels, premultiplied colour and alpha alike (the framebuffer's convention,
// docs/dev/architecture.md, "Alpha"), summed in double.
#include "renderer/image/image.h"

namespace glint {

// `image`'s width and height must be multiples of `factor` (>= 1).
Image box_filter_down(const Image& image, int factor);

}  // namespace glint
