// The tutorial's Phong model (docs/dev/shading.md, "The Phong model"), summed over lights per fragment (lighting.glsl),
// or per vertex under --lighting vertex, where this stage only multiplies the interpolated parts by the surface colour.
in vec3 view_position;
in vec3 view_normal;
in vec2 uv;
#ifdef GLINT_EMISSIVE_TEXTURED
in vec2 emissive_uv;
#endif
#ifdef GLINT_METALLIC_ROUGHNESS_TEXTURE
in vec2 metallic_roughness_uv;
#endif
#ifdef GLINT_OCCLUSION_TEXTURE
in vec2 occlusion_uv;
#endif
#ifdef GLINT_NORMAL_TEXTURE
in vec2 normal_uv;
#ifdef GLINT_NORMAL_TANGENTS
in vec3 view_tangent;
in vec3 view_bitangent;
#endif
#endif
#ifdef GLINT_VERTEX_COLOR
in vec4 vertex_color;
#endif
#ifdef GLINT_VERTEX_LIGHTING
in vec3 vertex_tint;  // lighting.glsl, light_parts: the lights' sum is surface * tint + highlight
in vec3 vertex_highlight;
#ifdef GLINT_FLIP_BACK_NORMALS
in vec3 back_tint;  // the same for the flipped normal, which back faces light with
in vec3 back_highlight;
#endif
#endif

// Both SRGB8_ALPHA8: the GPU decodes to linear.
#ifdef GLINT_TEXTURED
uniform sampler2D base_texture;  // unit 0
#endif
#ifdef GLINT_EMISSIVE_TEXTURED
uniform sampler2D emissive_texture;  // unit 1
#endif
// Data, RGBA8: the codes are the values.
#ifdef GLINT_METALLIC_ROUGHNESS_TEXTURE
uniform sampler2D metallic_roughness_texture;  // unit 2: B metallic, G roughness
#endif
#ifdef GLINT_OCCLUSION_TEXTURE
uniform sampler2D occlusion_texture;  // unit 3: R occlusion
#endif
#ifdef GLINT_NORMAL_TEXTURE
uniform sampler2D normal_texture;  // unit 4: the tangent-space normal as 0.5 + 0.5 n
#endif

layout(location = 0) out vec4 frag_color;
// The ground-truth passes (docs/passes.md), each at the location of its attachment (render/render_target.h).
#ifdef GLINT_PASS_GEOMETRY
layout(location = 1) out vec4 pass_geometry;  // the view-space position, and 1: a surface is here
#endif
#ifdef GLINT_PASS_NORMAL
layout(location = 2) out vec4 pass_normal;
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
layout(location = 3) out vec4 pass_geometric_normal;
#endif
#ifdef GLINT_PASS_UV
in vec2 pass_uv;
layout(location = 4) out vec2 pass_uv_output;
#endif
#ifdef GLINT_PASS_IDS
flat in uvec3 pass_ids;
layout(location = 5) out uvec4 pass_ids_output;
#endif
#ifdef GLINT_PASS_ALBEDO
layout(location = 6) out vec4 pass_albedo;  // the unlit surface colour, and alpha: composited as the colour is
#endif

