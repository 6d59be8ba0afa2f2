#version 330 core
// Draws vertices that bake_skin.vert has already skinned into world space (transform feedback
// output, so the render path and the bake path share one skinning pass and one skinning source).
// With SKINBAKE_PASSES (render --passes) it also passes the world normal on, and with
// SKINBAKE_JOINT_PASS each vertex's strongest joints to render.geom.
in vec3 a_world_position;
in vec3 a_world_normal;
in vec2 a_uv;
in vec4 a_color;

uniform mat4 u_view_projection;
uniform mat4 u_view;

out Varyings {
  vec3 view_position;
  vec3 view_normal;
  vec2 uv;
  vec4 color;
  float depth;
#ifdef SKINBAKE_PASSES
  vec3 world_normal;
#endif
} vs_out;

#ifdef SKINBAKE_JOINT_PASS
in uvec4 a_joint_ids;  // passes.h VertexJoints
in vec4 a_joint_weights;
out PassVertex {
  flat uvec4 ids;
  vec4 weights;
} vs_pass;
#endif

void main() {
  vec4 view_position = u_view * vec4(a_world_position, 1.0);
  vs_out.view_position = view_position.xyz;
  vs_out.view_normal = mat3(u_view) * a_world_normal;  // the view matrix is rigid
  vs_out.uv = a_uv;
  vs_out.color = a_color;
  vs_out.depth = -view_position.z;
#ifdef SKINBAKE_PASSES
  vs_out.world_normal = a_world_normal;
#endif
#ifdef SKINBAKE_JOINT_PASS
  vs_pass.ids = a_joint_ids;
  vs_pass.weights = a_joint_weights;
#endif
  gl_Position = u_view_projection * vec4(a_world_position, 1.0);
}
