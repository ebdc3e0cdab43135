// PNG encoding through libpng directly: the hot path of every render (docs/dev/architecture.md, "image"), without
// OpenImageIO's start-up cost. Decoding is png_decode.cpp.
//
// libpng reports errors by longjmp. A longjmp that skips a C++ destructor is undefined behaviour, so every
// libpng call that can fail runs inside a run_* function whose frame holds only plain C data and which calls
// setjmp itself; the C++ callers own the libpng structures and the FILE through RAII and turn a false
// return into an exception after libpng has let go.
#include "renderer/image/png_codec.h"

#include <fmt/format.h>
#include <png.h>
#include <sched.h>
#include <zlib.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <system_error>
#include <thread>
#include <vector>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/threads.h"
#include "renderer/image/color.h"
#include "renderer/image/png_shared.h"
#include "renderer/image/quantize.h"
#include "renderer/image/run_length_deflate.h"

namespace glint::image_io_detail {
namespace {
namespace fs = std::filesystem;

// The Paeth filter on every row: measured on an 800x600 textured frame at zlib level 1, 10 ms against 15 ms for
// libpng's adaptive filter choice (same size). The level is EncodeOptions::png_level (--png-level, default 1).

// ---------------------------------------------------------------- writing

// The image data of a PNG, made in horizontal segments on parallel threads (docs/dev/architecture.md, "Encoding"):
// each thread quantises its rows, Paeth-filters them and deflates them into a raw deflate stream of its own. Every
// stream but the last ends on a sync flush, which closes it at a byte boundary with no final block, so the
// segments laid end to end are one valid deflate stream; the zlib header goes before it and the Adler-32 of all
// the filtered bytes, combined from the segments' own, after it (as pigz does). A segment starts with an empty
// dictionary, which costs a few hundred bytes an image. On one thread the stream is the one-pass writer's.
struct PngSegment {
  int first_row = 0, last_row = 0;
  std::vector<unsigned char> deflated;
  uLong adler = 1;           // Adler-32 of the filtered rows, zlib's initial value
  uLong filtered_bytes = 0;  // how many
  bool failed = false;       // zlib refused (out of memory)
  bool all_finite = true;    // every value quantised was finite
};

// An encoder thread working while the frame is drawn runs only on a core the draw leaves idle (SCHED_IDLE): the
// draw is on the critical path, and llvmpipe's threads wait for one another at the end of each band.
void yield_to_drawing() {
  sched_param none{};
  sched_setscheduler(0, SCHED_IDLE, &none);  // this thread only (Linux); if refused, it simply competes
}

// The Paeth predictor of PNG 1.2 section 6.6: the neighbour (left a, above b, upper left c) nearest a + b - c,
// ties to a, then b. Written as selects, not branches, so that the compiler vectorises the row loop below.
inline int paeth_predictor(int a, int b, int c) {
  const int pa = std::abs(b - c);          // |p - a| with p = a + b - c
  const int pb = std::abs(a - c);          // |p - b|
  const int pc = std::abs(a + b - 2 * c);  // |p - c|
  const int b_or_c = pb <= pc ? b : c;
  return pa <= pb && pa <= pc ? a : b_or_c;
}

#if defined(__SSE2__)
// paeth_predictor on eight 16-bit lanes: the same selects, ties to a, then b.
inline __m128i paeth_predictor_x8(__m128i a, __m128i b, __m128i c) {
  const auto magnitude = [](__m128i v) { return _mm_max_epi16(v, _mm_sub_epi16(_mm_setzero_si128(), v)); };
  const __m128i pa = magnitude(_mm_sub_epi16(b, c));
  const __m128i pb = magnitude(_mm_sub_epi16(a, c));
  const __m128i pc = magnitude(_mm_sub_epi16(_mm_add_epi16(a, b), _mm_add_epi16(c, c)));
  const __m128i c_wins = _mm_cmpgt_epi16(pb, pc);  // pb <= pc ? b : c
  const __m128i b_or_c = _mm_or_si128(_mm_and_si128(c_wins, c), _mm_andnot_si128(c_wins, b));
  const __m128i not_a = _mm_or_si128(_mm_cmpgt_epi16(pa, pb), _mm_cmpgt_epi16(pa, pc));
  return _mm_or_si128(_mm_and_si128(not_a, b_or_c), _mm_andnot_si128(not_a, a));
}
#endif

// A row's filter byte (4: Paeth) and its filtered bytes; `above` is all zeros for the image's first row. The
// first pixel has no left neighbour (a = c = 0, so the predictor is `above`); every other byte depends only on
// the unfiltered rows, so sixteen bytes are filtered at a time in 16-bit lanes (SSE2, in every x86-64), and the
// rest one by one with the same predictor.
void paeth_filter_row(const unsigned char* row, const unsigned char* above, std::size_t row_bytes, int pixel_bytes,
                      unsigned char* out) {
  out[0] = 4;
  const auto bpp = std::min(static_cast<std::size_t>(pixel_bytes), row_bytes);
  for (std::size_t i = 0; i < bpp; ++i) out[i + 1] = static_cast<unsigned char>(row[i] - above[i]);
  unsigned char* filtered = out + 1;
  std::size_t i = bpp;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128i low_byte = _mm_set1_epi16(0xff);
  const auto load = [](const unsigned char* at) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(at)); };
  for (; i + 16 <= row_bytes; i += 16) {
    const __m128i x = load(row + i), a = load(row + i - bpp), b = load(above + i), c = load(above + i - bpp);
    const __m128i low = _mm_sub_epi16(
        _mm_unpacklo_epi8(x, zero),
        paeth_predictor_x8(_mm_unpacklo_epi8(a, zero), _mm_unpacklo_epi8(b, zero), _mm_unpacklo_epi8(c, zero)));
    const __m128i high = _mm_sub_epi16(
        _mm_unpackhi_epi8(x, zero),
        paeth_predictor_x8(_mm_unpackhi_epi8(a, zero), _mm_unpackhi_epi8(b, zero), _mm_unpackhi_epi8(c, zero)));
    // The differences modulo 256, as the scalar cast to unsigned char gives them.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(filtered + i),
                     _mm_packus_epi16(_mm_and_si128(low, low_byte), _mm_and_si128(high, low_byte)));
  }
