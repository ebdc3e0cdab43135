// The tutorial's Phong model (docs/shading.md, "The Phong model"), summed over lights, written so that no input
// produces NaN or Inf: llvmpipe flushes denormals, returns NaN for pow of negatives and 0 for pow(0, 0)
// (docs/numerics.md, "Shader functions"), so every normalisation is pre-scaled, the specular base is clamped, and x^0
// is handled explicitly.
in vec3 view_position;
in vec3 view_normal;
in vec2 uv;
#ifdef GLINT_EMISSIVE_TEXTURED
in vec2 emissive_uv;
#endif
#ifdef GLINT_VERTEX_COLOR
in vec4 vertex_color;
#endif

// Both SRGB8_ALPHA8: the GPU decodes to linear.
#ifdef GLINT_TEXTURED
uniform sampler2D base_texture;  // unit 0
#endif
#ifdef GLINT_EMISSIVE_TEXTURED
uniform sampler2D emissive_texture;  // unit 1
#endif

out vec4 frag_color;

// Writes the unit vector of v to `unit` and returns true, or returns false when v has no usable direction.
// Dividing by the largest component first keeps tiny vectors clear of flush-to-zero and huge ones clear of
// overflow; 1e-30 is a normal float, so the test itself survives flush-to-zero (and rejects NaN).
bool safe_normalize(vec3 v, out vec3 unit) {
  float largest = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (!(largest > 1e-30) || isinf(largest)) {
    unit = vec3(0.0);
    return false;
  }
  vec3 scaled = v / largest;
  unit = scaled * inversesqrt(dot(scaled, scaled));
  return true;
}

#ifdef GLINT_SPECULAR
// max(0, R.V)^s for unit R and V. 1 - R.V = |R - V|^2 / 2 holds exactly for unit vectors and keeps the small
// difference that float would round away in R.V itself, so large exponents (near-mirrors) keep their lobe.
float specular_lobe(vec3 reflected, vec3 to_camera, float shininess) {
  if (shininess == 0.0) return 1.0;  // x^0 := 1 wherever the surface is lit
  vec3 difference = reflected - to_camera;
  float one_minus_cos = 0.5 * dot(difference, difference);
  if (one_minus_cos >= 1.0) return 0.0;  // R.V <= 0
  // log(1 - x): a short series where 1 - x would lose x's digits, the library log elsewhere.
  float log_cos = one_minus_cos < 1e-3
                      ? -one_minus_cos * (1.0 + one_minus_cos * (0.5 + one_minus_cos / 3.0))
                      : log(1.0 - one_minus_cos);
  return exp(shininess * log_cos);
}
#endif

// a C L, where a is the material's coefficient if it replaces the lights' (extras.glint.phong), else the light's,
// times the light's ambient scale.
vec3 ambient_term(Light light, vec3 surface_color) {
  float coefficient = material_params.y >= 0.0 ? material_params.y : light.params.y;
  return coefficient * light.params.z * surface_color * light.intensities.rgb;
}

// One light's contribution. distance_factor scales diffuse and specular only: attenuation, times 0 outside
// a spot's cone.
vec3 shade(Light light, vec3 to_light, float distance_factor, vec3 normal, vec3 to_camera, vec3 surface_color) {
  vec3 ambient = ambient_term(light, surface_color);
  float diffuse_coefficient = max(0.0, dot(normal, to_light));
  if (!(diffuse_coefficient > 0.0)) return ambient;
  vec3 lit = diffuse_coefficient * surface_color;
#ifdef GLINT_SPECULAR
  lit += specular_lobe(reflect(-to_light, normal), to_camera, specular.a) * specular.rgb;
#endif
  return ambient + distance_factor * lit * light.intensities.rgb;
}

#if GLINT_POINT_LIGHTS > 0 || GLINT_SPOT_LIGHTS > 0
// 1 / (1 + k d^2), with the k > 0 test first: 0 * inf would be NaN for a light at infinity.
float attenuation(Light light, vec3 surface_to_light) {
#ifdef GLINT_ATTENUATION
  float k = light.params.x;
  if (k > 0.0) return 1.0 / (1.0 + k * dot(surface_to_light, surface_to_light));
#endif
  return 1.0;
}
#endif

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

vec3 direction_to_camera() {
  vec3 to_camera;
#ifdef GLINT_ORTHOGRAPHIC
  to_camera = vec3(0.0, 0.0, 1.0);
#else
  if (!safe_normalize(-view_position, to_camera)) to_camera = vec3(0.0, 0.0, 1.0);
#endif
  return to_camera;
}

vec3 sum_of_lights(vec3 normal, vec3 to_camera, vec3 surface_color) {
  vec3 linear_color = vec3(0.0);
#if GLINT_POINT_LIGHTS > 0
  for (int i = 0; i < GLINT_POINT_LIGHTS; ++i) {
    Light light = point_lights[i];
    vec3 surface_to_light = light.position.xyz - view_position;
    vec3 to_light;
    if (safe_normalize(surface_to_light, to_light)) {
      linear_color += shade(light, to_light, attenuation(light, surface_to_light), normal, to_camera,
                            surface_color);
    } else {
      linear_color += ambient_term(light, surface_color);  // light on the surface: ambient
    }
  }
#endif
#if GLINT_DIRECTIONAL_LIGHTS > 0
  for (int i = 0; i < GLINT_DIRECTIONAL_LIGHTS; ++i) {
    Light light = directional_lights[i];
    linear_color += shade(light, light.direction.xyz, 1.0, normal, to_camera, surface_color);
  }
#endif
#if GLINT_SPOT_LIGHTS > 0
  for (int i = 0; i < GLINT_SPOT_LIGHTS; ++i) {
    Light light = spot_lights[i];
    vec3 surface_to_light = light.position.xyz - view_position;
    vec3 to_light;
    if (safe_normalize(surface_to_light, to_light)) {
      // Outside the cone the light adds only its ambient term, as in the tutorial.
      float inside_cone = dot(-to_light, light.direction.xyz) >= light.direction.w ? 1.0 : 0.0;
      linear_color += shade(light, to_light, inside_cone * attenuation(light, surface_to_light), normal,
                            to_camera, surface_color);
    } else {
      linear_color += ambient_term(light, surface_color);
    }
  }
#endif
  return linear_color;
}

void main() {
  // Everything that takes screen-space derivatives (the face normal, texture lookups) comes before the
  // alpha mask's discard: derivatives are undefined once neighbouring fragments may have left.
#ifndef GLINT_UNLIT
  vec3 normal = surface_normal();
  vec3 to_camera = direction_to_camera();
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
#ifdef GLINT_ALPHA_MASK
  if (surface.a < material_params.x) discard;
#endif

#ifdef GLINT_UNLIT
  vec3 linear_color = surface.rgb;
#else
  vec3 linear_color = sum_of_lights(normal, to_camera, surface.rgb);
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
