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

layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;

const vec3 kKeyDirection = vec3(-0.35, 0.55, 0.76);   // towards the light, view space
const vec3 kFillDirection = vec3(0.7, 0.1, 0.7);
const float kKey = 0.85, kFill = 0.3, kAmbient = 0.18, kSpecular = 0.15, kShininess = 32.0;

void main() {
  vec4 base = u_base_color_factor * v_color;
  if (u_has_texture) base *= texture(u_base_color_texture, v_uv);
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
