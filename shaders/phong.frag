// The tutorial's Phong model (docs/shading.md, "The Phong model"), summed over lights per fragment (lighting.glsl), or
// per vertex under --lighting vertex, where this stage only multiplies the interpolated parts by the surface colour.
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

out vec4 frag_color;

// The unit normal to light with. Zero or cancelling vertex normals fall back to the face normal from the
// screen-space derivatives, which faces the camera whichever side is seen.
vec3 surface_normal() {
  vec3 interpolated = view_normal;
#ifdef GLINT_FLIP_BACK_NORMALS
  if (!gl_FrontFacing) interpolated = -interpolated;  // glTF: a double-sided back face lights as its front would
#endif
  vec3 normal;
  if (!safe_normalize(interpolated, normal)) {
    vec3 face = cross(dFdx(view_position), dFdy(view_position));
    if (!safe_normalize(face, normal)) normal = vec3(0.0, 0.0, 1.0);
  }
  return normal;
}

void main() {
  // Everything that takes screen-space derivatives (the face normal, texture lookups) comes before the
  // alpha mask's discard: derivatives are undefined once neighbouring fragments may have left.
#if !defined(GLINT_UNLIT) && !defined(GLINT_VERTEX_LIGHTING)
  vec3 normal = surface_normal();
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
  // The constant factors' mapping (docs/shading.md, "From PBR to Phong"), per pixel: the factors times the texture.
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
}
