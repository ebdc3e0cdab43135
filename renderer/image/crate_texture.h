#pragma once
// The built-in "builtin:crate" texture: a procedural wooden crate face (a frame of darker boards, horizontal
// planks with grain, a diagonal brace, dark gaps between boards, nails). Generated from seeded integer hash
// noise with integer arithmetic only, so it is bit-identical on every run, compiler and CPU
// (docs/dev/coding-style.md, "Tests"), and golden images that show it do not depend on a file.
#include "renderer/image/image.h"

namespace glint {

// A size x size texture (1 <= size <= 8192) of sRGB-encoded, opaque 8-bit colours, top row first. The design
// is resolution-independent: every size shows the same crate, with detail as fine as the size allows.
Rgba8Image make_crate_texture(int size = 256);

}  // namespace glint
