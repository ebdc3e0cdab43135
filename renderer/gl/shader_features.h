#pragma once
// "Model only what the scene requires": each material/light combination gets a program compiled with just the
// features it uses. The features are one table (shader_features): the key's bits, its description (glint info,
// --json "variants"), the GLSL #defines and what each means are all read from it. The key is a small POD,
// hashed by its packed value and never by strings. Which features a draw needs is decided from the Scene by
// render/shader_key.h; this wing knows nothing of scenes.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

enum class ShaderFeature : std::uint8_t {
  textured,
  specular,
  attenuation,
  emissive,
  orthographic,
  vertex_color,
  emissive_textured,
  texture_uv1,
  emissive_uv1,
  uv_transform,
  alpha_mask,
  alpha_blend,
  flip_back_normals,
  unlit,
  vertex_lighting,
  metallic_roughness_textured,
  metallic_roughness_uv1,
  occlusion_textured,
  occlusion_uv1,
  normal_textured,
  normal_uv1,
  normal_tangents,
  pass_geometry,
  pass_normal,
  pass_geometric_normal,
  pass_uv,
  pass_ids,
  pass_albedo,
  passes_only,
};

struct ShaderFeatureRow {
  ShaderFeature feature;
  std::string_view name;    // in descriptions: "textured"
  std::string_view define;  // in GLSL: "GLINT_TEXTURED"
  std::string_view meaning;
};

// In the order descriptions list them and the defines are written.
inline constexpr std::array<ShaderFeatureRow, 29> shader_features{{
    {ShaderFeature::textured, "textured", "GLINT_TEXTURED", "base colour x an sRGB texture on unit 0"},
    {ShaderFeature::specular, "specular", "GLINT_SPECULAR", "a non-black specular colour: the Phong lobe"},
    {ShaderFeature::attenuation, "attenuation", "GLINT_ATTENUATION", "a point or spot light has k > 0"},
    {ShaderFeature::emissive, "emissive", "GLINT_EMISSIVE", "a non-black emissive colour"},
    {ShaderFeature::orthographic, "orthographic", "GLINT_ORTHOGRAPHIC", "a constant view direction"},
    {ShaderFeature::vertex_color, "vertex-color", "GLINT_VERTEX_COLOR",
     "the mesh has COLOR_0: it multiplies the surface colour and alpha"},
    {ShaderFeature::emissive_textured, "emissive-textured", "GLINT_EMISSIVE_TEXTURED",
     "emissive x an sRGB texture on unit 1"},
    {ShaderFeature::texture_uv1, "texture-uv1", "GLINT_TEXTURE_UV1", "the base colour texture reads TEXCOORD_1"},
    {ShaderFeature::emissive_uv1, "emissive-uv1", "GLINT_EMISSIVE_UV1", "the emissive texture reads TEXCOORD_1"},
    {ShaderFeature::uv_transform, "uv-transform", "GLINT_UV_TRANSFORM",
     "a texture has a KHR_texture_transform other than identity"},
    {ShaderFeature::alpha_mask, "alpha-mask", "GLINT_ALPHA_MASK", "fragments below the alpha cutoff are discarded"},
    {ShaderFeature::alpha_blend, "alpha-blend", "GLINT_ALPHA_BLEND", "alpha is written and composited"},
    {ShaderFeature::flip_back_normals, "flip-back-normals", "GLINT_FLIP_BACK_NORMALS",
     "double-sided glTF material: back faces are lit with the normal flipped"},
    {ShaderFeature::unlit, "unlit", "GLINT_UNLIT", "points or lines without normals: base colour + emissive"},
    {ShaderFeature::vertex_lighting, "vertex-lighting", "GLINT_VERTEX_LIGHTING",
     "--lighting vertex: lit per vertex, the surface colour multiplied in per fragment"},
    {ShaderFeature::metallic_roughness_textured, "metallic-roughness-textured", "GLINT_METALLIC_ROUGHNESS_TEXTURE",
     "shininess and specular colour mapped per pixel from a metallic-roughness texture on unit 2"},
    {ShaderFeature::metallic_roughness_uv1, "metallic-roughness-uv1", "GLINT_METALLIC_ROUGHNESS_UV1",
     "the metallic-roughness texture reads TEXCOORD_1"},
    {ShaderFeature::occlusion_textured, "occlusion-textured", "GLINT_OCCLUSION_TEXTURE",
     "the ambient term scaled by an occlusion texture on unit 3"},
    {ShaderFeature::occlusion_uv1, "occlusion-uv1", "GLINT_OCCLUSION_UV1", "the occlusion texture reads TEXCOORD_1"},
    {ShaderFeature::normal_textured, "normal-textured", "GLINT_NORMAL_TEXTURE",
     "the normal from a tangent-space normal texture on unit 4"},
    {ShaderFeature::normal_uv1, "normal-uv1", "GLINT_NORMAL_UV1", "the normal texture reads TEXCOORD_1"},
    {ShaderFeature::normal_tangents, "normal-tangents", "GLINT_NORMAL_TANGENTS",
     "the normal texture's frame from the mesh's TANGENT (else from screen-space derivatives)"},
    // The ground-truth passes (docs/passes.md): each an output at a fixed location, the attachment of that index.
    {ShaderFeature::pass_geometry, "pass-geometry", "GLINT_PASS_GEOMETRY",
     "writes the view-space position (depth, distance and position passes) to attachment 1"},
    {ShaderFeature::pass_normal, "pass-normal", "GLINT_PASS_NORMAL", "writes the shading normal to attachment 2"},
    {ShaderFeature::pass_geometric_normal, "pass-geometric-normal", "GLINT_PASS_GEOMETRIC_NORMAL",
     "writes the face normal to attachment 3"},
    {ShaderFeature::pass_uv, "pass-uv", "GLINT_PASS_UV", "writes TEXCOORD_0 to attachment 4"},
    {ShaderFeature::pass_ids, "pass-ids", "GLINT_PASS_IDS",
     "writes the instance, material and mesh IDs to attachment 5"},
    {ShaderFeature::pass_albedo, "pass-albedo", "GLINT_PASS_ALBEDO",
     "writes the unlit surface colour and coverage to attachment 6"},
    {ShaderFeature::passes_only, "passes-only", "GLINT_PASSES_ONLY",
     "MSAA with point-sampled passes: their single-sample draw, no lighting (docs/passes.md, \"Edges\")"},
}};

