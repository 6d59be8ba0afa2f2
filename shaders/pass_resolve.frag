#version 330 core
// Resolves multisampled render passes by taking sample 0 of every pixel for all of them: ids
// must never be averaged (the mean of joints 3 and 5 is not joint 4), and depth, normal and uv
// stay those of the same surface as the ids. Only the targets the passes need are defined
// (SKINBAKE_NORMAL_DEPTH, SKINBAKE_IDS, SKINBAKE_UV; renderer.cpp pass_targets).
#ifdef SKINBAKE_NORMAL_DEPTH
uniform sampler2DMS u_normal_depth;
layout(location = 0) out vec4 out_normal_depth;
#endif
#ifdef SKINBAKE_IDS
uniform usampler2DMS u_ids;
layout(location = 1) out uvec2 out_ids;
#endif
#ifdef SKINBAKE_UV
uniform sampler2DMS u_uv;
layout(location = 2) out vec2 out_uv;
#endif

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
#ifdef SKINBAKE_NORMAL_DEPTH
  out_normal_depth = texelFetch(u_normal_depth, pixel, 0);
#endif
#ifdef SKINBAKE_IDS
  out_ids = texelFetch(u_ids, pixel, 0).xy;
#endif
#ifdef SKINBAKE_UV
  out_uv = texelFetch(u_uv, pixel, 0).xy;
#endif
}
