#pragma once
// One typed settings tree for a render (STYLE.md practice 2). RenderOptions is a layer in which every value
// is optional; layers are merged (scene "render" block, then the command line, later a batch job) and
// resolved into RenderSettings, whose in-class defaults are glint's defaults. The names are the long
// option names with '-' written '_', the same in the CLI, a scene's render block and a batch job.
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

enum class Precision { rgba8, rgba16f, rgba32f };
enum class Transfer { srgb, gamma };
enum class ExrType { half, float32 };
enum class BackendKind { automatic, egl_device, egl_surfaceless, egl_pbuffer, osmesa };

std::string_view to_string(Precision);
std::string_view to_string(Transfer);
std::string_view to_string(ExrType);
std::string_view to_string(BackendKind);
std::optional<Precision> parse_precision(std::string_view);
std::optional<Transfer> parse_transfer(std::string_view);
std::optional<ExrType> parse_exr_type(std::string_view);
std::optional<BackendKind> parse_backend(std::string_view);

struct RenderOptions {
  std::optional<int> width, height;
  std::optional<glm::dvec3> look_from, look_at, up;
  std::optional<double> fov;
  std::optional<int> msaa;
  std::optional<Precision> precision;
  std::optional<Transfer> transfer;
  std::optional<double> gamma;
  std::optional<int> bit_depth;
  std::optional<ExrType> exr_type;
  std::optional<double> exposure;
  std::optional<glm::dvec4> background;
  std::optional<bool> transparent;
  std::optional<BackendKind> backend;
  std::optional<int> device;

  // Values set in `over` replace those here.
  void merge(const RenderOptions& over);
};

struct RenderSettings {
  std::optional<int> width, height;  // unset: the scene's image size
  std::optional<glm::dvec3> look_from, look_at, up;
  std::optional<double> fov;
  int msaa = 4;                          // GL samples per pixel; 1 = no MSAA target is allocated
  Precision precision = Precision::rgba32f;
  Transfer transfer = Transfer::srgb;
  double gamma = 2.2;
  int bit_depth = 8;
  ExrType exr_type = ExrType::half;
  double exposure = 0.0;                  // EV: linear values are scaled by 2^exposure before encoding
  std::optional<glm::dvec4> background;   // unset: the scene's
  bool transparent = false;
  BackendKind backend = BackendKind::automatic;
  int device = 0;
};

// Applies the layer to the defaults; throws UsageError for values out of range (msaa, gamma, ...).
RenderSettings resolve_settings(const RenderOptions& options);

}  // namespace glint
