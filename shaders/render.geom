#version 330 core
// Only with render --passes including joint (SKINBAKE_PASSES and SKINBAKE_JOINT_PASS): gives every fragment all three corners' joint influences and its
// barycentric position, so that render.frag can take the joint with the largest interpolated
// weight per pixel (a per-vertex id would jump at the triangle's middle, not where weights cross).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in Varyings {
  vec3 view_position;
  vec3 view_normal;
  vec2 uv;
  vec4 color;
  float depth;
  vec3 world_normal;
} gs_in[];
out Varyings {
  vec3 view_position;
  vec3 view_normal;
  vec2 uv;
  vec4 color;
  float depth;
  vec3 world_normal;
} gs_out;

in PassVertex {
  flat uvec4 ids;
  vec4 weights;
} gs_pass_in[];
out PassFragment {
  flat uvec4 ids[3];
  flat vec4 weights[3];
  vec3 barycentric;
} gs_pass;

void main() {
  for (int corner = 0; corner < 3; ++corner) {
    gs_out.view_position = gs_in[corner].view_position;
    gs_out.view_normal = gs_in[corner].view_normal;
    gs_out.uv = gs_in[corner].uv;
    gs_out.color = gs_in[corner].color;
    gs_out.depth = gs_in[corner].depth;
    gs_out.world_normal = gs_in[corner].world_normal;
    for (int i = 0; i < 3; ++i) {
      gs_pass.ids[i] = gs_pass_in[i].ids;
      gs_pass.weights[i] = gs_pass_in[i].weights;
    }
    gs_pass.barycentric = vec3(corner == 0, corner == 1, corner == 2);
    gl_Position = gl_in[corner].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
