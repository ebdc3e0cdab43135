// The MSAA resolve as glint's own draw (docs/dev/architecture.md, "MSAA resolve"): each pixel is the mean of its
// GLINT_SAMPLES samples, what glBlitFramebuffer computes, but in a program that Mesa's disk cache keeps, where
// llvmpipe compiles the blit's internal shader again in every process. An sRGB target's samples are decoded by the
// fetch and the mean encoded again on write (GL_FRAMEBUFFER_SRGB), as the blit does.
uniform sampler2DMS multisampled_color;
// Where the storage's first column and row lie in the single-sample band: the storage holds only the columns the
// geometry reaches (docs/dev/architecture.md, "MSAA only where the geometry is").
uniform ivec2 storage_origin;
out vec4 resolved;

void main() {
  // The target holds the same band of rows as the multisample storage (docs/dev/architecture.md, "MSAA in bands").
  ivec2 pixel = ivec2(gl_FragCoord.xy) - storage_origin;
  vec4 sum = vec4(0.0);
  for (int i = 0; i < GLINT_SAMPLES; ++i) sum += texelFetch(multisampled_color, pixel, i);
  resolved = sum * (1.0 / float(GLINT_SAMPLES));
}
