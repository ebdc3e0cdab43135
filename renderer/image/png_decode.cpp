// PNG decoding through libpng directly (docs/dev/architecture.md, "image"): output images read back for `glint
// compare` and textures of glTF files, under the same longjmp discipline as the writer (png_codec.cpp, at its top).
#include <fmt/format.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "renderer/base/errors.h"
#include "renderer/image/color.h"
#include "renderer/image/png_codec.h"
#include "renderer/image/png_shared.h"
#include "renderer/image/quantize.h"

namespace glint::image_io_detail {
namespace {
namespace fs = std::filesystem;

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

bool run_png_read_info(png_structp png, png_infop info, MemorySource* memory, PngHeader* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, memory, read_from_memory);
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
  explicit PngReadHandle(PngErrorState* state)
      : png_(png_create_read_struct(PNG_LIBPNG_VER_STRING, state, on_png_error, on_png_warning)) {
    if (png_) {
      info_ = png_create_info_struct(png_);
      end_info_ = png_create_info_struct(png_);
    }
  }
  PngReadHandle(const PngReadHandle&) = delete;
  PngReadHandle& operator=(const PngReadHandle&) = delete;
  ~PngReadHandle() {
    if (png_) png_destroy_read_struct(&png_, &info_, &end_info_);
  }
  bool valid() const { return png_ && info_ && end_info_; }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }
  png_infop end_info() const { return end_info_; }

