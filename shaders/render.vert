#version 330 core
// Draws vertices that bake_skin.vert has already skinned into world space (transform feedback
// output, so the render path and the bake path share one skinning pass and one skinning source).
in vec3 a_world_position;
in vec3 a_world_normal;
in vec2 a_uv;
in vec4 a_color;

uniform mat4 u_view_projection;
uniform mat4 u_view;

out vec3 v_view_position;
out vec3 v_view_normal;
out vec2 v_uv;
out vec4 v_color;
out float v_depth;

void main() {
  vec4 view_position = u_view * vec4(a_world_position, 1.0);
  v_view_position = view_position.xyz;
  v_view_normal = mat3(u_view) * a_world_normal;  // the view matrix is rigid
  v_uv = a_uv;
  v_color = a_color;
  v_depth = -view_position.z;
  gl_Position = u_view_projection * vec4(a_world_position, 1.0);
}