#endif
  for (; i < row_bytes; ++i) {
    filtered[i] = static_cast<unsigned char>(row[i] - paeth_predictor(row[i - bpp], above[i], above[i - bpp]));
  }
}

class PngDataWriter {
 public:
  // With `final_rows`, each block of rows is worked on once it is final (StreamedPngData); a cancelled wait leaves
  // the stream empty.
  PngDataWriter(ImageView image, const EncodeOptions& options, int channels, int segments,
                const FinalRows* final_rows = nullptr)
      : image_(image),
        final_rows_(final_rows),
        channels_(channels),
        sixteen_bit_(options.bit_depth == 16),
        level_(options.png_level),
        quantizer_(ColorQuantizer::shared(options.transfer, options.gamma, options.dither && !sixteen_bit_)),
        row_bytes_(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(channels) * (sixteen_bit_ ? 2 : 1)),
        segment_count_(std::clamp(segments > 0 ? segments : segments_for(image.height), 1, std::max(1, image.height))),
        threads_(worker_threads(options.threads > 0 ? std::optional<int>(static_cast<int>(options.threads))
                                                    : std::nullopt)) {}

  // The segments of an image of `height` rows by default: a fixed number, not one per thread, so that a PNG has the
  // same bytes on every machine and whether it was made while drawing or after.
  static int segments_for(int height) { return std::clamp(height / rows_per_segment_at_least, 1, segments_at_most); }

