#pragma once
// PNG through libpng (png_codec.cpp): the hot path of 8- and 16-bit output.
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"

namespace glint::image_io_detail {

// Writers get a validated, finite image; readers throw InputError and fill `info` when it is given.
void write_png(const Image& image, const std::filesystem::path& file, const EncodeOptions& options);
// The same with the image data deflated in `segments` pieces on parallel threads (docs/dev/architecture.md,
// "Encoding"); 0, what write_png uses, is one per 64 rows, at most 8. Any count gives the same pixels and the same
// filtered rows.
void write_png(const Image& image, const std::filesystem::path& file, const EncodeOptions& options, int segments);
// The same with the image data made already (png_image_data with the same options), when `image_data` is not null.
void write_png(const Image& image, const std::filesystem::path& file, const EncodeOptions& options, int segments,
               const std::vector<unsigned char>* image_data);

// How many of a frame's rows, from the top, are final: the renderer's side publishes, the encoder's threads wait
// (StreamedPngData).
class FinalRows {
 public:
  void publish(int rows);
  // Wakes every waiter for good: the frame will not be finished.
  void abandon();
  // Blocks until rows [0, rows) are final; false when the frame was abandoned.
  bool wait_for(int rows) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int final_ = 0;
  bool abandoned_ = false;
};

// A PNG's image data: the zlib stream of its quantised, Paeth-filtered rows, in `segments` pieces (0: the default
// count), `channels` 3 or 4. With `final_rows`, each block of rows is worked on once it is final; empty when zlib
// fails or the frame is abandoned. `all_finite`, when given, tells whether every value quantised (the first
// `channels` of each pixel) was finite: whether check_finite would pass, found without a pass of its own.
std::vector<unsigned char> png_image_data(ImageView image, const EncodeOptions& options, int channels, int segments,
                                          const FinalRows* final_rows = nullptr, bool* all_finite = nullptr);
Image read_png(const std::filesystem::path& file, ImageFileInfo* info);
// One channel of width x height 16-bit values, top row first, as a grey PNG with the options' metadata and a gAMA of
// 1 (data, not colour): the ID and depth passes (docs/passes.md, "Files").
void write_png_gray16(int width, int height, std::span<const std::uint16_t> values, const std::filesystem::path& file,
                      const EncodeOptions& options);
std::map<std::string, std::string> read_png_metadata(const std::filesystem::path& file);
// A texture: the file's 8-bit codes as RGBA (gray spread, palettes and tRNS expanded, 16-bit rounded to 8), the
// same pixels OpenImageIO gives, without loading it (docs/dev/architecture.md, "image"). `name` is what errors call it.
Rgba8Image read_png_texture(std::span<const unsigned char> bytes, const std::string& name,
                            long long max_pixels = max_texture_pixels);
}  // namespace glint::image_io_detail
