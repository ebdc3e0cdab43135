#include "renderer/render/frame_loop.h"

#include <future>
#include <utility>

#include "renderer/base/atomic_file.h"
#include "renderer/base/stopwatch.h"

namespace glint {
namespace {

// On the worker: every output of one frame, all or none renamed into place.
void write_frame(const Image& image, const LoopFrame& frame) {
  AtomicOutputs files;
  std::vector<std::filesystem::path> temporaries;
  temporaries.reserve(frame.outputs.size());
  for (const FrameOutput& output : frame.outputs) temporaries.push_back(files.reserve(output.path));
  for (std::size_t i = 0; i < frame.outputs.size(); ++i) {
    write_image(image, temporaries[i], frame.outputs[i].format, frame.encode);
  }
  files.commit();
}

}  // namespace

LoopStats render_frames(Renderer& renderer, const PreparedScene& prepared, const std::vector<LoopFrame>& frames) {
  LoopStats stats;
  const auto start = Clock::now();
  // One frame in flight: its image lives in the task until written, so at most two frames' images exist at once.
  std::future<void> writing;
  for (const LoopFrame& frame : frames) {
    const auto render_start = Clock::now();
    FrameStats frame_stats;
    Image image = renderer.render(prepared, frame.settings, &frame_stats);
    stats.render_ms += elapsed_ms(render_start);
    stats.last = std::move(frame_stats);
    if (writing.valid()) {
      const auto wait_start = Clock::now();
      writing.get();  // rethrows the previous frame's write error
      stats.wait_ms += elapsed_ms(wait_start);
    }
    writing = std::async(std::launch::async, [picture = std::move(image), &frame] { write_frame(picture, frame); });
    ++stats.frames;
  }
  if (writing.valid()) {
    const auto wait_start = Clock::now();
    writing.get();
    stats.wait_ms += elapsed_ms(wait_start);
  }
  stats.total_ms = elapsed_ms(start);
  return stats;
}

}  // namespace glint
