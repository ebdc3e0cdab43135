#pragma once
// What glint's PNG writer (png_codec.cpp) and reader (png_decode.cpp) share: the host's byte order (PNG's 16-bit
// samples are big-endian) and libpng's error and warning callbacks.
// libpng reports errors by longjmp: each libpng call that can fail runs in a run_* function that calls setjmp, and
// the message lands in a PngErrorState, a plain C array that lives across the jump (png_codec.cpp, at its top).
#include <png.h>

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

namespace glint::image_io_detail {

inline constexpr bool host_is_little_endian = std::endian::native == std::endian::little;

struct PngErrorState {
  char message[256];  // a plain array: this lives across the longjmp
};

inline void on_png_error(png_structp png, png_const_charp message) {
  const int error = errno;  // libpng's "Write Error" is a failed fwrite: say why (a full disk)
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  if (std::strcmp(message, "Write Error") == 0 && error != 0) {
    std::snprintf(state->message, sizeof state->message, "%s",
                  std::error_code(error, std::generic_category()).message().c_str());
  } else {
    std::snprintf(state->message, sizeof state->message, "%s", message);
  }
  png_longjmp(png, 1);
}

// Warnings (a benign ancillary-chunk complaint in someone else's file) are not glint's to print: a batch's
// stderr belongs to its progress lines.
inline void on_png_warning(png_structp, png_const_charp) {}

inline std::string errno_message(int error) {
  return std::error_code(error, std::generic_category()).message();
}

}  // namespace glint::image_io_detail
