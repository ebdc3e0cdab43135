#include "cli/report.h"

#include <fmt/format.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/memory.h"
#include "cli/progress.h"
#include "renderer/base/errors.h"
#include "renderer/image/image_io.h"

namespace glint::cli {
std::string settings_summary(const RenderSettings& settings, const FrameStats& frame) {
  RenderSettings allocated = settings;
  allocated.frame.msaa = frame.samples;  // what the GL gave, which may be fewer than asked for
  return fmt::format("{}x{} {}", frame.width, frame.height, glint::settings_summary(allocated));
}

void print_message(const char* kind, const std::string& text) {
  clear_progress_line();
  std::fprintf(stderr, "glint: %s: %s\n", kind, valid_utf8_for_message(text).c_str());
}

double ms_since_process_start() {
  // Field 22 of /proc/self/stat is the start time in clock ticks since boot; CLOCK_BOOTTIME counts from the same
  // instant. The command name (field 2) may hold spaces and is parenthesised: count from its closing bracket.
  std::ifstream stat("/proc/self/stat");
  std::string line;
  if (!std::getline(stat, line)) return -1.0;
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  for (int i = 3; i < 22 && fields >> field; ++i) {
  }
  unsigned long long start_ticks = 0;
  if (!(fields >> start_ticks)) return -1.0;
  timespec now{};
  if (clock_gettime(CLOCK_BOOTTIME, &now) != 0) return -1.0;
  const double ticks_per_second = static_cast<double>(sysconf(_SC_CLK_TCK));
  const double now_ms = static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
  return now_ms - static_cast<double>(start_ticks) * 1e3 / ticks_per_second;
}

void print_stats(std::FILE* out, const Timings& t, const FrameStats& frame) {
  const std::pair<const char*, double> phases[] = {
      {"startup", t.startup_ms},   {"context", t.context_ms}, {"load", t.load_ms},
      {"compile", t.compile_ms},   {"upload", t.upload_ms},   {"draw", t.draw_ms},
      {"readback", t.readback_ms}, {"encode", t.encode_ms},   {"teardown", t.teardown_ms}};
  double total = 0;
  for (const auto& [name, ms] : phases) {
    std::fprintf(out, "glint: stats: %-9s %8.2f ms\n", name, ms);
    total += ms;
  }
  std::fprintf(
      out,
      "glint: stats: %-9s %8.2f ms (%dx%d, %d samples, %s; %zu instances in %zu draws; programs %d compiled %d "
      "reused)\n",
      "total", total, frame.width, frame.height, frame.samples, std::string(to_string(frame.precision)).c_str(),
      frame.instances, frame.draws, frame.programs_compiled, frame.programs_reused);
}

nlohmann::json gl_info_json(const GlInfo& info) {
  return {{"backend", to_string(info.backend)},
          {"device", info.device},
          {"vendor", info.vendor},
          {"renderer", info.renderer},
          {"version", info.version},
          {"glsl_version", info.glsl_version},
          {"mesa_version", info.mesa_version},
          {"clip_control", info.clip_control},
          {"max_texture_size", info.max_texture_size},
          {"max_renderbuffer_size", info.max_renderbuffer_size},
          {"max_samples", info.max_samples},
          {"max_color_texture_samples", info.max_color_texture_samples},
          {"max_anisotropy", info.max_anisotropy},
          {"max_viewport", {info.max_viewport_width, info.max_viewport_height}}};
}

namespace {

// Taken when the report is made, after the context is released: the peak is the whole render's, the huge pages
// are what the heap still maps.
nlohmann::json memory_json() {
  const MemoryReport memory = memory_report();
  return {{"peak_rss_kb", memory.peak_rss_kb},
          {"anon_huge_pages_kb", memory.anon_huge_pages_kb},
          {"malloc_huge_pages", memory.malloc_huge_pages}};
}

}  // namespace

nlohmann::json render_report(const Scene& scene, const RenderSettings& settings, const GlInfo& info,
                             const FrameStats& frame, const Timings& t, const std::vector<std::string>& outputs,
                             const std::vector<std::string>& warnings) {
  nlohmann::json variants = nlohmann::json::array();
  for (const ShaderKey& key : frame.variants) variants.push_back(key.describe());
  nlohmann::json report = {{"scene", scene.file},
                           {"outputs", outputs},
                           {"warnings", warnings},
                           {"width", frame.width},
                           {"height", frame.height},
                           {"samples", frame.samples},
                           {"bands", frame.bands},
                           {"settings", settings_json(settings)},
                           {"gl", gl_info_json(info)},
                           {"variants", variants},
                           {"instances", frame.instances},
                           {"draws", frame.draws},
                           // OpenImageIO is loaded only by what needs it (image textures, TIFF/JPEG outputs).
                           {"openimageio_loaded", openimageio_loaded()},
                           {"openimageio_module", openimageio_module_path()},
                           {"memory", memory_json()},
                           {"cache",
                            {{"programs_compiled", frame.programs_compiled},
                             {"programs_reused", frame.programs_reused},
                             {"meshes_uploaded", frame.meshes_uploaded},
                             {"meshes_reused", frame.meshes_reused},
                             {"textures_uploaded", frame.textures_uploaded},
                             {"textures_reused", frame.textures_reused},
                             {"texture_levels_skipped", frame.texture_levels_skipped}}},
                           {"timings_ms",
                            {{"startup", t.startup_ms},
                             {"context", t.context_ms},
                             {"load", t.load_ms},
                             {"compile", t.compile_ms},
                             {"upload", t.upload_ms},
                             {"draw", t.draw_ms},
                             {"readback", t.readback_ms},
                             {"encode", t.encode_ms},
                             {"teardown", t.teardown_ms}}}};
  // Where in each pixel the unfiltered passes were sampled (docs/passes.md, "Edges").
  if (!settings.frame.passes.empty()) report["pass_sample"] = {frame.pass_sample_x, frame.pass_sample_y};
  return report;
}

}  // namespace glint::cli
