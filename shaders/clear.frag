// A clear of colour attachments as a draw of one triangle over the band (resolve.vert), for texels wider than 8 bytes:
// llvmpipe clears such a texel with one memcpy call per sample (and per pixel without MSAA), and this draw with vector
// stores (docs/dev/architecture.md, "MSAA in bands"). The values are the clear's, bit for bit: the colour's uniform
// (masked off where the GL clears the colour itself) and the passes' background, zeros.
uniform vec4 clear_color;
layout(location = 0) out vec4 cleared;
#ifdef GLINT_PASS_GEOMETRY
layout(location = 1) out vec4 cleared_geometry;
#endif
#ifdef GLINT_PASS_NORMAL
layout(location = 2) out vec4 cleared_normal;
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
layout(location = 3) out vec4 cleared_geometric_normal;
#endif
#ifdef GLINT_PASS_UV
layout(location = 4) out vec2 cleared_uv;
#endif
#ifdef GLINT_PASS_IDS
layout(location = 5) out uvec4 cleared_ids;
#endif
#ifdef GLINT_PASS_ALBEDO
layout(location = 6) out vec4 cleared_albedo;
#endif

void main() {
  cleared = clear_color;
#ifdef GLINT_PASS_GEOMETRY
  cleared_geometry = vec4(0.0);
#endif
#ifdef GLINT_PASS_NORMAL
  cleared_normal = vec4(0.0);
#endif
#ifdef GLINT_PASS_GEOMETRIC_NORMAL
  cleared_geometric_normal = vec4(0.0);
#endif
#ifdef GLINT_PASS_UV
  cleared_uv = vec2(0.0);
#endif
#ifdef GLINT_PASS_IDS
  cleared_ids = uvec4(0u);
#endif
#ifdef GLINT_PASS_ALBEDO
  cleared_albedo = vec4(0.0);
#endif
}
