// PNG through libpng directly: the hot path of every render (docs/architecture.md, "image"), without OpenImageIO's
// start-up cost.
//
// libpng reports errors by longjmp. A longjmp that skips a C++ destructor is undefined behaviour, so every
// libpng call that can fail runs inside a run_* function whose frame holds only plain C data and which calls
// setjmp itself; the C++ callers own the libpng structures and the FILE through RAII and turn a false
// return into an exception after libpng has let go.
#include "renderer/image/png_codec.h"

#include <fmt/format.h>
#include <png.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <system_error>
#include <thread>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/color.h"
#include "renderer/image/quantize.h"

namespace glint::image_io_detail {
namespace {
namespace fs = std::filesystem;

// The Paeth filter on every row: measured on an 800x600 textured frame at zlib level 1, 10 ms against 15 ms for
// libpng's adaptive filter choice (same size). The level is EncodeOptions::png_level (--png-level, default 1).

constexpr bool host_is_little_endian = std::endian::native == std::endian::little;

struct PngErrorState {
  char message[256];  // a plain array: this lives across the longjmp
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

// Warnings (a benign ancillary-chunk complaint in someone else's file) are not glint's to print: a batch's
// stderr belongs to its progress lines.
void on_png_warning(png_structp, png_const_charp) {}

std::string errno_message(int error) {
  return std::error_code(error, std::generic_category()).message();
}

// ---------------------------------------------------------------- writing

// The image's codes, quantised on a worker thread in blocks of rows while libpng filters and compresses the rows
// already done (docs/architecture.md, "Encoding"): at 800x600 the 8-bit quantisation takes as long as zlib at
// level 1, so the two together take little more than the longer of them. The codes are quantize8/16's.
class RowsQuantizedAhead {
 public:
  RowsQuantizedAhead(const Image& image, const EncodeOptions& options, int channels)
      : image_(image),
        channels_(channels),
        sixteen_bit_(options.bit_depth == 16),
        quantizer_(options.transfer, options.gamma, options.dither && !sixteen_bit_),
        row_values_(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(channels)) {
    if (sixteen_bit_) {
      codes16_.resize(row_values_ * static_cast<std::size_t>(image.height));
    } else {
      codes8_.resize(row_values_ * static_cast<std::size_t>(image.height));
    }
    worker_ = std::thread([this] { quantize(); });
  }
  ~RowsQuantizedAhead() { worker_.join(); }
  RowsQuantizedAhead(const RowsQuantizedAhead&) = delete;
  RowsQuantizedAhead& operator=(const RowsQuantizedAhead&) = delete;

  // Row y's codes once they are done (16-bit ones in host byte order). Holds no object with a destructor, so
  // that it may be called between libpng calls inside a run_* function.
  png_bytep row(int y) {
    for (int done = rows_done_.load(); done <= y; done = rows_done_.load()) rows_done_.wait(done);
    const std::size_t offset = row_values_ * static_cast<std::size_t>(y);
    return sixteen_bit_ ? reinterpret_cast<png_bytep>(codes16_.data() + offset) : codes8_.data() + offset;
  }

 private:
  static constexpr int block_rows = 16;
  void quantize() {
    for (int first = 0; first < image_.height; first += block_rows) {
      const int last = std::min(image_.height, first + block_rows);
      const std::size_t offset = row_values_ * static_cast<std::size_t>(first);
      if (sixteen_bit_) {
        quantize16_rows(quantizer_, image_, channels_, first, last, codes16_.data() + offset);
      } else {
        quantize8_rows(quantizer_, image_, channels_, first, last, codes8_.data() + offset);
      }
      rows_done_.store(last);
      rows_done_.notify_all();
    }
  }

