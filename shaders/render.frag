#version 330 core
// Shading for `skinbake render`, in linear colour (sRGB encoding happens when 8-bit files are
// written). Lit: Blinn-Phong with a key light that follows the camera (above left of it), a
// dimmer fill from the right and an ambient term; two-sided (back faces use the flipped normal).
// u_shading: 0 lit, 1 normals (view-space normal as colour), 2 unlit (base colour only).
// With SKINBAKE_PASSES (render --passes, after render.geom) the same fragment also writes the
// pass targets (render/passes.h): world normal and depth, joint and mesh ids, uv. With
// SKINBAKE_CENTRE_DRAW it writes only those and the distance (renderer.cpp, centre_draw_).
in Varyings {
  vec3 view_position;
  vec3 view_normal;
  vec2 uv;
  vec4 color;
  float depth;
#ifdef SKINBAKE_PASSES
  vec3 world_normal;
#endif
} fs_in;

uniform vec4 u_base_color_factor;
uniform sampler2D u_base_color_texture;
uniform bool u_has_texture;
uniform int u_shading;
uniform bool u_map_weight;  // fs_in.color.r is a weight: Turbo per fragment (weights pass)
uniform int u_contours;     // with u_map_weight: iso-lines every 1 / u_contours (0: none)

layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;

#ifdef SKINBAKE_PASSES
uniform uint u_mesh_id;  // scene mesh index + 1
layout(location = 2) out vec4 out_normal_depth;
layout(location = 3) out uvec2 out_ids;  // joint id, mesh id
layout(location = 4) out vec2 out_uv;

#ifdef SKINBAKE_JOINT_PASS
in PassFragment {
  flat uvec4 ids[3];
  flat vec4 weights[3];
  vec3 barycentric;
} fs_pass;

// The joint with the largest weight interpolated at this fragment among the corners' strongest
// four (ties: the lower id, so that the answer does not depend on corner order).
uint dominant_joint() {
  uint best = 0u;
  float best_weight = -1.0;
  for (int corner = 0; corner < 3; ++corner) {
    for (int slot = 0; slot < 4; ++slot) {
      uint id = fs_pass.ids[corner][slot];
      if (id == 0u) continue;
      float weight = 0.0;
      for (int c = 0; c < 3; ++c)
        for (int s = 0; s < 4; ++s)
          if (fs_pass.ids[c][s] == id) weight += fs_pass.barycentric[c] * fs_pass.weights[c][s];
      if (weight > best_weight || (weight == best_weight && id < best)) {
        best = id;
        best_weight = weight;
      }
    }
  }
  return best;
}
#else
uint dominant_joint() { return 0u; }
#endif

void write_passes() {
  vec3 n = length(fs_in.world_normal) > 0.0 ? normalize(fs_in.world_normal) : vec3(0.0);
  if (!gl_FrontFacing) n = -n;  // drawn two-sided: the side the camera sees
  out_normal_depth = vec4(n, fs_in.depth);
  out_ids = uvec2(dominant_joint(), u_mesh_id);
  out_uv = fs_in.uv;
}
#endif

const vec3 kKeyDirection = vec3(-0.35, 0.55, 0.76);   // towards the light, view space
const vec3 kFillDirection = vec3(0.7, 0.1, 0.7);
const float kKey = 0.85, kFill = 0.3, kAmbient = 0.18, kSpecular = 0.15, kShininess = 32.0;

// Turbo (Mikhailov, Google 2019), the polynomial fit weight_colors.cpp uses on the CPU: t -> sRGB.
vec3 turbo_srgb(float t) {
  t = clamp(t, 0.0, 1.0);
  const vec4 kRed4 = vec4(0.13572138, 4.61539260, -42.66032258, 132.13108234);
  const vec4 kGreen4 = vec4(0.09140261, 2.19418839, 4.84296658, -14.18503333);
  const vec4 kBlue4 = vec4(0.10667330, 12.64194608, -60.58204836, 110.36276771);
  const vec2 kRed2 = vec2(-152.94239396, 59.28637943);
  const vec2 kGreen2 = vec2(4.27729857, 2.82956604);
  const vec2 kBlue2 = vec2(-89.90310912, 27.34824973);
  vec4 v4 = vec4(1.0, t, t * t, t * t * t);
  vec2 v2 = v4.zw * v4.z;
  return clamp(vec3(dot(v4, kRed4) + dot(v2, kRed2), dot(v4, kGreen4) + dot(v2, kGreen2),
                    dot(v4, kBlue4) + dot(v2, kBlue2)),
               0.0, 1.0);
}

vec3 srgb_to_linear(vec3 s) {
  return mix(s / 12.92, pow((s + 0.055) / 1.055, vec3(2.4)), greaterThan(s, vec3(0.04045)));
}

void main() {
#ifdef SKINBAKE_PASSES
  write_passes();
#endif
#ifdef SKINBAKE_CENTRE_DRAW  // the single-sampled draw beside an MSAA one: no colour target
  out_depth = fs_in.depth;
  out_color = vec4(0.0);
  return;
#endif
  vec4 base = u_map_weight ? vec4(srgb_to_linear(turbo_srgb(fs_in.color.r)), 1.0)
                           : u_base_color_factor * fs_in.color;
  if (u_has_texture) base *= texture(u_base_color_texture, fs_in.uv);
  if (u_map_weight && u_contours > 0) {
    // Distance to the nearest multiple of 1 / K, in pixels of the weight's screen gradient.
    float k = fs_in.color.r * float(u_contours);
    float pixels = abs(fract(k + 0.5) - 0.5) / max(fwidth(k), 1e-6);
    // 3 % of the colour (about a fifth once sRGB-encoded) within a pixel, then a 1-pixel fade.
    base.rgb *= mix(0.03, 1.0, clamp(pixels - 1.0, 0.0, 1.0));
  }
  vec3 n = length(fs_in.view_normal) > 0.0 ? normalize(fs_in.view_normal) : vec3(0.0, 0.0, 1.0);
  if (!gl_FrontFacing) n = -n;
  out_depth = fs_in.depth;
  if (u_shading == 1) {
    out_color = vec4(n * 0.5 + 0.5, 1.0);
    return;
  }
  if (u_shading == 2) {
    out_color = vec4(base.rgb, 1.0);
    return;
  }
  vec3 to_eye = normalize(-fs_in.view_position);
  vec3 light = vec3(kAmbient);
  vec3 specular = vec3(0.0);
  for (int i = 0; i < 2; ++i) {
    vec3 l = normalize(i == 0 ? kKeyDirection : kFillDirection);
    float strength = i == 0 ? kKey : kFill;
    light += strength * max(dot(n, l), 0.0);
    vec3 h = normalize(l + to_eye);
    specular += strength * kSpecular * pow(max(dot(n, h), 0.0), kShininess) * step(0.0, dot(n, l));
  }
  out_color = vec4(base.rgb * light + specular, 1.0);  // surfaces are opaque (no alpha modes yet)
}
