#pragma once
// A PNG's image data made while the frame is drawn (docs/dev/architecture.md, "Encoding while drawing").
#include <memory>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"

namespace glint {

// A PNG's image data (its quantised, filtered and deflated rows) made on worker threads while the frame is still
// being drawn (docs/dev/architecture.md, "Encoding while drawing"): each block of rows is worked on as soon as
// rows_final says it is final, so the encode overlaps the draw. The data is what write_image would make itself,
// byte for byte. Not for exposure, a tone map or an alpha channel, which write_image applies to a copy (can_serve).
class StreamedPngData {
 public:
  static bool can_serve(const EncodeOptions& options);
  // `frame` is the buffer being drawn; it must outlive this object or its abandon().
  StreamedPngData(ImageView frame, const EncodeOptions& options);
  ~StreamedPngData();  // abandons the work if it is not done
  StreamedPngData(const StreamedPngData&) = delete;
  StreamedPngData& operator=(const StreamedPngData&) = delete;

  // Rows [0, rows) of the frame, from the top, will not change again.
  void rows_final(int rows);
  // Stops the work and waits for the threads: the frame will not be finished (or is about to be freed).
  void abandon();
  // Whether the data is that of `image` (the same buffer and size) with `options`, and was not abandoned.
  bool serves(const Image& image, const EncodeOptions& options) const;
  // The zlib stream, empty if zlib failed; once the whole frame is final (it waits for the threads).
  const std::vector<unsigned char>& image_data();
  // Whether every colour value of the frame was finite (what check_finite would find), seen as it was quantised;
  // once the whole frame is final, as image_data. False when abandoned.
  bool all_finite();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