  const Image& image_;
  int channels_;
  bool sixteen_bit_;
  ColorQuantizer quantizer_;
  std::size_t row_values_;
  std::vector<std::uint8_t> codes8_;
  std::vector<std::uint16_t> codes16_;
  std::atomic<int> rows_done_{0};
  std::thread worker_;
};

struct PngWriteJob {
  png_structp png;
  png_infop info;
  FILE* file;
  png_uint_32 width, height;
  int bit_depth;
  int color_type;
  bool srgb;
  double file_gamma;  // gAMA value when !srgb: 1 / the encoding exponent
  png_text* texts;
  int text_count;
  RowsQuantizedAhead* rows;
  int level;  // zlib, 0-9
};

bool run_png_write(const PngWriteJob& job) {
  if (setjmp(png_jmpbuf(job.png))) return false;
  png_init_io(job.png, job.file);
  png_set_compression_level(job.png, job.level);
  png_set_filter(job.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
  png_set_IHDR(job.png, job.info, job.width, job.height, job.bit_depth, job.color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (job.srgb) {
    // sRGB plus the gAMA/cHRM values it implies, which the PNG spec recommends for readers without sRGB support.
    png_set_sRGB_gAMA_and_cHRM(job.png, job.info, PNG_sRGB_INTENT_PERCEPTUAL);
  } else {
    png_set_gAMA(job.png, job.info, job.file_gamma);
  }
  if (job.text_count > 0) png_set_text(job.png, job.info, job.texts, job.text_count);
  png_write_info(job.png, job.info);
  if (job.bit_depth == 16 && host_is_little_endian) png_set_swap(job.png);  // PNG samples are big-endian
  for (png_uint_32 y = 0; y < job.height; ++y) png_write_row(job.png, job.rows->row(static_cast<int>(y)));
  png_write_end(job.png, nullptr);
  return true;
}

class PngWriteHandle {
 public:
  PngWriteHandle(FILE* file, PngErrorState* state)
      : file_(file), png_(png_create_write_struct(PNG_LIBPNG_VER_STRING, state, on_png_error, on_png_warning)) {
    if (png_) info_ = png_create_info_struct(png_);
  }
  PngWriteHandle(const PngWriteHandle&) = delete;
  PngWriteHandle& operator=(const PngWriteHandle&) = delete;
  ~PngWriteHandle() {
    release_png();
    if (file_) std::fclose(file_);
  }
  bool valid() const { return png_ && info_; }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }
  FILE* file() const { return file_; }
  // Closes the file and says whether everything written reached it (fclose reports a full disk).
  bool close() {
    release_png();
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    return ok;
  }

 private:
  void release_png() {
    if (png_) png_destroy_write_struct(&png_, &info_);
    png_ = nullptr;
    info_ = nullptr;
  }
  FILE* file_;
  png_structp png_;
  png_infop info_ = nullptr;
};

// A PNG keyword is 1-79 printable Latin-1 characters without leading, trailing or doubled spaces.
bool valid_png_keyword(const std::string& key) {
  if (key.empty() || key.size() > 79 || key.front() == ' ' || key.back() == ' ') return false;
  for (std::size_t i = 0; i < key.size(); ++i) {
    const auto c = static_cast<unsigned char>(key[i]);
    if (c < 32 || c == 127 || (c > 126 && c < 161)) return false;
    if (c == ' ' && i > 0 && key[i - 1] == ' ') return false;
  }
  return true;
}

bool is_ascii(const std::string& text) {
  for (const char c : text) {
    if (static_cast<unsigned char>(c) > 127) return false;
  }
  return true;
}

// ---------------------------------------------------------------- reading

struct PngHeader {
  png_uint_32 width, height;
  int bit_depth;  // after the transforms: 8 or 16
  std::size_t row_bytes;
  int channels;  // after the transforms: 4
  bool srgb;
  double file_gamma;  // valid when !srgb
  bool gray;          // before the transforms: no colour channels
  bool alpha;         // before the transforms: an alpha channel or a tRNS chunk
};

// Bytes in memory (a glTF bufferView or data: URI, or a texture file read whole) as libpng's input.
struct MemorySource {
  std::span<const unsigned char> bytes;
  std::size_t at = 0;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<MemorySource*>(png_get_io_ptr(png));
  if (length > source->bytes.size() - source->at) png_error(png, "the data ends before the image does");
  std::memcpy(out, source->bytes.data() + source->at, length);
  source->at += length;
}

// `file` or, when it is null, `memory`.
bool run_png_read_info(png_structp png, png_infop info, FILE* file, MemorySource* memory, PngHeader* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  if (file) {
    png_init_io(png, file);
  } else {
    png_set_read_fn(png, memory, read_from_memory);
  }
  png_read_info(png, info);
  const png_byte color_type = png_get_color_type(png, info);
  const png_byte bit_depth = png_get_bit_depth(png, info);
  // Everything becomes 8- or 16-bit RGBA: palettes and low-depth gray are expanded, tRNS becomes alpha, and a
  // file without alpha gets an opaque one.
  png_set_expand(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_ALPHA) == 0 && !png_get_valid(png, info, PNG_INFO_tRNS))
    png_set_add_alpha(png, 0xffff, PNG_FILLER_AFTER);
  if (bit_depth == 16 && host_is_little_endian) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);

  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  header->channels = png_get_channels(png, info);
  header->row_bytes = png_get_rowbytes(png, info);
  // An iCCP profile cannot be interpreted here; almost every one in practice describes sRGB.
  header->srgb = png_get_valid(png, info, PNG_INFO_sRGB) || png_get_valid(png, info, PNG_INFO_iCCP) ||
                 !png_get_valid(png, info, PNG_INFO_gAMA);
  header->file_gamma = 1.0;
  header->gray = (color_type & PNG_COLOR_MASK_COLOR) == 0;
  header->alpha = (color_type & PNG_COLOR_MASK_ALPHA) != 0 || png_get_valid(png, info, PNG_INFO_tRNS);
  if (!header->srgb) png_get_gAMA(png, info, &header->file_gamma);
  return true;
}

bool run_png_read_rows(png_structp png, png_infop end_info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, end_info);
  return true;
}

class PngReadHandle {
 public:
  PngReadHandle(FILE* file, PngErrorState* state)
      : file_(file), png_(png_create_read_struct(PNG_LIBPNG_VER_STRING, state, on_png_error, on_png_warning)) {
    if (png_) {
      info_ = png_create_info_struct(png_);
      end_info_ = png_create_info_struct(png_);
    }
  }
  PngReadHandle(const PngReadHandle&) = delete;
  PngReadHandle& operator=(const PngReadHandle&) = delete;
  ~PngReadHandle() {
    if (png_) png_destroy_read_struct(&png_, &info_, &end_info_);
    if (file_) std::fclose(file_);
  }
  bool valid() const { return png_ && info_ && end_info_; }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }
  png_infop end_info() const { return end_info_; }
  FILE* file() const { return file_; }

