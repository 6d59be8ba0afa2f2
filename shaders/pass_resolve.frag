#version 330 core
// Resolves multisampled render passes by taking sample 0 of every pixel for all of them: ids
// must never be averaged (the mean of joints 3 and 5 is not joint 4), and depth, normal and uv
// stay those of the same surface as the ids.
uniform sampler2DMS u_normal_depth;
uniform usampler2DMS u_ids;
uniform sampler2DMS u_uv;

layout(location = 0) out vec4 out_normal_depth;
layout(location = 1) out uvec2 out_ids;
layout(location = 2) out vec2 out_uv;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  out_normal_depth = texelFetch(u_normal_depth, pixel, 0);
  out_ids = texelFetch(u_ids, pixel, 0).xy;
  out_uv = texelFetch(u_uv, pixel, 0).xy;
}