  // The zlib stream of the whole image (header, deflate data, Adler-32), or empty if zlib failed. `all_finite`,
  // when given, tells whether every value quantised was finite.
  std::vector<unsigned char> deflate_image(bool* all_finite = nullptr) {
    if (all_finite) *all_finite = false;
    const int segment_count = segment_count_;
    std::vector<PngSegment> segments(static_cast<std::size_t>(segment_count));
    for (int i = 0; i < segment_count; ++i) {
      segments[static_cast<std::size_t>(i)].first_row = image_.height * i / segment_count;
      segments[static_cast<std::size_t>(i)].last_row = image_.height * (i + 1) / segment_count;
    }
    {
      // Each worker takes the next segment, in order, so that while drawing the work follows the final rows.
      std::atomic<std::size_t> next{0};
      const auto work = [this, &segments, &next] {
        if (final_rows_) yield_to_drawing();
        for (std::size_t i; (i = next.fetch_add(1)) < segments.size();)
          deflate_segment(segments[i], i + 1 == segments.size());
      };
      const auto threads = std::min<std::size_t>(segments.size(), threads_);
      std::vector<std::jthread> workers;  // joined at the end of this block
      workers.reserve(threads - 1);
      for (std::size_t i = 1; i < threads; ++i) workers.emplace_back(work);
      work();
    }

    std::size_t total = 6;
    bool every_value_finite = true;
    for (const PngSegment& segment : segments) {
      if (segment.failed) return {};
      total += segment.deflated.size();
      every_value_finite = every_value_finite && segment.all_finite;
    }
    if (all_finite) *all_finite = every_value_finite;
    std::vector<unsigned char> stream;
    stream.reserve(total);
    // CMF: deflate with a 32 KiB window; FLG: zlib's level hint, then the check bits that make the pair a
    // multiple of 31 (RFC 1950).
    const unsigned level_hint = level_ < 2 ? 0 : level_ < 6 ? 1 : level_ == 6 ? 2 : 3;
    unsigned header = (0x78u << 8) | (level_hint << 6);
    header += 31 - header % 31;
    stream.push_back(static_cast<unsigned char>(header >> 8));
    stream.push_back(static_cast<unsigned char>(header & 0xff));
    uLong adler = adler32(0L, Z_NULL, 0);
    for (const PngSegment& segment : segments) {
      stream.insert(stream.end(), segment.deflated.begin(), segment.deflated.end());
      adler = adler32_combine(adler, segment.adler, static_cast<z_off_t>(segment.filtered_bytes));
    }
    for (int shift = 24; shift >= 0; shift -= 8) stream.push_back(static_cast<unsigned char>((adler >> shift) & 0xff));
    return stream;
  }

 private:
  static constexpr int rows_per_segment_at_least = 64;
  static constexpr int segments_at_most = 8;
  static constexpr int block_rows = 16;  // quantised at a time

  // Rows [first, last) as file bytes: 8-bit codes, or 16-bit ones big-endian.
  // Returns whether every value was finite.
  bool quantize_rows(int first, int last, std::vector<std::uint16_t>& scratch16, unsigned char* out) const {
    if (!sixteen_bit_) return quantize8_rows(*quantizer_, image_, channels_, first, last, out);
    scratch16.resize(row_bytes_ / 2 * static_cast<std::size_t>(last - first));
    const bool all_finite = quantize16_rows(*quantizer_, image_, channels_, first, last, scratch16.data());
    for (const std::uint16_t code : scratch16) {
      *out++ = static_cast<unsigned char>(code >> 8);
      *out++ = static_cast<unsigned char>(code & 0xff);
    }
    return all_finite;
  }