constexpr int max_lights_per_type = 64;  // 3 x 64 lights x 64 bytes fits the 16 KiB minimum block size

struct ShaderKey {
  std::uint32_t features = 0;  // bit i: ShaderFeature i
  std::uint8_t point_lights = 0;
  std::uint8_t directional_lights = 0;
  std::uint8_t spot_lights = 0;

  bool has(ShaderFeature feature) const { return (features >> static_cast<int>(feature)) & 1u; }
  ShaderKey& set(ShaderFeature feature, bool on = true) {
    const std::uint32_t bit = 1u << static_cast<int>(feature);
    features = on ? (features | bit) : (features & ~bit);
    return *this;
  }

  std::uint64_t packed() const;
  bool operator==(const ShaderKey&) const = default;
  // "textured specular attenuation | 1 point, 0 directional, 0 spot" ("constant" without features).
  std::string describe() const;
  std::vector<std::string_view> feature_names() const;
  std::string glsl_defines() const;  // "#define GLINT_TEXTURED\n..."
};

// The full source of one stage: "#version 330 core", the defines, common.glsl, then the stage's file.
std::string shader_source(const ShaderKey& key, bool fragment_stage);

// The features that write a ground-truth pass (pass_geometry ... pass_albedo).
bool is_pass_feature(ShaderFeature feature);

// The MSAA resolve program's stages (shaders/resolve.*) for `samples` samples per pixel, resolving the filtered passes
// whose features `passes` has too and clearing the point-sampled ones it has.
std::string resolve_shader_source(int samples, bool fragment_stage, const ShaderKey& passes = {});
// The clear-by-draw program's stages (shaders/clear.frag over resolve.vert's triangle), writing the passes whose
// features `passes` has beside the colour.
std::string clear_shader_source(const ShaderKey& passes, bool fragment_stage);

}  // namespace glint
