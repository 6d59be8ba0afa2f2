// Skinning, shared by every GPU path; the same math as the CPU reference
// (lib/skin/cpu_skinner.cpp, SPEC.md):
// 1. morph targets: p = p0 + sum_t w_t * dP_t, n = n0 + sum_t w_t * dN_t;
// 2. linear blend skinning, p' = sum_i w_i * skin(j_i) * p and n' = normalize(sum_i w_i * N(j_i) * n)
//    with N = inverse-transpose of skin's 3x3 (computed on the CPU in double precision); or
//    dual-quaternion skinning, p' = R_b * (S_b * p) + t_b (lib/anim/dual_quaternion.h).
// Weights arrive normalized; a vertex whose weights are all zero keeps its morphed position and
// normal.
//
// Joint data: a buffer texture of RGBA32F texels, 7 per joint. Linear: the 4 columns of skin(j),
// then the 3 columns of N(j) (xyz used). Dual quaternion: the real and dual quaternion (xyzw),
// then the 3 columns of the stretch S(j). u_joint_base offsets the joint indices of the current
// mesh.
//
// Morph targets: u_morph_deltas holds the current mesh's deltas, 2 texels (position, normal) per
// vertex and target, target-major. Only the frame's targets with a non-zero weight are visited:
// u_morph_count texels of u_joints from u_morph_first, each (target index, weight, 0, 0). So
// there is no fixed target limit, and idle targets cost nothing.

uniform samplerBuffer u_joints;
uniform int u_joint_base;
uniform int u_skinning;  // 0 linear blend, 1 dual quaternion
uniform samplerBuffer u_morph_deltas;
uniform int u_morph_first;
uniform int u_morph_count;
uniform int u_morph_vertices;

in vec3 a_position;
in vec3 a_normal;
in ivec4 a_joints0;  // influence slots 0-3
in ivec4 a_joints1;  // influence slots 4-7
in vec4 a_weights0;
in vec4 a_weights1;

vec4 joint_texel(int joint, int i) { return texelFetch(u_joints, (u_joint_base + joint) * 7 + i); }

mat4 joint_matrix(int joint) {
  return mat4(joint_texel(joint, 0), joint_texel(joint, 1), joint_texel(joint, 2), joint_texel(joint, 3));
}

mat3 joint_mat3(int joint, int first) {
  return mat3(joint_texel(joint, first).xyz, joint_texel(joint, first + 1).xyz,
              joint_texel(joint, first + 2).xyz);
}

void morph(inout vec3 p, inout vec3 n) {
  for (int i = 0; i < u_morph_count; ++i) {
    vec4 entry = texelFetch(u_joints, u_morph_first + i);
    int texel = (int(entry.x) * u_morph_vertices + gl_VertexID) * 2;
    p += entry.y * texelFetch(u_morph_deltas, texel).xyz;
    n += entry.y * texelFetch(u_morph_deltas, texel + 1).xyz;
  }
}

vec3 unit_or_zero(vec3 n) {
  float len = length(n);
  return len > 0.0 ? n / len : vec3(0.0);
}

// Rotation matrix of a unit quaternion (xyzw).
mat3 quat_matrix(vec4 q) {
  float x = q.x, y = q.y, z = q.z, w = q.w;
  return mat3(1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y),
              2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x),
              2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y));
}

vec4 quat_multiply(vec4 a, vec4 b) {
  return vec4(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

void skin_linear(vec3 p_in, vec3 n_in, out vec3 position, out vec3 normal) {
  vec4 p = vec4(0.0);
  vec3 n = vec3(0.0);
  float total = 0.0;
  for (int i = 0; i < 8; ++i) {
    float w = i < 4 ? a_weights0[i] : a_weights1[i - 4];
    if (w == 0.0) continue;
    int j = i < 4 ? a_joints0[i] : a_joints1[i - 4];
    p += w * (joint_matrix(j) * vec4(p_in, 1.0));
    n += w * (joint_mat3(j, 4) * n_in);
    total += w;
  }
  if (total == 0.0) {
    p = vec4(p_in, 1.0);
    n = n_in;
  }
  position = p.xyz;
  normal = unit_or_zero(n);
}

void skin_dual_quaternion(vec3 p_in, vec3 n_in, out vec3 position, out vec3 normal) {
  vec4 real = vec4(0.0), dual = vec4(0.0), first = vec4(0.0);
  mat3 stretch = mat3(0.0);
  bool weighted = false;
  for (int i = 0; i < 8; ++i) {
    float w = i < 4 ? a_weights0[i] : a_weights1[i - 4];
    if (w == 0.0) continue;
    int j = i < 4 ? a_joints0[i] : a_joints1[i - 4];
    vec4 q = joint_texel(j, 0);
    if (!weighted) first = q;
    float signed_w = dot(q, first) < 0.0 ? -w : w;
    real += signed_w * q;
    dual += signed_w * joint_texel(j, 1);
    stretch += w * joint_mat3(j, 2);
    weighted = true;
  }
  if (!weighted) {
    position = p_in;
    normal = unit_or_zero(n_in);
    return;
  }
  float len = length(real);
  real /= len;
  dual /= len;
  vec3 translation = 2.0 * quat_multiply(dual, vec4(-real.xyz, real.w)).xyz;
  mat3 rotation = quat_matrix(real);
  position = rotation * (stretch * p_in) + translation;
  normal = unit_or_zero(rotation * (transpose(inverse(stretch)) * n_in));
}

void skin_vertex(out vec3 position, out vec3 normal) {
  vec3 p = a_position, n = a_normal;
  morph(p, n);
  if (u_skinning == 1)
    skin_dual_quaternion(p, n, position, normal);
  else
    skin_linear(p, n, position, normal);
}