  void deflate_segment(PngSegment& segment, bool final) const {
    // Level 1 is glint's own run-length deflate, over the segment's filtered rows once they are all made
    // (docs/dev/architecture.md, "Run-length deflate"); other levels are zlib's, fed row by row.
    const bool run_length = level_ == 1;
    z_stream z{};
    const auto rows = static_cast<std::size_t>(segment.last_row - segment.first_row);
    // run_length: the whole segment's filtered rows, every byte written by the filter (so not zeroed first).
    std::unique_ptr<unsigned char[]> filtered_rows;
    if (run_length) {
      filtered_rows = std::make_unique_for_overwrite<unsigned char[]>((row_bytes_ + 1) * rows);
    } else {
      // Z_FILTERED and the default memory level and window, as libpng compresses filtered image data.
      if (deflateInit2(&z, level_, Z_DEFLATED, -15, 8, Z_FILTERED) != Z_OK) {
        segment.failed = true;
        return;
      }
      segment.deflated.resize(deflateBound(&z, static_cast<uLong>((row_bytes_ + 1) * rows)) + 16);
      z.next_out = segment.deflated.data();
      z.avail_out = static_cast<uInt>(segment.deflated.size());
    }

    // One block of quantised rows at a time, with the row above the block kept for the filter.
    std::vector<unsigned char> codes(row_bytes_ * (block_rows + 1), 0);
    std::vector<unsigned char> one_row(run_length ? 0 : row_bytes_ + 1);
    std::vector<std::uint16_t> scratch16;
    bool ok = rows_are_final(std::min(segment.last_row, segment.first_row + block_rows));
    // The row above the segment is another segment's: its values are that segment's to check.
    if (ok && segment.first_row > 0) quantize_rows(segment.first_row - 1, segment.first_row, scratch16, codes.data());
    for (int first = segment.first_row; first < segment.last_row && ok; first += block_rows) {
      const int last = std::min(segment.last_row, first + block_rows);
      if (!rows_are_final(last)) {
        ok = false;
        break;
      }
      segment.all_finite &= quantize_rows(first, last, scratch16, codes.data() + row_bytes_);
      for (int y = first; y < last && ok; ++y) {
        const unsigned char* row = codes.data() + row_bytes_ * static_cast<std::size_t>(y - first + 1);
        unsigned char* filtered =
            run_length ? filtered_rows.get() + (row_bytes_ + 1) * static_cast<std::size_t>(y - segment.first_row)
                       : one_row.data();
        paeth_filter_row(row, row - row_bytes_, row_bytes_, pixel_bytes(), filtered);
        segment.adler = adler32(segment.adler, filtered, static_cast<uInt>(row_bytes_ + 1));
        segment.filtered_bytes += row_bytes_ + 1;
        if (run_length) continue;
        z.next_in = filtered;
        z.avail_in = static_cast<uInt>(row_bytes_ + 1);
        ok = deflate(&z, Z_NO_FLUSH) == Z_OK && z.avail_in == 0;
      }
      // The block's last row is the next block's row above.
      std::memcpy(codes.data(), codes.data() + row_bytes_ * static_cast<std::size_t>(last - first), row_bytes_);
    }
    if (run_length) {
      if (ok) run_length_deflate(filtered_rows.get(), (row_bytes_ + 1) * rows, final, segment.deflated);
      segment.failed = !ok;
      return;
    }
    // The bound holds the whole segment, so one call finishes it.
    ok = ok && deflate(&z, final ? Z_FINISH : Z_SYNC_FLUSH) == (final ? Z_STREAM_END : Z_OK) && z.avail_in == 0;
    segment.deflated.resize(segment.deflated.size() - z.avail_out);
    deflateEnd(&z);
    segment.failed = !ok;
  }

  int pixel_bytes() const { return channels_ * (sixteen_bit_ ? 2 : 1); }

  // Waits until rows [0, rows) are final; false when the frame was abandoned.
  bool rows_are_final(int rows) const { return !final_rows_ || final_rows_->wait_for(rows); }

  ImageView image_;
  const FinalRows* final_rows_;
  int channels_;
  bool sixteen_bit_;
  int level_;
  std::shared_ptr<const ColorQuantizer> quantizer_;
  std::size_t row_bytes_;
  int segment_count_;
  std::size_t threads_;  // deflate workers; the segments, not the threads, decide the bytes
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
  const unsigned char* image_data;  // the zlib stream of the filtered rows
  std::size_t image_data_size;
};

// libpng writes the signature and every chunk but the image data, which glint deflates itself (PngDataWriter) and
// libpng writes as IDAT chunks verbatim; png_write_end would refuse a file whose IDATs it did not compress, so
// IEND is written the same way.
bool run_png_write(const PngWriteJob& job) {
  if (setjmp(png_jmpbuf(job.png))) return false;
  png_init_io(job.png, job.file);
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
  constexpr std::size_t idat_bytes = std::size_t{1} << 20;  // any size up to 2^31 - 1 is valid
  static const png_byte idat[5] = "IDAT";
  static const png_byte iend[5] = "IEND";
  for (std::size_t at = 0; at < job.image_data_size; at += idat_bytes)
    png_write_chunk(job.png, idat, job.image_data + at, std::min(idat_bytes, job.image_data_size - at));
  png_write_chunk(job.png, iend, nullptr, 0);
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

}  // namespace

void write_png(const Image& image, const fs::path& file, const EncodeOptions& options) {
  write_png(image, file, options, 0);
}

void write_png(const Image& image, const fs::path& file, const EncodeOptions& options, int segments) {
  write_png(image, file, options, segments, static_cast<const std::vector<unsigned char>*>(nullptr));
}