 private:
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

// The big-endian 32-bit number at `at` (a chunk's length or CRC); the caller has checked that its 4 bytes are there.
std::uint32_t read_be32(std::span<const unsigned char> bytes, std::size_t at) {
  return static_cast<std::uint32_t>(bytes[at]) << 24 | static_cast<std::uint32_t>(bytes[at + 1]) << 16 |
         static_cast<std::uint32_t>(bytes[at + 2]) << 8 | bytes[at + 3];
}

// Every chunk's declared length fits in the bytes after its header (the signature and lengths are libpng's to
// judge; this only keeps it from allocating for a chunk that cannot be there).
void check_chunk_lengths(std::span<const unsigned char> bytes, const std::string& name) {
  std::size_t offset = 8;
  while (offset + 8 <= bytes.size()) {
    const std::uint32_t length = read_be32(bytes, offset);
    const std::string_view type(reinterpret_cast<const char*>(bytes.data() + offset + 4), 4);
    if (length > bytes.size() - offset - 8) {
      throw InputError(
          name, "",
          fmt::format("cannot read PNG: chunk '{}' declares {} bytes, more than the file holds", type, length));
    }
    if (type == "IEND") return;
    offset += 12 + static_cast<std::size_t>(length);
  }
}

// `name` is what errors call the image.
DecodedPng decode_png(MemorySource& memory, const std::string& name, long long max_pixels) {
  PngErrorState state{};
  PngReadHandle handle(&state);
  if (!handle.valid()) throw InputError(name, "", "cannot read PNG: out of memory");

  DecodedPng decoded;
  // No chunk can be longer than the stream it is in, but libpng 1.6.39 allocates what a text chunk's header declares
  // before it reads the chunk (a 272-byte file declared 1.9 GB; the texture fuzzer found it): the chunk lengths are
  // checked against the bytes first.
  check_chunk_lengths(memory.bytes, name);
  if (!run_png_read_info(handle.png(), handle.info(), &memory, &decoded.header))
    throw InputError(name, "", fmt::format("cannot read PNG: {}", state.message));
  const PngHeader& header = decoded.header;
  if (exceeds_pixel_budget(header.width, header.height, max_pixels)) {
    throw InputError(name, "", "cannot read PNG: " + more_pixels_than_budget(header.width, header.height, max_pixels));
  }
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

// The whole file, so that its chunk lengths are checked against its size before libpng sees it.
std::vector<unsigned char> read_png_file(const fs::path& file) {
  FILE* stream = std::fopen(file.c_str(), "rb");
  if (!stream) throw InputError(file.string(), "", "cannot open: " + errno_message(errno));
  std::vector<unsigned char> bytes;
  unsigned char block[1 << 16];
  for (std::size_t got; (got = std::fread(block, 1, sizeof block, stream)) > 0;)
    bytes.insert(bytes.end(), block, block + got);
  const bool failed = std::ferror(stream) != 0;
  std::fclose(stream);
  if (failed) throw InputError(file.string(), "", "cannot read: " + errno_message(errno));
  return bytes;
}

DecodedPng decode_png(const fs::path& file) {
  const std::vector<unsigned char> bytes = read_png_file(file);
  MemorySource memory{bytes};
  return decode_png(memory, file.string(), max_float_image_pixels);
}

// The text of a zTXt or compressed iTXt chunk, at most `limit` bytes (a small chunk can inflate to gigabytes).
std::optional<std::string> inflate_text(std::span<const unsigned char> compressed, std::size_t limit) {
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) return std::nullopt;
  std::string text;
  std::array<unsigned char, 1 << 14> block{};
  stream.next_in = const_cast<unsigned char*>(compressed.data());  // zlib's API is not const-correct
  stream.avail_in = static_cast<uInt>(compressed.size());
  int status = Z_OK;
  while (status == Z_OK && text.size() <= limit) {
    stream.next_out = block.data();
    stream.avail_out = static_cast<uInt>(block.size());
    status = inflate(&stream, Z_NO_FLUSH);
    text.append(reinterpret_cast<const char*>(block.data()), block.size() - stream.avail_out);
  }
  inflateEnd(&stream);
  if (status != Z_STREAM_END || text.size() > limit) return std::nullopt;
  return text;
}

// The tEXt, zTXt and iTXt chunks of a PNG, read by walking its chunks: the pixels are never decoded. Keys and
// values are the bytes the chunks hold, as libpng returns them.
std::map<std::string, std::string> png_text_chunks(std::span<const unsigned char> bytes, const std::string& name) {
  static constexpr std::array<unsigned char, 8> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || !std::equal(signature.begin(), signature.end(), bytes.begin()))
    throw InputError(name, "", "cannot read PNG: not a PNG file (no PNG signature)");
  check_chunk_lengths(bytes, name);
  // One budget for all the text a file inflates to, however many chunks hold it (a small zTXt can inflate to
  // gigabytes, and a thousand of them to a thousand times that).
  std::size_t text_budget = std::size_t{16} << 20;
  std::map<std::string, std::string> text;
  for (std::size_t offset = 8; offset + 12 <= bytes.size();) {
    const std::uint32_t length = read_be32(bytes, offset);
    if (length > bytes.size() - offset - 12) {  // its data and its CRC must both be in the file
      throw InputError(name, "",
                       fmt::format("cannot read PNG: a chunk declares {} bytes, more than the file holds", length));
    }
    const std::string type(reinterpret_cast<const char*>(bytes.data() + offset + 4), 4);
    const std::span<const unsigned char> body = bytes.subspan(offset + 8, length);
    const std::uint32_t stored_crc = read_be32(bytes, offset + 8 + length);
    offset += 12 + static_cast<std::size_t>(length);
    if (type == "IEND") break;
    if (type != "tEXt" && type != "zTXt" && type != "iTXt") continue;
    const uLong crc = crc32(crc32(0, bytes.data() + offset - 8 - length, 4), body.data(), length);
    if (crc != stored_crc) throw InputError(name, "", fmt::format("cannot read PNG: chunk '{}' has a bad CRC", type));
    const auto nul = std::find(body.begin(), body.end(), 0);
    if (nul == body.end()) continue;  // no keyword: libpng skips such a chunk too
    const std::string key(body.begin(), nul);
    std::span<const unsigned char> rest = body.subspan(static_cast<std::size_t>(nul - body.begin()) + 1);
    std::optional<std::string> value;
    if (type == "tEXt") {
      value = std::string(rest.begin(), rest.end());
    } else if (type == "zTXt") {
      if (!rest.empty() && rest[0] == 0) value = inflate_text(rest.subspan(1), text_budget);
    } else if (rest.size() >= 2) {  // iTXt: compression flag, method, language, translated keyword, text
      const bool compressed = rest[0] != 0;
      rest = rest.subspan(2);
      for (int skipped = 0; skipped < 2 && !rest.empty(); ++skipped) {
        const auto end = std::find(rest.begin(), rest.end(), 0);
        rest = end == rest.end() ? std::span<const unsigned char>()
                                 : rest.subspan(static_cast<std::size_t>(end - rest.begin()) + 1);
      }
      value = compressed ? inflate_text(rest, text_budget) : std::string(rest.begin(), rest.end());
    }
    if (!value) continue;
    if (value->size() > text_budget)
      throw InputError(name, "", "cannot read PNG: its text chunks hold more than 16 MiB");
    text_budget -= value->size();
    text[key] = std::move(*value);
  }
  return text;
}

}  // namespace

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
  if (header.alpha) premultiply_alpha(image);  // PNG's alpha is straight (docs/dev/architecture.md, "Alpha")
  return image;
}

std::map<std::string, std::string> read_png_metadata(const fs::path& file) {
  return png_text_chunks(read_png_file(file), file.string());
}

Rgba8Image read_png_texture(std::span<const unsigned char> bytes, const std::string& name, long long max_pixels) {
  MemorySource memory{bytes};
  DecodedPng decoded;
  try {
    decoded = decode_png(memory, name, max_pixels);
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
