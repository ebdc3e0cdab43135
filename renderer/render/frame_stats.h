#pragma once
// What one frame did and cost: its own header, so that the renderer's parts (gpu_caches.h) count into it without
// including the Renderer.
#include <cstddef>
#include <vector>

#include "renderer/base/settings.h"
#include "renderer/gl/shader_features.h"

namespace glint {

struct FrameStats {
  double compile_ms = 0, upload_ms = 0, draw_ms = 0, readback_ms = 0;
  int programs_compiled = 0, programs_reused = 0;
  int meshes_uploaded = 0, meshes_reused = 0;
  int textures_uploaded = 0, textures_reused = 0;
  // Fine mip levels left out of the uploads because no pixel samples them (docs/dev/architecture.md, "Texture
  // footprint").
  int texture_levels_skipped = 0;
  // The instances drawn and the instanced draws that drew them: consecutive instances of one mesh and material in
  // the same GL state are one draw (docs/dev/architecture.md, "Instanced draws").
  std::size_t instances = 0, draws = 0;
  int width = 0, height = 0;
  int samples = 1;  // the MSAA sample count the GL actually allocated (GL_TEXTURE_SAMPLES)
  int bands = 1;    // bands of rows the frame was drawn in (docs/dev/architecture.md, "MSAA in bands")
  int ssaa = 1;     // supersampling factor per axis: the GL drew width * ssaa x height * ssaa
  Precision precision = Precision::rgba32f;
  std::vector<ShaderKey> variants;  // the programs this frame used
  // Whether any sample of any draw passed the depth test (GL_ANY_SAMPLES_PASSED): false when no geometry reaches
  // the view (outside the frustum, culled, clipped or discarded), so every pixel is the background.
  bool anything_drawn = false;
  // Where in each pixel the unfiltered passes were sampled (docs/passes.md, "Edges"), in GL's window coordinates
  // (x right, y up, 0 to 1): the pixel centre without MSAA or supersampling.
  double pass_sample_x = 0.5, pass_sample_y = 0.5;
};

}  // namespace glint