namespace {

// The options' metadata as PNG text chunks, pointing into `options`.
std::vector<png_text> png_texts(const EncodeOptions& options, const std::string& name) {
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
  return texts;
}

// `data`, the image's deflated rows, as the PNG file `file` in the format `job` gives (size, bit depth, colour type,
// transfer), with `texts` as its text chunks.
void write_png_file(const fs::path& file, const std::string& name, PngWriteJob job, std::vector<png_text>& texts,
                    const std::vector<unsigned char>& data) {
  FILE* stream = std::fopen(file.c_str(), "wb");
  if (!stream) throw OutputError(name, "cannot write: " + errno_message(errno));
  PngErrorState state{};
  PngWriteHandle handle(stream, &state);
  if (!handle.valid()) throw OutputError(name, "cannot write PNG: out of memory");
  job.png = handle.png();
  job.info = handle.info();
  job.file = handle.file();
  job.texts = texts.data();
  job.text_count = static_cast<int>(texts.size());
  job.image_data = data.data();
  job.image_data_size = data.size();
  if (!run_png_write(job)) throw OutputError(name, fmt::format("cannot write PNG: {}", state.message));
  if (!handle.close()) throw OutputError(name, "cannot write: " + errno_message(errno));
}

}  // namespace

void write_png_gray16(int width, int height, std::span<const std::uint16_t> values, const fs::path& file,
                      const EncodeOptions& options) {
  const std::string name = output_display_name(file);
  GLINT_CHECK(values.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::vector<png_text> texts = png_texts(options, name);
  // Each row: filter type 0 (none), then its samples big-endian, as PNG stores 16-bit values.
  const std::size_t row_bytes = 1 + 2 * static_cast<std::size_t>(width);
  std::vector<unsigned char> rows(row_bytes * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    unsigned char* row = rows.data() + row_bytes * static_cast<std::size_t>(y);
    row[0] = 0;
    for (int x = 0; x < width; ++x) {
      const std::uint16_t value =
          values[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
      row[1 + 2 * x] = static_cast<unsigned char>(value >> 8);
      row[2 + 2 * x] = static_cast<unsigned char>(value & 0xff);
    }
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(rows.size()));
  std::vector<unsigned char> data(compressed_size);
  if (compress2(data.data(), &compressed_size, rows.data(), static_cast<uLong>(rows.size()),
                std::clamp(options.png_level, 0, 9)) != Z_OK)
    throw OutputError(name, "cannot write PNG: zlib could not compress the image");
  data.resize(compressed_size);

  PngWriteJob job{};
  job.width = static_cast<png_uint_32>(width);
  job.height = static_cast<png_uint_32>(height);
  job.bit_depth = 16;
  job.color_type = PNG_COLOR_TYPE_GRAY;
  job.srgb = false;
  job.file_gamma = 1.0;  // data, not colour: no curve
  write_png_file(file, name, job, texts, data);
}

void write_png(const Image& image, const fs::path& file, const EncodeOptions& options, int segments,
               const std::vector<unsigned char>* image_data) {
  const std::string name = output_display_name(file);
  if (options.bit_depth != 8 && options.bit_depth != 16)
    throw UsageError(fmt::format("PNG cannot be written with bit depth {} (use 8 or 16)", options.bit_depth));
  const int channels = options.write_alpha ? 4 : 3;
  std::vector<png_text> texts = png_texts(options, name);
  std::vector<unsigned char> made_here;
  if (!image_data) made_here = PngDataWriter(image, options, channels, segments).deflate_image();
  const std::vector<unsigned char>& data = image_data ? *image_data : made_here;
  if (data.empty()) throw OutputError(name, "cannot write PNG: zlib could not compress the image");

  PngWriteJob job{};
  job.width = static_cast<png_uint_32>(image.width);
  job.height = static_cast<png_uint_32>(image.height);
  job.bit_depth = options.bit_depth;
  job.color_type = channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB;
  job.srgb = options.transfer == Transfer::srgb;
  job.file_gamma = 1.0 / options.gamma;
  write_png_file(file, name, job, texts, data);
}

std::vector<unsigned char> png_image_data(ImageView image, const EncodeOptions& options, int channels, int segments,
                                          const FinalRows* final_rows, bool* all_finite) {
  return PngDataWriter(image, options, channels, segments, final_rows).deflate_image(all_finite);
}

bool FinalRows::wait_for(int rows) const {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return abandoned_ || final_ >= rows; });
  return !abandoned_;
}

void FinalRows::publish(int rows) {
  {
    const std::lock_guard lock(mutex_);
    final_ = std::max(final_, rows);
  }
  changed_.notify_all();
}

void FinalRows::abandon() {
  {
    const std::lock_guard lock(mutex_);
    abandoned_ = true;
  }
  changed_.notify_all();
}

}  // namespace glint::image_io_detail
