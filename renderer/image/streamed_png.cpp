#include "renderer/image/streamed_png.h"

#include <thread>

#include "renderer/base/errors.h"
#include "renderer/image/png_codec.h"

namespace glint {

// The zlib stream is made on a thread of its own, which runs PngDataWriter's segments as their rows come.
struct StreamedPngData::Impl {
  ImageView frame;
  EncodeOptions options;
  image_io_detail::FinalRows final_rows;
  std::vector<unsigned char> image_data;
  bool all_finite = false;
  std::thread maker;
  bool abandoned = false;
};

bool StreamedPngData::can_serve(const EncodeOptions& options) {
  // Exposure and straight alpha make write_image encode a changed copy, not the frame.
  return options.exposure == 0.0 && options.tone_map == ToneMap::none && !options.write_alpha &&
         (options.bit_depth == 8 || options.bit_depth == 16);
}

StreamedPngData::StreamedPngData(ImageView frame, const EncodeOptions& options) : impl_(std::make_unique<Impl>()) {
  GLINT_CHECK(can_serve(options));
  impl_->frame = frame;
  impl_->options = options;
  impl_->maker = std::thread([impl = impl_.get()] {
    impl->image_data =
        image_io_detail::png_image_data(impl->frame, impl->options, 3, 0, &impl->final_rows, &impl->all_finite);
  });
}

StreamedPngData::~StreamedPngData() {
  abandon();
}

void StreamedPngData::rows_final(int rows) {
  impl_->final_rows.publish(rows);
}

void StreamedPngData::abandon() {
  if (!impl_->maker.joinable()) return;
  impl_->final_rows.abandon();
  impl_->maker.join();
  impl_->image_data.clear();
  impl_->all_finite = false;
  impl_->abandoned = true;
}

bool StreamedPngData::serves(const Image& image, const EncodeOptions& options) const {
  const EncodeOptions& own = impl_->options;
  return !impl_->abandoned && image.rgba.data() == impl_->frame.rgba && image.width == impl_->frame.width &&
         image.height == impl_->frame.height && can_serve(options) && options.bit_depth == own.bit_depth &&
         options.transfer == own.transfer && options.gamma == own.gamma && options.dither == own.dither &&
         options.png_level == own.png_level;
}

const std::vector<unsigned char>& StreamedPngData::image_data() {
  if (impl_->maker.joinable()) {
    impl_->final_rows.publish(impl_->frame.height);
    impl_->maker.join();
  }
  return impl_->image_data;
}

bool StreamedPngData::all_finite() {
  image_data();
  return !impl_->abandoned && impl_->all_finite;
}

}  // namespace glint
