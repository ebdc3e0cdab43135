// `glint probe`: which GL back-ends work here, with what driver and limits.
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/option_parsing.h"
#include "cli/report.h"
#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"
#include "renderer/gl/probe.h"

namespace glint::cli {
namespace {

struct ProbeArguments {
  int device = 0;
  bool json = false;
};

int run_probe(const ProbeArguments& arguments) {
  const std::vector<BackendProbe> probes = probe_gl_backends(arguments.device);
  bool any = false;
  nlohmann::json report = nlohmann::json::array();
  for (const BackendProbe& probe : probes) {
    any = any || probe.works;
    nlohmann::json entry = {{"backend", to_string(probe.backend)}, {"works", probe.works}};
    if (probe.backend == BackendKind::egl_device) entry["egl_devices"] = probe.device_count;
    if (probe.works) {
      entry["gl"] = gl_info_json(probe.info);
    } else {
      entry["error"] = probe.error;
    }
    report.push_back(entry);
    if (arguments.json) continue;
    const std::string name(to_string(probe.backend));
    if (!probe.works) {
      std::printf("%-16s unavailable: %s\n", name.c_str(), probe.error.c_str());
      continue;
    }
    const GlInfo& info = probe.info;
    std::printf("%-16s works: %s\n", name.c_str(), info.device.c_str());
    std::printf("  vendor %s, renderer %s\n", info.vendor.c_str(), info.renderer.c_str());
    std::printf("  OpenGL %s, GLSL %s, Mesa %s\n", info.version.c_str(), info.glsl_version.c_str(),
                info.mesa_version.empty() ? "(not Mesa)" : info.mesa_version.c_str());
    std::printf("  max texture %d, max renderbuffer %d, max MSAA samples %d, max anisotropy %d, clip control %s\n",
                info.max_texture_size, info.max_renderbuffer_size, info.max_samples, info.max_anisotropy,
                info.clip_control ? "yes" : "no");
  }
  if (arguments.json) std::printf("%s\n", json_text(report, 2).c_str());
  return any ? 0 : static_cast<int>(ExitCode::no_backend);
}

}  // namespace

void add_probe_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<ProbeArguments>();
  CLI::App* command = app.add_subcommand("probe", "list the GL/EGL back-ends available here and their limits");
  command->add_option("--device", arguments->device, "EGL device index to try for egl-device [default: 0]")
      ->type_name("N")
      ->check(whole_number_from(0, std::numeric_limits<int>::max()));
  command->add_flag("--json", arguments->json, "print the result as JSON");
  command->callback([arguments, &run] { run = [arguments] { return run_probe(*arguments); }; });
}

}  // namespace glint::cli
