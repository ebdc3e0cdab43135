#include "renderer/base/settings.h"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "renderer/base/errors.h"

namespace glint {
namespace {

// One table per enum keeps the spelling of the command line in a single place for both directions.
template <typename Enum, std::size_t N>
using SpellingTable = std::array<std::pair<Enum, std::string_view>, N>;

constexpr SpellingTable<Precision, 3> precision_spellings{
    {{Precision::rgba8, "rgba8"}, {Precision::rgba16f, "rgba16f"}, {Precision::rgba32f, "rgba32f"}}};
constexpr SpellingTable<Transfer, 2> transfer_spellings{{{Transfer::srgb, "srgb"}, {Transfer::gamma, "gamma"}}};
constexpr SpellingTable<ToneMap, 4> tone_map_spellings{{{ToneMap::none, "none"},
                                                        {ToneMap::reinhard, "reinhard"},
                                                        {ToneMap::aces, "aces"},
                                                        {ToneMap::khronos_neutral, "khronos-neutral"}}};
constexpr SpellingTable<ExrType, 2> exr_type_spellings{{{ExrType::half, "half"}, {ExrType::float32, "float"}}};
constexpr SpellingTable<BackendKind, 5> backend_spellings{{{BackendKind::automatic, "auto"},
                                                           {BackendKind::egl_device, "egl-device"},
                                                           {BackendKind::egl_surfaceless, "egl-surfaceless"},
                                                           {BackendKind::egl_pbuffer, "egl-pbuffer"},
                                                           {BackendKind::osmesa, "osmesa"}}};
constexpr SpellingTable<LightFalloff, 2> light_falloff_spellings{
    {{LightFalloff::gltf, "gltf"}, {LightFalloff::phong, "phong"}}};
constexpr SpellingTable<Engine, 2> engine_spellings{{{Engine::gl, "gl"}, {Engine::reference, "reference"}}};
constexpr SpellingTable<Lighting, 2> lighting_spellings{
    {{Lighting::fragment, "fragment"}, {Lighting::vertex, "vertex"}}};
constexpr SpellingTable<Quality, 4> quality_spellings{{{Quality::draft, "draft"},
                                                       {Quality::preview, "preview"},
                                                       {Quality::final, "final"},
                                                       {Quality::reference, "reference"}}};
constexpr SpellingTable<TextureFilter, 4> texture_filter_spellings{{{TextureFilter::nearest, "nearest"},
                                                                    {TextureFilter::bilinear, "bilinear"},
                                                                    {TextureFilter::trilinear, "trilinear"},
                                                                    {TextureFilter::anisotropic, "anisotropic"}}};
constexpr SpellingTable<PassKind, 11> pass_spellings{{{PassKind::depth, "depth"},
                                                      {PassKind::distance, "distance"},
                                                      {PassKind::normal, "normal"},
                                                      {PassKind::geometric_normal, "geometric-normal"},
                                                      {PassKind::position, "position"},
                                                      {PassKind::uv, "uv"},
                                                      {PassKind::instance_id, "instance_id"},
                                                      {PassKind::material_id, "material_id"},
                                                      {PassKind::mesh_id, "mesh_id"},
                                                      {PassKind::albedo, "albedo"},
                                                      {PassKind::coverage, "coverage"}}};
constexpr SpellingTable<NormalSpace, 2> normal_space_spellings{
    {{NormalSpace::world, "world"}, {NormalSpace::view, "view"}}};

template <typename Enum, std::size_t N>
std::string_view spell(const SpellingTable<Enum, N>& table, Enum value) {
  for (const auto& [candidate, spelling] : table) {
    if (candidate == value) return spelling;
  }
  GLINT_CHECK(false && "enum value missing from its spelling table");
  return {};
}

template <typename Enum, std::size_t N>
std::optional<Enum> lookup(const SpellingTable<Enum, N>& table, std::string_view text) {
  for (const auto& [value, spelling] : table) {
    if (spelling == text) return value;
  }
  return std::nullopt;
}

template <typename Enum, std::size_t N>
std::vector<std::string_view> all(const SpellingTable<Enum, N>& table) {
  std::vector<std::string_view> names;
  for (const auto& entry : table) names.push_back(entry.second);
  return names;
}

}  // namespace

std::string_view to_string(Precision value) {
  return spell(precision_spellings, value);
}
std::string_view to_string(Transfer value) {
  return spell(transfer_spellings, value);
}
std::string_view to_string(ExrType value) {
  return spell(exr_type_spellings, value);
}
std::string_view to_string(BackendKind value) {
  return spell(backend_spellings, value);
}
std::string_view to_string(LightFalloff value) {
  return spell(light_falloff_spellings, value);
}
std::string_view to_string(Engine value) {
  return spell(engine_spellings, value);
}
std::string_view to_string(TextureFilter value) {
  return spell(texture_filter_spellings, value);
}
std::string_view to_string(Lighting value) {
  return spell(lighting_spellings, value);
}
std::optional<QualityTarget> parse_quality_target(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const std::string_view measure = text.substr(0, colon), bound = text.substr(colon + 1);
  QualityTarget target;
  if (measure == "psnr") {
    target.measure = QualityTarget::Measure::psnr;
  } else if (measure == "levels") {
    target.measure = QualityTarget::Measure::levels;
  } else {
    return std::nullopt;
  }
  const auto [end, error] = std::from_chars(bound.data(), bound.data() + bound.size(), target.bound);
  if (bound.empty() || error != std::errc() || end != bound.data() + bound.size() || !std::isfinite(target.bound))
    return std::nullopt;
  if (target.measure == QualityTarget::Measure::psnr ? !(target.bound > 0.0) : !(target.bound >= 0.0))
    return std::nullopt;
  return target;
}

std::string_view to_string(Quality value) {
  return spell(quality_spellings, value);
}
std::optional<Precision> parse_precision(std::string_view text) {
  return lookup(precision_spellings, text);
}
std::optional<Transfer> parse_transfer(std::string_view text) {
  return lookup(transfer_spellings, text);
}
std::optional<ExrType> parse_exr_type(std::string_view text) {
  return lookup(exr_type_spellings, text);
}
std::optional<BackendKind> parse_backend(std::string_view text) {
  return lookup(backend_spellings, text);
}
std::optional<LightFalloff> parse_light_falloff(std::string_view text) {
  return lookup(light_falloff_spellings, text);
}
std::optional<Engine> parse_engine(std::string_view text) {
  return lookup(engine_spellings, text);
}
std::optional<TextureFilter> parse_texture_filter(std::string_view text) {
  return lookup(texture_filter_spellings, text);
}
std::optional<Lighting> parse_lighting(std::string_view text) {
  return lookup(lighting_spellings, text);
}
std::optional<Quality> parse_quality(std::string_view text) {
  return lookup(quality_spellings, text);
}
std::vector<std::string_view> spellings(Precision) {
  return all(precision_spellings);
}
std::vector<std::string_view> spellings(Transfer) {
  return all(transfer_spellings);
}
std::string_view to_string(ToneMap value) {
  return spell(tone_map_spellings, value);
}
std::vector<std::string_view> spellings(ToneMap) {
  return all(tone_map_spellings);
}
std::vector<std::string_view> spellings(ExrType) {
  return all(exr_type_spellings);
}
std::vector<std::string_view> spellings(BackendKind) {
  return all(backend_spellings);
}
std::vector<std::string_view> spellings(LightFalloff) {
  return all(light_falloff_spellings);
}
std::vector<std::string_view> spellings(Engine) {
  return all(engine_spellings);
}
std::vector<std::string_view> spellings(Lighting) {
  return all(lighting_spellings);
}
std::vector<std::string_view> spellings(Quality) {
  return all(quality_spellings);
}
std::string_view to_string(PassKind value) {
  return spell(pass_spellings, value);
}
std::string_view to_string(NormalSpace value) {
  return spell(normal_space_spellings, value);
}
std::vector<std::string_view> spellings(PassKind) {
  return all(pass_spellings);
}
std::vector<std::string_view> spellings(NormalSpace) {
  return all(normal_space_spellings);
}
std::vector<std::string_view> spellings(TextureFilter) {
  return all(texture_filter_spellings);
}

}  // namespace glint