 private:
  FILE* file_;
  png_structp png_;
  png_infop info_ = nullptr;
  png_infop end_info_ = nullptr;
};

struct DecodedPng {
  PngHeader header{};
  std::vector<unsigned char> pixels;  // header.height rows of header.row_bytes
  std::map<std::string, std::string> text;
};

void collect_text(png_structp png, png_infop info, std::map<std::string, std::string>& text) {
  png_textp chunks = nullptr;
  const int count = png_get_text(png, info, &chunks, nullptr);
  for (int i = 0; i < count; ++i) {
    const png_text& chunk = chunks[i];
    const std::size_t length = chunk.compression >= PNG_ITXT_COMPRESSION_NONE ? chunk.itxt_length : chunk.text_length;
    text[chunk.key] = std::string(chunk.text ? chunk.text : "", chunk.text ? length : 0);
  }
}

// From `stream` (owned: closed here) or, when it is null, from `memory`; `name` is what errors call the image.
DecodedPng decode_png(FILE* stream, MemorySource* memory, const std::string& name) {
  PngErrorState state{};
  PngReadHandle handle(stream, &state);
  if (!handle.valid()) throw InputError(name, "", "cannot read PNG: out of memory");

  DecodedPng decoded;
  if (!run_png_read_info(handle.png(), handle.info(), handle.file(), memory, &decoded.header))
    throw InputError(name, "", fmt::format("cannot read PNG: {}", state.message));
  const PngHeader& header = decoded.header;
  if (header.channels != 4 || (header.bit_depth != 8 && header.bit_depth != 16))
    throw InputError(name, "", "cannot read PNG: unexpected layout after expansion");

  decoded.pixels.resize(header.row_bytes * header.height);
  std::vector<png_bytep> rows(header.height);
  for (png_uint_32 y = 0; y < header.height; ++y) rows[y] = decoded.pixels.data() + header.row_bytes * y;
  if (!run_png_read_rows(handle.png(), handle.end_info(), rows.data()))
    throw InputError(name, "", fmt::format("cannot read PNG: {}", state.message));

  collect_text(handle.png(), handle.info(), decoded.text);
  collect_text(handle.png(), handle.end_info(), decoded.text);
  return decoded;
}

DecodedPng decode_png(const fs::path& file) {
  FILE* stream = std::fopen(file.c_str(), "rb");
  if (!stream) throw InputError(file.string(), "", "cannot open: " + errno_message(errno));
  return decode_png(stream, nullptr, file.string());
}

}  // namespace