#ifdef GLINT_NORMAL_TEXTURE
// The normal texture's normal about the unit `normal` (docs/dev/shading.md, "Normal maps"). The tangent is the file's,
// else dp/du from the screen-space derivatives of position and UV (as MikkTSpace takes it from the triangle); either
// is made orthogonal to `normal`, and the bitangent is normal x tangent on the side the file's bitangent, or the
// side of +v that normal_params.y names, lies. The texel's x and y are scaled by the texture's scale. Without a
// frame (UVs that do not vary, a tangent along the normal) the normal is left as it is.
vec3 mapped_normal(vec3 normal, vec3 texel, vec3 dp_dx, vec3 dp_dy, vec2 duv_dx, vec2 duv_dy) {
#ifdef GLINT_NORMAL_TANGENTS
  vec3 along_u = view_tangent;
  vec3 bitangent_side = view_bitangent;
#else
  // [dp/du dp/dv] = [dp_dx dp_dy] [duv_dx duv_dy]^-1, up to the determinant's magnitude (only directions matter).
  float determinant = duv_dx.x * duv_dy.y - duv_dy.x * duv_dx.y;
  if (determinant == 0.0) return normal;
  float orientation = determinant > 0.0 ? 1.0 : -1.0;
  vec3 along_u = orientation * (dp_dx * duv_dy.y - dp_dy * duv_dx.y);
  vec3 bitangent_side = orientation * normal_params.y * (dp_dy * duv_dx.x - dp_dx * duv_dy.x);
#endif
  vec3 tangent;
  if (!safe_normalize(along_u - normal * dot(normal, along_u), tangent)) return normal;
  vec3 bitangent = cross(normal, tangent);
  if (dot(bitangent, bitangent_side) < 0.0) bitangent = -bitangent;
  vec3 m = texel * 2.0 - 1.0;
  vec3 mapped;
  if (!safe_normalize(tangent * (m.x * normal_params.x) + bitangent * (m.y * normal_params.x) + normal * m.z, mapped))
    return normal;
  return mapped;
}
#endif

// The unit normal to light with. Zero or cancelling vertex normals fall back to the face normal from the
// screen-space derivatives, which faces the camera whichever side is seen. A normal texture perturbs the front
// face's normal; a double-sided glTF back face then lights with all of it reversed.
vec3 surface_normal(vec3 dp_dx, vec3 dp_dy, vec3 texel, vec2 duv_dx, vec2 duv_dy) {
  vec3 normal;
  if (!safe_normalize(view_normal, normal)) {
    vec3 face = cross(dp_dx, dp_dy);
    if (!safe_normalize(face, normal)) normal = vec3(0.0, 0.0, 1.0);
    return normal;
  }
#ifdef GLINT_NORMAL_TEXTURE
  normal = mapped_normal(normal, texel, dp_dx, dp_dy, duv_dx, duv_dy);
#endif
#ifdef GLINT_FLIP_BACK_NORMALS
  if (!gl_FrontFacing) normal = -normal;  // glTF: a double-sided back face lights as its front would
#endif
  return normal;
}

// The shading normal is needed where the lights are evaluated here, and for the normal pass.
#if !defined(GLINT_UNLIT) && (!defined(GLINT_VERTEX_LIGHTING) || defined(GLINT_PASS_NORMAL))
#define GLINT_SHADING_NORMAL
#endif

