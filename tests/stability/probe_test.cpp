// Which rasteriser ran the suite: printed first so that logs tell environment drift from a regression
// (docs/dev/coding-style.md, "Tests"), and read by tests/tools/stability_softpipe.sh to decide whether softpipe is
// there.
#include "tests/stability/stability_support.h"

namespace glint::stability {
namespace {

TEST(Backend, RecordsTheRasteriser) {
  const GlInfo& info = shared_renderer().gl_info();
  std::printf("glint-stability renderer: %s | %s | clip_control %d | max_renderbuffer %d\n", info.renderer.c_str(),
              info.version.c_str(), info.clip_control ? 1 : 0, info.max_renderbuffer_size);
  RecordProperty("gl_renderer", info.renderer);
  EXPECT_FALSE(info.renderer.empty());
}

}  // namespace
}  // namespace glint::stability