void write_png(const Image& image, const fs::path& file, const EncodeOptions& options) {
  const std::string name = output_display_name(file);
  if (options.bit_depth != 8 && options.bit_depth != 16)
    throw UsageError(fmt::format("PNG cannot be written with bit depth {} (use 8 or 16)", options.bit_depth));
  const int channels = options.write_alpha ? 4 : 3;
  std::vector<png_text> texts;
  for (const auto& [key, value] : options.metadata) {
    if (!valid_png_keyword(key))
      throw OutputError(name, fmt::format("metadata key '{}' is not a PNG keyword (1-79 Latin-1 characters)", key));
    png_text chunk{};
    // iTXt carries UTF-8 (a GL renderer string or a scene path may need it); tEXt is Latin-1 only.
    chunk.compression = is_ascii(value) ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    // libpng copies the strings and never writes through these pointers.
    chunk.key = const_cast<char*>(key.c_str());
    chunk.text = const_cast<char*>(value.c_str());
    chunk.text_length = value.size();
    texts.push_back(chunk);
  }

  FILE* stream = std::fopen(file.c_str(), "wb");
  if (!stream) throw OutputError(name, "cannot write: " + errno_message(errno));
  PngErrorState state{};
  PngWriteHandle handle(stream, &state);
  if (!handle.valid()) throw OutputError(name, "cannot write PNG: out of memory");
  RowsQuantizedAhead rows(image, options, channels);  // joined before the handle closes the file

  PngWriteJob job{};
  job.png = handle.png();
  job.info = handle.info();
  job.file = handle.file();
  job.width = static_cast<png_uint_32>(image.width);
  job.height = static_cast<png_uint_32>(image.height);
  job.bit_depth = options.bit_depth;
  job.level = options.png_level;
  job.color_type = channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB;
  job.srgb = options.transfer == Transfer::srgb;
  job.file_gamma = 1.0 / options.gamma;
  job.texts = texts.data();
  job.text_count = static_cast<int>(texts.size());
  job.rows = &rows;
  if (!run_png_write(job)) throw OutputError(name, fmt::format("cannot write PNG: {}", state.message));
  if (!handle.close()) throw OutputError(name, "cannot write: " + errno_message(errno));
}

Image read_png(const fs::path& file, ImageFileInfo* info) {
  const DecodedPng decoded = decode_png(file);
  const PngHeader& header = decoded.header;
  const Transfer transfer = header.srgb ? Transfer::srgb : Transfer::gamma;
  const double exponent = header.srgb ? 1.0 : exponent_from_file_gamma(header.file_gamma);
  if (info) {
    *info = ImageFileInfo{"png",    header.gray ? 1 : 3,          header.alpha, header.bit_depth, false,
                          transfer, header.srgb ? 2.2 : exponent, false};
  }
  const std::vector<float> colour = decode_table(header.bit_depth, transfer, exponent);
  const float alpha_scale = header.bit_depth == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;

  Image image(static_cast<int>(header.width), static_cast<int>(header.height));
  for (int y = 0; y < image.height; ++y) {
    const unsigned char* row = decoded.pixels.data() + header.row_bytes * static_cast<std::size_t>(y);
    for (int x = 0; x < image.width; ++x) {
      float* p = image.pixel(x, y);
      for (int c = 0; c < 4; ++c) {
        const std::size_t sample = static_cast<std::size_t>(x) * 4 + static_cast<std::size_t>(c);
        std::size_t code = 0;
        if (header.bit_depth == 8) {
          code = row[sample];
        } else {
          std::uint16_t value = 0;
          std::memcpy(&value, row + sample * 2, sizeof value);  // rows are not aligned for uint16 in general
          code = value;
        }
        p[c] = c < 3 ? colour[code] : static_cast<float>(code) * alpha_scale;
      }
    }
  }
  if (header.alpha) premultiply_alpha(image);  // PNG's alpha is straight (docs/architecture.md, "Alpha")
  return image;
}

std::map<std::string, std::string> read_png_metadata(const fs::path& file) {
  return decode_png(file).text;
}

Rgba8Image read_png_texture(std::span<const unsigned char> bytes, const std::string& name) {
  MemorySource memory{bytes};
  DecodedPng decoded;
  try {
    decoded = decode_png(nullptr, &memory, name);
  } catch (const InputError& error) {
    throw InputError(name, "", "cannot decode image: " + error.message());  // as every texture decoder words it
  }
  const PngHeader& header = decoded.header;
  Rgba8Image texture{static_cast<int>(header.width), static_cast<int>(header.height),
                     std::vector<unsigned char>(static_cast<std::size_t>(header.width) * header.height * 4)};
  // The stored codes, taken as sRGB-encoded as the texture format expects (a gAMA chunk is not applied, as
  // OpenImageIO does not apply it either); 16-bit codes are rounded to 8-bit ones as OpenImageIO rounds them.
  for (png_uint_32 y = 0; y < header.height; ++y) {
    const unsigned char* row = decoded.pixels.data() + header.row_bytes * y;
    unsigned char* out = texture.rgba.data() + static_cast<std::size_t>(y) * header.width * 4;
    if (header.bit_depth == 8) {
      std::memcpy(out, row, static_cast<std::size_t>(header.width) * 4);
      continue;
    }
    for (std::size_t i = 0; i < static_cast<std::size_t>(header.width) * 4; ++i) {
      std::uint16_t code = 0;
      std::memcpy(&code, row + i * 2, sizeof code);
      out[i] = static_cast<unsigned char>((static_cast<std::uint32_t>(code) * 255u + 32767u) / 65535u);
    }
  }
  return texture;
}

}  // namespace glint::image_io_detail
