#version 330 core
// Skins one vertex for `skinbake bake`: the results are captured by transform feedback
// (rasterization is discarded), one point per vertex.
#include "skinning.glsl"

out vec3 v_position;
out vec3 v_normal;

void main() { skin_vertex(v_position, v_normal); }
