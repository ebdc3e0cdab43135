#pragma once
// What the subcommands print: --stats lines, --json objects, the settings summary stored in image metadata.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "renderer/base/render_options.h"
#include "renderer/base/settings.h"
#include "renderer/gl/gl_info.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene.h"

namespace glint::cli {

// Every phase of one `glint render` process. startup: exec to the start of the command (the dynamic loader
// mapping Mesa, LLVM and the rest), from /proc/self/stat at the kernel clock tick (10 ms on Linux); teardown: what
// releasing the GL context costs, 0 for `glint render`, which leaves the context to the kernel's exit once every
// output is in place (the exit itself no process can time).
struct Timings {
  double startup_ms, context_ms, load_ms, compile_ms, upload_ms, draw_ms, readback_ms, encode_ms, teardown_ms;
};

// One line "glint: KIND: TEXT" on stderr, its bytes made valid UTF-8 (renderer/base/errors.h, valid_utf8_for_message):
// every error, hint and warning line goes through here.
void print_message(const char* kind, const std::string& text);

// Milliseconds from this process's exec to now, or a negative value where /proc does not say.
double ms_since_process_start();

// "800x600 msaa=4 precision=rgba32f ...": the frame as allocated and the summarised settings, for image metadata.
std::string settings_summary(const RenderSettings& settings, const FrameStats& frame);
void print_stats(std::FILE* out, const Timings& timings, const FrameStats& frame);
nlohmann::json gl_info_json(const GlInfo& info);
nlohmann::json render_report(const Scene& scene, const RenderSettings& settings, const GlInfo& info,
                             const FrameStats& frame, const Timings& timings, const std::vector<std::string>& outputs,
                             const std::vector<std::string>& warnings);

}  // namespace glint::cli
