// Transforms to view space, where all lighting happens: the camera sits at the origin, so positions stay
// small near the viewer however far the scene lies from the world origin.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
#if defined(GLINT_TEXTURE_UV1) || defined(GLINT_EMISSIVE_UV1) || defined(GLINT_METALLIC_ROUGHNESS_UV1) || \
    defined(GLINT_OCCLUSION_UV1) || defined(GLINT_NORMAL_UV1)
layout(location = 3) in vec2 in_uv1;
#endif
#ifdef GLINT_NORMAL_TANGENTS
layout(location = 5) in vec4 in_tangent;  // glTF's TANGENT: xyz, and w the bitangent's handedness
#endif
#ifdef GLINT_VERTEX_COLOR
layout(location = 4) in vec4 in_color;
#endif
// Per instance (a divisor of 1): the camera-relative model-view matrix, composed in double on the CPU and then
// rounded once, and the normal matrix, the rescaled cofactor of its upper 3x3, also from the CPU
// (docs/dev/numerics.md, "Scale and position", "Normal matrix").
layout(location = 6) in mat4 model_view;      // locations 6 to 9
layout(location = 10) in mat3 normal_matrix;  // locations 10 to 12
#ifdef GLINT_PASS_IDS
layout(location = 13) in uvec3 in_ids;  // per instance: instance, material and mesh, each index + 1 (docs/passes.md)
flat out uvec3 pass_ids;
#endif
#ifdef GLINT_PASS_UV
out vec2 pass_uv;  // TEXCOORD_0 as the mesh has it, whatever the textures read
#endif

out vec3 view_position;
out vec3 view_normal;
out vec2 uv;  // the base colour texture's
#ifdef GLINT_EMISSIVE_TEXTURED
out vec2 emissive_uv;
#endif
#ifdef GLINT_METALLIC_ROUGHNESS_TEXTURE
out vec2 metallic_roughness_uv;
#endif
#ifdef GLINT_OCCLUSION_TEXTURE
out vec2 occlusion_uv;
#endif
#ifdef GLINT_NORMAL_TEXTURE
out vec2 normal_uv;
#ifdef GLINT_NORMAL_TANGENTS
// Both transformed as the vectors along the surface they are (by the model-view matrix, not the normal matrix): the
// bitangent is w (N x T) in the model's space, so its side survives any mirroring transform.
out vec3 view_tangent;
out vec3 view_bitangent;
#endif
#endif
#ifdef GLINT_VERTEX_COLOR
out vec4 vertex_color;
#endif
#ifdef GLINT_VERTEX_LIGHTING
out vec3 vertex_tint;
out vec3 vertex_highlight;
#ifdef GLINT_FLIP_BACK_NORMALS
out vec3 back_tint;
out vec3 back_highlight;
#endif
#endif

#ifdef GLINT_UV_TRANSFORM
// The transform is affine, so applying it per vertex gives exactly the interpolated per-fragment result.
vec2 transform_uv(vec4 columns[3], vec2 st) {
  return (mat3(columns[0].xyz, columns[1].xyz, columns[2].xyz) * vec3(st, 1.0)).xy;
}
#endif

void main() {
#ifdef GLINT_PASS_IDS
  pass_ids = in_ids;
#endif
#ifdef GLINT_PASS_UV
  pass_uv = in_uv;
#endif
  vec4 position = model_view * vec4(in_position, 1.0);
  view_position = position.xyz;
  view_normal = normal_matrix * in_normal;
#ifdef GLINT_TEXTURE_UV1
  uv = in_uv1;
#else
  uv = in_uv;
#endif
#ifdef GLINT_EMISSIVE_TEXTURED
#ifdef GLINT_EMISSIVE_UV1
  emissive_uv = in_uv1;
#else
  emissive_uv = in_uv;
#endif
#endif
#ifdef GLINT_METALLIC_ROUGHNESS_TEXTURE
#ifdef GLINT_METALLIC_ROUGHNESS_UV1
  metallic_roughness_uv = in_uv1;
#else
  metallic_roughness_uv = in_uv;
#endif
#endif
#ifdef GLINT_OCCLUSION_TEXTURE
#ifdef GLINT_OCCLUSION_UV1
  occlusion_uv = in_uv1;
#else
  occlusion_uv = in_uv;
#endif
#endif
#ifdef GLINT_NORMAL_TEXTURE
#ifdef GLINT_NORMAL_UV1
  normal_uv = in_uv1;
#else
  normal_uv = in_uv;
#endif
#ifdef GLINT_NORMAL_TANGENTS
  view_tangent = mat3(model_view) * in_tangent.xyz;
  view_bitangent = mat3(model_view) * (in_tangent.w * cross(in_normal, in_tangent.xyz));
#endif
#endif
#ifdef GLINT_UV_TRANSFORM
  uv = transform_uv(base_uv_transform, uv);
#ifdef GLINT_EMISSIVE_TEXTURED
  emissive_uv = transform_uv(emissive_uv_transform, emissive_uv);
#endif
#ifdef GLINT_METALLIC_ROUGHNESS_TEXTURE
  metallic_roughness_uv = transform_uv(metallic_roughness_uv_transform, metallic_roughness_uv);
#endif
#ifdef GLINT_OCCLUSION_TEXTURE
  occlusion_uv = transform_uv(occlusion_uv_transform, occlusion_uv);
#endif
#ifdef GLINT_NORMAL_TEXTURE
  normal_uv = transform_uv(normal_uv_transform, normal_uv);
#endif
#endif
#ifdef GLINT_VERTEX_COLOR
  vertex_color = in_color;
#endif
#ifdef GLINT_VERTEX_LIGHTING
  // Lit here, once per vertex (docs/dev/shading.md, "Vertex lighting"). Without derivatives there is no face normal to
  // fall back on: a zero normal faces the camera.
  vec3 to_camera = direction_to_camera(view_position);
  vec3 normal;
  if (!safe_normalize(view_normal, normal)) normal = to_camera;
  light_parts(view_position, normal, to_camera, vertex_tint, vertex_highlight);
#ifdef GLINT_FLIP_BACK_NORMALS
  light_parts(view_position, -normal, to_camera, back_tint, back_highlight);
#endif
#endif
  gl_Position = projection * position;
}
