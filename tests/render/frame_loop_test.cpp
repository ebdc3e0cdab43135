// render_frames (renderer/render/frame_loop.h): every frame's outputs are what rendering and writing that frame
// alone gives, in order, and an error stops the loop without losing the frames written before it.
#include "renderer/render/frame_loop.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/scene/scene_validate.h"
#include "tests/render/test_support.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

Scene small_crates() {
  Scene scene = builtin_crates_scene({"image.width=64", "image.height=48"});
  validate_scene(scene);
  return scene;
}

std::string file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh_folder(const std::string& name) {
  fs::path folder = fs::temp_directory_path() / ("glint-frame-loop-" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

LoopFrame moved_frame(int i, const fs::path& file) {
  LoopFrame frame;
  frame.settings.camera.look_from = glm::dvec3(-4.0 + 0.5 * i, 0.0, 17.0);
  frame.encode = EncodeOptions(frame.settings.output);
  frame.outputs.push_back({file, ImageFormat::png});
  frame.outputs.push_back({fs::path(file).replace_extension(".exr"), ImageFormat::exr});
  return frame;
}

TEST(FrameLoop, EachFrameIsWhatRenderingItAloneWrites) {
  const Scene scene = small_crates();
  const PreparedScene prepared = prepare_scene(scene);
  const fs::path folder = fresh_folder("same");
  std::vector<LoopFrame> frames;
  frames.reserve(3);
  for (int i = 0; i < 3; ++i) frames.push_back(moved_frame(i, folder / ("loop" + std::to_string(i) + ".png")));
  const LoopStats stats = render_frames(shared_renderer(), prepared, frames);
  EXPECT_EQ(stats.frames, 3u);
  EXPECT_GE(stats.total_ms, stats.render_ms);

  std::string previous;
  for (int i = 0; i < 3; ++i) {
    const LoopFrame alone = moved_frame(i, folder / ("alone" + std::to_string(i) + ".png"));
    const Image image = shared_renderer().render(prepared, alone.settings);
    AtomicOutputs files;
    write_image(image, files.reserve(alone.outputs[0].path), ImageFormat::png, alone.encode);
    files.commit();
    const std::string looped = file_bytes(frames[static_cast<std::size_t>(i)].outputs[0].path);
    EXPECT_EQ(looped, file_bytes(alone.outputs[0].path)) << "frame " << i;
    EXPECT_NE(looped, previous) << "frame " << i << " is the previous frame's image";
    EXPECT_TRUE(fs::exists(frames[static_cast<std::size_t>(i)].outputs[1].path)) << "frame " << i << " EXR";
    previous = looped;
  }
}

TEST(FrameLoop, AWriteErrorStopsTheLoopAndKeepsTheFramesBeforeIt) {
  const Scene scene = small_crates();
  const PreparedScene prepared = prepare_scene(scene);
  const fs::path folder = fresh_folder("error");
  std::vector<LoopFrame> frames{moved_frame(0, folder / "first.png"), moved_frame(1, "/dev/null/second.png"),
                                moved_frame(2, folder / "third.png")};
  EXPECT_THROW(render_frames(shared_renderer(), prepared, frames), OutputError);
  EXPECT_TRUE(fs::exists(folder / "first.png"));
  EXPECT_FALSE(fs::exists(folder / "third.png")) << "the loop went on after the error";
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().filename().string().find(".glint-"), std::string::npos) << "temporary left behind";
  }
}

}  // namespace
}  // namespace glint
