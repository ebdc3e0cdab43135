// JPEG decoding with libjpeg's defaults (islow DCT, fancy upsampling), which are OpenImageIO's: its JPEG reader
// leaves them as they are, so both paths give the same codes (tests/unit/image/image_io_test.cpp checks).
#include "renderer/image/jpeg_codec.h"

// jpeglib.h needs size_t and FILE declared before it.
#include <cstddef>
#include <cstdio>
// clang-format off
#include <jpeglib.h>
// clang-format on
#include <fmt/format.h>

#include <csetjmp>
#include <vector>

#include "renderer/base/errors.h"

namespace glint::image_io_detail {
namespace {

// libjpeg reports errors through error_exit, which must not return: it jumps back here with the message kept.
struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_jpeg_error(j_common_ptr info) {
  auto* error = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, error->message);
  std::longjmp(error->jump, 1);
}

// Corrupt-data warnings (a truncated scan) would otherwise be printed on stderr by libjpeg; glint keeps stderr for
// its own lines, and libjpeg still decodes what it can, as OpenImageIO lets it.
void on_jpeg_message(j_common_ptr, int) {}

struct Decoder {
  jpeg_decompress_struct info{};
  JpegError error{};
  bool created = false;
  ~Decoder() {
    if (created) jpeg_destroy_decompress(&info);
  }
};

// Everything between setjmp and the end of decoding lives in `decoder` and `texture`, never on this frame, so
// that a longjmp out of libjpeg leaves nothing with a destructor half-done. Returns false on a libjpeg error.
bool decode(Decoder& decoder, std::span<const unsigned char> bytes, long long max_pixels, Rgba8Image& texture,
            std::vector<JSAMPLE>& row) {
  if (setjmp(decoder.error.jump)) return false;
  jpeg_create_decompress(&decoder.info);
  decoder.created = true;
  jpeg_mem_src(&decoder.info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&decoder.info, TRUE);
  if (exceeds_pixel_budget(decoder.info.image_width, decoder.info.image_height, max_pixels)) {
    std::snprintf(decoder.error.message, sizeof decoder.error.message, "%s",
                  more_pixels_than_budget(decoder.info.image_width, decoder.info.image_height, max_pixels).c_str());
    return false;
  }
  if (decoder.info.jpeg_color_space == JCS_CMYK || decoder.info.jpeg_color_space == JCS_YCCK) {
    std::snprintf(decoder.error.message, sizeof decoder.error.message, "CMYK JPEG is not a texture glint reads");
    return false;
  }
  decoder.info.out_color_space = decoder.info.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&decoder.info);
  const auto width = static_cast<std::size_t>(decoder.info.output_width);
  const auto channels = static_cast<std::size_t>(decoder.info.output_components);
  texture.width = static_cast<int>(decoder.info.output_width);
  texture.height = static_cast<int>(decoder.info.output_height);
  texture.rgba.assign(width * decoder.info.output_height * 4, 255);
  row.resize(width * channels);
  while (decoder.info.output_scanline < decoder.info.output_height) {
    const std::size_t y = decoder.info.output_scanline;
    JSAMPROW rows[] = {row.data()};
    jpeg_read_scanlines(&decoder.info, rows, 1);
    unsigned char* out = texture.rgba.data() + y * width * 4;
    for (std::size_t x = 0; x < width; ++x) {
      for (std::size_t c = 0; c < 3; ++c) out[x * 4 + c] = row[x * channels + (channels == 1 ? 0 : c)];
    }
  }
  jpeg_finish_decompress(&decoder.info);
  return true;
}

}  // namespace

Rgba8Image read_jpeg_texture(std::span<const unsigned char> bytes, const std::string& name, long long max_pixels) {
  Decoder decoder;
  decoder.info.err = jpeg_std_error(&decoder.error.manager);
  decoder.error.manager.error_exit = on_jpeg_error;
  decoder.error.manager.emit_message = on_jpeg_message;
  Rgba8Image texture;
  std::vector<JSAMPLE> row;
  if (!decode(decoder, bytes, max_pixels, texture, row))
    throw InputError(name, "", fmt::format("cannot decode image: cannot read JPEG: {}", decoder.error.message));
  return texture;
}

}  // namespace glint::image_io_detail
