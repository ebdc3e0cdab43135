// A clear of the multisample storage's colour and albedo as a draw of one triangle over the band (resolve.vert), for
// colour formats wider than 8 bytes: llvmpipe clears such a texel with one memcpy call per sample, and this draw
// with vector stores (docs/dev/architecture.md, "MSAA in bands"). The values are the clear's, bit for bit.
uniform vec4 clear_color;
layout(location = 0) out vec4 cleared;
#ifdef GLINT_PASS_ALBEDO
layout(location = 6) out vec4 cleared_albedo;
#endif

void main() {
  cleared = clear_color;
#ifdef GLINT_PASS_ALBEDO
  cleared_albedo = vec4(0.0);
#endif
}
