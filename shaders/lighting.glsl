// The Phong model's per-light terms (docs/dev/shading.md, "The Phong model"), shared by both stages: the fragment stage
// lights every fragment with sum_of_lights, the vertex stage every vertex with light_parts under
// --lighting vertex. Written so that no input produces NaN or Inf: llvmpipe flushes denormals, returns NaN for pow
// of negatives and 0 for pow(0, 0) (docs/dev/numerics.md, "Shader functions"), so every normalisation is pre-scaled,
// the specular base is clamped, and x^0 is handled explicitly.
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

// What the fragment stage lights with: the specular colour and shininess (the material's, or mapped per pixel from a
// metallic-roughness texture) and the ambient occlusion factor (1, or from an occlusion texture). The vertex stage
// never writes them and lights with the material's own values.
vec4 surface_specular = vec4(0.0);
float surface_occlusion = 1.0;

// a C L, where a is the material's coefficient if it replaces the lights' (extras.glint.phong), else the light's,
// times the light's ambient scale (and the surface's occlusion).
vec3 ambient_term(Light light, vec3 surface_color) {
  float coefficient = material_params.y >= 0.0 ? material_params.y : light.params.y;
  return coefficient * light.params.z * surface_occlusion * surface_color * light.intensities.rgb;
}

// One light's contribution. distance_factor scales diffuse and specular only: attenuation, times 0 outside
// a spot's cone.
vec3 shade(Light light, vec3 to_light, float distance_factor, vec3 normal, vec3 to_camera, vec3 surface_color) {
  vec3 ambient = ambient_term(light, surface_color);
  float diffuse_coefficient = max(0.0, dot(normal, to_light));
  if (!(diffuse_coefficient > 0.0)) return ambient;
  vec3 lit = diffuse_coefficient * surface_color;
#ifdef GLINT_SPECULAR
  lit += specular_lobe(reflect(-to_light, normal), to_camera, surface_specular.a) * surface_specular.rgb;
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

// The direction from `position` towards the camera: fixed for an orthographic view.
vec3 direction_to_camera(vec3 position) {
  vec3 to_camera;
#ifdef GLINT_ORTHOGRAPHIC
  to_camera = vec3(0.0, 0.0, 1.0);
#else
  if (!safe_normalize(-position, to_camera)) to_camera = vec3(0.0, 0.0, 1.0);
#endif
  return to_camera;
}

#if GLINT_POINT_LIGHTS > 0 || GLINT_SPOT_LIGHTS > 0
// The unit vector from `position` to a point or spot light and the factor on its diffuse and specular terms
// (attenuation, times 0 outside a spot's cone: there the light adds only its ambient term, as in the tutorial;
// times glTF's smooth falloff between a spot's inner and outer cone).
// False for a light on the surface, which adds its ambient term only.
bool toward_light(Light light, bool spot, vec3 position, out vec3 to_light, out float distance_factor) {
  vec3 surface_to_light = light.position.xyz - position;
  distance_factor = 0.0;
  if (!safe_normalize(surface_to_light, to_light)) return false;
  float inside_cone = 1.0;
  if (spot) {
    float cosine = dot(-to_light, light.direction.xyz);
    // glTF's falloff (KHR_lights_punctual): saturate((cos - cos(outer)) x scale), squared; else the hard edge.
    float falloff = clamp((cosine - light.direction.w) * light.params.w, 0.0, 1.0);
    inside_cone = light.params.w > 0.0 ? falloff * falloff : (cosine >= light.direction.w ? 1.0 : 0.0);
  }
  distance_factor = inside_cone * attenuation(light, surface_to_light);
  return true;
}
#endif

vec3 sum_of_lights(vec3 position, vec3 normal, vec3 to_camera, vec3 surface_color) {
  vec3 linear_color = vec3(0.0);
  vec3 to_light;
  float distance_factor;
#if GLINT_POINT_LIGHTS > 0
  for (int i = 0; i < GLINT_POINT_LIGHTS; ++i) {
    Light light = point_lights[i];
    linear_color += toward_light(light, false, position, to_light, distance_factor)
                        ? shade(light, to_light, distance_factor, normal, to_camera, surface_color)
                        : ambient_term(light, surface_color);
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
    linear_color += toward_light(light, true, position, to_light, distance_factor)
                        ? shade(light, to_light, distance_factor, normal, to_camera, surface_color)
                        : ambient_term(light, surface_color);
  }
#endif
  return linear_color;
}

#ifdef GLINT_VERTEX_LIGHTING
// Per-vertex (Gouraud) lighting, split so that each fragment's surface colour can multiply it: the sum over lights
// is C * tint + highlight, tint the ambient and diffuse factors a s L + f max(0, N.L) L, highlight the specular
// terms f lobe S L (docs/dev/shading.md, "Vertex lighting").
void add_light(Light light, vec3 to_light, float distance_factor, vec3 normal, vec3 to_camera, inout vec3 tint,
               inout vec3 highlight) {
  float coefficient = material_params.y >= 0.0 ? material_params.y : light.params.y;
  tint += coefficient * light.params.z * light.intensities.rgb;
  float diffuse_coefficient = max(0.0, dot(normal, to_light));
  if (!(diffuse_coefficient > 0.0)) return;
  tint += distance_factor * diffuse_coefficient * light.intensities.rgb;
#ifdef GLINT_SPECULAR
  highlight += distance_factor * specular_lobe(reflect(-to_light, normal), to_camera, specular.a) * specular.rgb *
               light.intensities.rgb;
#endif
}

// The loop of sum_of_lights, accumulating the two parts instead of the colour: GLSL cannot pass the accumulation
// as a function, and folding both into one loop would reorder the per-fragment path's arithmetic.
void light_parts(vec3 position, vec3 normal, vec3 to_camera, out vec3 tint, out vec3 highlight) {
  tint = vec3(0.0);
  highlight = vec3(0.0);
  vec3 to_light;
  float distance_factor;
#if GLINT_POINT_LIGHTS > 0
  for (int i = 0; i < GLINT_POINT_LIGHTS; ++i) {
    // A light on the surface leaves to_light 0 and the factor 0: its ambient term alone, as in sum_of_lights.
    toward_light(point_lights[i], false, position, to_light, distance_factor);
    add_light(point_lights[i], to_light, distance_factor, normal, to_camera, tint, highlight);
  }
#endif
#if GLINT_DIRECTIONAL_LIGHTS > 0
  for (int i = 0; i < GLINT_DIRECTIONAL_LIGHTS; ++i) {
    add_light(directional_lights[i], directional_lights[i].direction.xyz, 1.0, normal, to_camera, tint, highlight);
  }
#endif
#if GLINT_SPOT_LIGHTS > 0
  for (int i = 0; i < GLINT_SPOT_LIGHTS; ++i) {
    toward_light(spot_lights[i], true, position, to_light, distance_factor);
    add_light(spot_lights[i], to_light, distance_factor, normal, to_camera, tint, highlight);
  }
#endif
}
#endif