void main() {
  // Everything that takes screen-space derivatives (the face normal, texture lookups) comes before the
  // alpha mask's discard: derivatives are undefined once neighbouring fragments may have left.
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
  // The face's normal, towards the eye: the position's derivatives along the window's x and y lie in its plane.
  vec3 face_normal;
  if (!safe_normalize(cross(dFdx(view_position), dFdy(view_position)), face_normal)) face_normal = vec3(0.0);
#endif
#ifdef GLINT_SHADING_NORMAL
  vec3 dp_dx = dFdx(view_position), dp_dy = dFdy(view_position);
  vec3 normal_texel = vec3(0.5, 0.5, 1.0);
  vec2 duv_dx = vec2(0.0), duv_dy = vec2(0.0);
#ifdef GLINT_NORMAL_TEXTURE
  normal_texel = texture(normal_texture, normal_uv).rgb;
  duv_dx = dFdx(normal_uv);
  duv_dy = dFdy(normal_uv);
#endif
  vec3 normal = surface_normal(dp_dx, dp_dy, normal_texel, duv_dx, duv_dy);
#endif
#if !defined(GLINT_UNLIT) && !defined(GLINT_VERTEX_LIGHTING)
  vec3 to_camera = direction_to_camera(view_position);
#endif
  vec4 surface = base_color;
#ifdef GLINT_TEXTURED
  surface *= texture(base_texture, uv);
#endif
#ifdef GLINT_VERTEX_COLOR
  surface *= vertex_color;
#endif
#ifdef GLINT_EMISSIVE
  vec3 emitted = emissive.rgb;
#ifdef GLINT_EMISSIVE_TEXTURED
  emitted *= texture(emissive_texture, emissive_uv).rgb;
#endif
#endif
#if !defined(GLINT_UNLIT) && !defined(GLINT_VERTEX_LIGHTING)
  surface_specular = specular;
#ifdef GLINT_METALLIC_ROUGHNESS_TEXTURE
  // The constant factors' mapping (docs/dev/shading.md, "From PBR to Phong"), per pixel: the factors times the texture.
  vec2 metallic_roughness = texture(metallic_roughness_texture, metallic_roughness_uv).bg;
  float metallic = clamp(pbr_params.x * metallic_roughness.x, 0.0, 1.0);
  float roughness = clamp(pbr_params.y * metallic_roughness.y, 0.0, 1.0);
  float alpha = max(roughness * roughness, pbr_params.w);
  surface_specular = vec4(mix(vec3(0.04), base_color.rgb, metallic) * (1.0 - roughness),
                          max(0.0, 2.0 / (alpha * alpha) - 2.0));
#endif
#ifdef GLINT_OCCLUSION_TEXTURE
  surface_occlusion = 1.0 + pbr_params.z * (texture(occlusion_texture, occlusion_uv).r - 1.0);
#endif
#endif
#ifdef GLINT_ALPHA_MASK
  if (surface.a < material_params.x) discard;
#endif

#ifdef GLINT_PASSES_ONLY
  // The point-sampled passes' own single-sample draw (docs/passes.md, "Edges"): the colour is masked, nothing is lit.
  frag_color = vec4(0.0);
#else
#if defined(GLINT_UNLIT)
  vec3 linear_color = surface.rgb;
#elif defined(GLINT_VERTEX_LIGHTING)
  vec3 tint = vertex_tint;
  vec3 highlight = vertex_highlight;
#ifdef GLINT_FLIP_BACK_NORMALS
  if (!gl_FrontFacing) {
    tint = back_tint;
    highlight = back_highlight;
  }
#endif
  vec3 linear_color = surface.rgb * tint + highlight;
#else
  vec3 linear_color = sum_of_lights(view_position, normal, to_camera, surface.rgb);
#endif
#ifdef GLINT_EMISSIVE
  linear_color += emitted;
#endif
  // Saturated where the MSAA resolve, which sums up to 16 samples, stays finite (common.glsl).
  linear_color = min(linear_color, vec3(largest_output));
#ifdef GLINT_ALPHA_BLEND
  frag_color = vec4(linear_color, surface.a);
#else
  frag_color = vec4(linear_color, 1.0);  // opaque and mask: alpha is coverage, never translucency
#endif
#endif
#ifdef GLINT_PASS_GEOMETRY
  pass_geometry = vec4(view_position, 1.0);
#endif
#ifdef GLINT_PASS_NORMAL
#ifdef GLINT_SHADING_NORMAL
  pass_normal = vec4(normal, 0.0);
#else
  pass_normal = vec4(0.0);  // points and lines without normals
#endif
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
  pass_geometric_normal = vec4(face_normal, 0.0);
#endif
#ifdef GLINT_PASS_UV
  pass_uv_output = pass_uv;
#endif
#ifdef GLINT_PASS_IDS
  pass_ids_output = uvec4(pass_ids, 0u);
#endif
#ifdef GLINT_PASS_ALBEDO
#ifdef GLINT_ALPHA_BLEND
  pass_albedo = vec4(surface.rgb, surface.a);
#else
  pass_albedo = vec4(surface.rgb, 1.0);
#endif
#endif
}
