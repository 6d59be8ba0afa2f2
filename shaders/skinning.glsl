// Linear blend skinning, shared by every GPU path (SPEC.md, and the CPU reference in
// lib/skin/cpu_skinner.cpp): p' = sum_i w_i * skin(j_i) * p and
// n' = normalize(sum_i w_i * N(j_i) * n), N = inverse-transpose of skin's 3x3 (computed on the
// CPU in double precision). Weights arrive normalized; a vertex whose weights are all zero
// keeps its stored position and normal.
//
// Joint data: a buffer texture of RGBA32F texels, 7 per joint - the 4 columns of skin(j), then
// the 3 columns of N(j) (xyz used). u_joint_base offsets the joint indices of the current mesh.

uniform samplerBuffer u_joints;
uniform int u_joint_base;

in vec3 a_position;
in vec3 a_normal;
in ivec4 a_joints0;  // influence slots 0-3
in ivec4 a_joints1;  // influence slots 4-7
in vec4 a_weights0;
in vec4 a_weights1;

mat4 joint_matrix(int joint) {
  int t = (u_joint_base + joint) * 7;
  return mat4(texelFetch(u_joints, t), texelFetch(u_joints, t + 1), texelFetch(u_joints, t + 2),
              texelFetch(u_joints, t + 3));
}

mat3 joint_normal_matrix(int joint) {
  int t = (u_joint_base + joint) * 7 + 4;
  return mat3(texelFetch(u_joints, t).xyz, texelFetch(u_joints, t + 1).xyz, texelFetch(u_joints, t + 2).xyz);
}

void skin_vertex(out vec3 position, out vec3 normal) {
  vec4 p = vec4(0.0);
  vec3 n = vec3(0.0);
  float total = 0.0;
  for (int i = 0; i < 8; ++i) {
    float w = i < 4 ? a_weights0[i] : a_weights1[i - 4];
    if (w == 0.0) continue;
    int j = i < 4 ? a_joints0[i] : a_joints1[i - 4];
    p += w * (joint_matrix(j) * vec4(a_position, 1.0));
    n += w * (joint_normal_matrix(j) * a_normal);
    total += w;
  }
  if (total == 0.0) {
    p = vec4(a_position, 1.0);
    n = a_normal;
  }
  position = p.xyz;
  float len = length(n);
  normal = len > 0.0 ? n / len : vec3(0.0);
}
