#version 330 core
// Shading for `skinbake render`, in linear colour (sRGB encoding happens when 8-bit files are
// written). Lit: Blinn-Phong with a key light that follows the camera (above left of it), a
// dimmer fill from the right and an ambient term; two-sided (back faces use the flipped normal).
// u_shading: 0 lit, 1 normals (view-space normal as colour), 2 unlit (base colour only).
in vec3 v_view_position;
in vec3 v_view_normal;
in vec2 v_uv;
in vec4 v_color;
in float v_depth;

uniform vec4 u_base_color_factor;
uniform sampler2D u_base_color_texture;
uniform bool u_has_texture;
uniform int u_shading;
uniform bool u_map_weight;  // v_color.r is a weight: Turbo per fragment (weights pass)
uniform int u_contours;     // with u_map_weight: iso-lines every 1 / u_contours (0: none)

layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;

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
  vec4 base = u_map_weight ? vec4(srgb_to_linear(turbo_srgb(v_color.r)), 1.0)
                           : u_base_color_factor * v_color;
  if (u_has_texture) base *= texture(u_base_color_texture, v_uv);
  if (u_map_weight && u_contours > 0) {
    // Distance to the nearest multiple of 1 / K, in pixels of the weight's screen gradient.
    float k = v_color.r * float(u_contours);
    float pixels = abs(fract(k + 0.5) - 0.5) / max(fwidth(k), 1e-6);
    // 3 % of the colour (about a fifth once sRGB-encoded) within a pixel, then a 1-pixel fade.
    base.rgb *= mix(0.03, 1.0, clamp(pixels - 1.0, 0.0, 1.0));
  }
  vec3 n = length(v_view_normal) > 0.0 ? normalize(v_view_normal) : vec3(0.0, 0.0, 1.0);
  if (!gl_FrontFacing) n = -n;
  out_depth = v_depth;
  if (u_shading == 1) {
    out_color = vec4(n * 0.5 + 0.5, 1.0);
    return;
  }
  if (u_shading == 2) {
    out_color = vec4(base.rgb, 1.0);
    return;
  }
  vec3 to_eye = normalize(-v_view_position);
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
