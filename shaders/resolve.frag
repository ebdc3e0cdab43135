// The MSAA resolve as glint's own draw (docs/dev/architecture.md, "MSAA resolve"): each pixel is the mean of its
// GLINT_SAMPLES samples, what glBlitFramebuffer computes, but in a program that Mesa's disk cache keeps, where
// llvmpipe compiles the blit's internal shader again in every process. An sRGB target's samples are decoded by the
// fetch and the mean encoded again on write (GL_FRAMEBUFFER_SRGB), as the blit does.
// The ground-truth passes (docs/passes.md) resolve in the same draw, to the same locations: the albedo and coverage
// as the mean, every other pass as the one sample GLINT_PASS_SAMPLE, the nearest the pixel centre, never mixed.
// Those point-sampled passes are not cleared in every band (a clear of a 16-byte texel costs llvmpipe a call per
// sample): a sample the scene never drew keeps the clear depth, and its passes are the background, zeros.
uniform sampler2DMS multisampled_color;
// Where the storage's first column and row lie in the single-sample band: the storage holds only the columns the
// geometry reaches (docs/dev/architecture.md, "MSAA only where the geometry is").
uniform ivec2 storage_origin;
layout(location = 0) out vec4 resolved;
#ifdef GLINT_PASS_GEOMETRY
uniform sampler2DMS multisampled_geometry;
layout(location = 1) out vec4 resolved_geometry;
#endif
#ifdef GLINT_PASS_NORMAL
uniform sampler2DMS multisampled_normal;
layout(location = 2) out vec4 resolved_normal;
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
uniform sampler2DMS multisampled_geometric_normal;
layout(location = 3) out vec4 resolved_geometric_normal;
#endif
#ifdef GLINT_PASS_UV
uniform sampler2DMS multisampled_uv;
layout(location = 4) out vec2 resolved_uv;
#endif
#ifdef GLINT_PASS_IDS
uniform usampler2DMS multisampled_ids;
layout(location = 5) out uvec4 resolved_ids;
#endif
#ifdef GLINT_PASS_ALBEDO
uniform sampler2DMS multisampled_albedo;
layout(location = 6) out vec4 resolved_albedo;
#endif
#if defined(GLINT_PASS_GEOMETRY) || defined(GLINT_PASS_NORMAL) || defined(GLINT_PASS_GEOMETRIC_NORMAL) || \
    defined(GLINT_PASS_UV) || defined(GLINT_PASS_IDS)
#define GLINT_POINT_SAMPLED
uniform sampler2DMS multisampled_depth;
uniform float clear_depth;
#endif

void main() {
  // The target holds the same band of rows as the multisample storage (docs/dev/architecture.md, "MSAA in bands").
  ivec2 pixel = ivec2(gl_FragCoord.xy) - storage_origin;
  vec4 sum = vec4(0.0);
  for (int i = 0; i < GLINT_SAMPLES; ++i) sum += texelFetch(multisampled_color, pixel, i);
  resolved = sum * (1.0 / float(GLINT_SAMPLES));
#ifdef GLINT_POINT_SAMPLED
  // Blended surfaces neither write the depth nor these passes (docs/passes.md, "Blending").
  bool drawn = texelFetch(multisampled_depth, pixel, GLINT_PASS_SAMPLE).r != clear_depth;
#endif
#ifdef GLINT_PASS_GEOMETRY
  resolved_geometry = drawn ? texelFetch(multisampled_geometry, pixel, GLINT_PASS_SAMPLE) : vec4(0.0);
#endif
#ifdef GLINT_PASS_NORMAL
  resolved_normal = drawn ? texelFetch(multisampled_normal, pixel, GLINT_PASS_SAMPLE) : vec4(0.0);
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
  resolved_geometric_normal = drawn ? texelFetch(multisampled_geometric_normal, pixel, GLINT_PASS_SAMPLE) : vec4(0.0);
#endif
#ifdef GLINT_PASS_UV
  resolved_uv = drawn ? texelFetch(multisampled_uv, pixel, GLINT_PASS_SAMPLE).xy : vec2(0.0);
#endif
#ifdef GLINT_PASS_IDS
  resolved_ids = drawn ? texelFetch(multisampled_ids, pixel, GLINT_PASS_SAMPLE) : uvec4(0u);
#endif
#ifdef GLINT_PASS_ALBEDO
  vec4 albedo_sum = vec4(0.0);
  for (int i = 0; i < GLINT_SAMPLES; ++i) albedo_sum += texelFetch(multisampled_albedo, pixel, i);
  resolved_albedo = albedo_sum * (1.0 / float(GLINT_SAMPLES));
#endif
}
