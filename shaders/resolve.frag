// The MSAA resolve as glint's own draw (docs/dev/architecture.md, "MSAA resolve"): each pixel is the mean of its
// GLINT_SAMPLES samples, what glBlitFramebuffer computes, but in a program that Mesa's disk cache keeps, where
// llvmpipe compiles the blit's internal shader again in every process. An sRGB target's samples are decoded by the
// fetch and the mean encoded again on write (GL_FRAMEBUFFER_SRGB), as the blit does.
// The ground-truth passes (docs/passes.md) resolve in the same draw, to the same locations: the albedo and coverage
// as the mean. The point-sampled passes (every other) are not in the multisample storage: their own single-sample
// draw follows into the target (docs/passes.md, "Edges"), and this draw gives them the background, zeros, as a
// clear would (a clear of a 16-byte texel costs llvmpipe a call per texel, this draw a vector store).
uniform sampler2DMS multisampled_color;
// Where the storage's first column and row lie in the single-sample band: the storage holds only the columns the
// geometry reaches (docs/dev/architecture.md, "MSAA only where the geometry is").
uniform ivec2 storage_origin;
layout(location = 0) out vec4 resolved;
#ifdef GLINT_PASS_GEOMETRY
layout(location = 1) out vec4 resolved_geometry;
#endif
#ifdef GLINT_PASS_NORMAL
layout(location = 2) out vec4 resolved_normal;
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
layout(location = 3) out vec4 resolved_geometric_normal;
#endif
#ifdef GLINT_PASS_UV
layout(location = 4) out vec2 resolved_uv;
#endif
#ifdef GLINT_PASS_IDS
layout(location = 5) out uvec4 resolved_ids;
#endif
#ifdef GLINT_PASS_ALBEDO
uniform sampler2DMS multisampled_albedo;
layout(location = 6) out vec4 resolved_albedo;
#endif
void main() {
  // The target holds the same band of rows as the multisample storage (docs/dev/architecture.md, "MSAA in bands").
  ivec2 pixel = ivec2(gl_FragCoord.xy) - storage_origin;
  vec4 sum = vec4(0.0);
  for (int i = 0; i < GLINT_SAMPLES; ++i) sum += texelFetch(multisampled_color, pixel, i);
  resolved = sum * (1.0 / float(GLINT_SAMPLES));
#ifdef GLINT_PASS_GEOMETRY
  resolved_geometry = vec4(0.0);
#endif
#ifdef GLINT_PASS_NORMAL
  resolved_normal = vec4(0.0);
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
  resolved_geometric_normal = vec4(0.0);
#endif
#ifdef GLINT_PASS_UV
  resolved_uv = vec2(0.0);
#endif
#ifdef GLINT_PASS_IDS
  resolved_ids = uvec4(0u);
#endif
#ifdef GLINT_PASS_ALBEDO
  vec4 albedo_sum = vec4(0.0);
  for (int i = 0; i < GLINT_SAMPLES; ++i) albedo_sum += texelFetch(multisampled_albedo, pixel, i);
  resolved_albedo = albedo_sum * (1.0 / float(GLINT_SAMPLES));
#endif
}
