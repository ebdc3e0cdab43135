// Transforms to view space, where all lighting happens: the camera sits at the origin, so positions stay
// small near the viewer however far the scene lies from the world origin.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

out vec3 view_position;
out vec3 view_normal;
out vec2 uv;

void main() {
  vec4 position = model_view * vec4(in_position, 1.0);
  view_position = position.xyz;
  view_normal = mat3(normal_matrix) * in_normal;
  uv = in_uv;
  gl_Position = projection * position;
}
