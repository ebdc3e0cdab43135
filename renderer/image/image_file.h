#pragma once
// What an image file is and how one is written: the types that the image I/O front (image_io.h) and every codec
// share, apart from both so that the codecs need not include the front that dispatches to them.
#include <map>
#include <string>

#include "renderer/base/settings.h"

namespace glint {

enum class ImageFormat { png, exr, tiff, jpeg };  // tiff and jpeg: written by OpenImageIO

// How write_image encodes an image: the output settings of a render (transfer curve, bit depth, dither, EXR
// type, exposure) plus what the file carries besides pixels. Exposure (2^EV on the colour channels) is applied by
// write_image itself. Dither is off in a default-constructed EncodeOptions, which rounds to nearest; glint's
// renders construct it from their OutputSettings, where dither defaults to on. It never moves a value that sits
// exactly on a code, and 16-bit output is never dithered. EXR half clamps values beyond +-65504, never making
// them Inf; JPEG is always 8-bit.
struct EncodeOptions : OutputSettings {
  EncodeOptions() { dither = false; }
  explicit EncodeOptions(const OutputSettings& output) : OutputSettings(output) {}

  bool write_alpha = false;  // add an alpha channel (transparent background); not for JPEG
  unsigned threads = 0;      // PNG deflate workers; 0: every CPU glint may run on (base/threads.h)
  // Software, scene, settings, GL renderer. PNG: tEXt chunks (iTXt when the value is not ASCII); EXR: string
  // attributes; TIFF/JPEG: "Software" becomes the Software tag, the rest one JSON object in ImageDescription
  // (those formats have no arbitrary metadata; read_image_metadata unpacks it).
  std::map<std::string, std::string> metadata;
};

// What a file held before read_image turned it into linear float RGBA: `glint compare` judges integer files in
// their own codes (so rounding cannot flip a verdict at a threshold) and tells channel layouts apart.
struct ImageFileInfo {
  std::string format;           // "png", "exr", or OpenImageIO's format name ("tiff", "jpeg", ...)
  int color_channels = 3;       // 1 (gray, spread to RGB when read) or 3
  bool has_alpha = false;       // false: alpha read as 1 (opaque)
  int bits = 8;                 // per channel as stored: 8 or 16 for integer data, 16 (half) or 32 for float
  bool floating_point = false;  // float data is linear; integer colour was decoded with `transfer`
  Transfer transfer = Transfer::srgb;
  double gamma = 2.2;  // the decoding exponent when transfer is gamma (1: linear integer data)
  // How the file stores colour where it has alpha: associated (premultiplied: EXR, an associated TIFF) or straight
  // (PNG, TIFF marked unassociated). read_image returns premultiplied colour either way (docs/dev/architecture.md,
  // "Alpha").
  bool associated_alpha = false;
};
}  // namespace glint
