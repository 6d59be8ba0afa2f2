// Render passes for training data (`render --passes depth,normal,joint,mesh,uv`, README
// "Passes"): per-pixel planes that come out of the same draw as the colour frame (multiple render
// targets), which pass ids mean which joint or mesh, and the files they are written to.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace skinbake {

struct PassSet {
  bool depth = false, normal = false, joint = false, mesh = false, uv = false;
  bool any() const { return depth || normal || joint || mesh || uv; }
};
// "depth,normal,joint,mesh,uv" (any subset, any order; "" none). Throws InputError.
PassSet parse_passes(const std::string& names);
std::vector<std::string> pass_names(const PassSet& passes);  // in the order above

// One frame's passes, rows top to bottom, each width * height (normal: * 3, uv: * 2); a plane is
// empty when its pass was not asked for. Background pixels are 0 in every plane.
struct PassPlanes {
  int width = 0, height = 0;
  std::vector<float> depth;          // camera-space z (along the view axis), metres
  std::vector<float> normal;         // world-space unit normal, turned towards the camera
  std::vector<std::uint16_t> joint;  // pass_joint_nodes index + 1; kNoJoint: rigid, on no joint
  std::vector<std::uint16_t> mesh;   // scene mesh index + 1
  std::vector<float> uv;             // TEXCOORD_0 (0, 0 where a mesh has none)
};
inline constexpr std::uint16_t kNoJoint = 0xffff;

// The joints the joint pass numbers: every joint of every skin in skin order, each node once
// (the order --annotations lists keypoints in by default). Values are node indices.
std::vector<int> pass_joint_nodes(const Scene& scene);

// A vertex's four largest normalized influences as joint pass ids (unused: id 0, weight 0). The
// renderer interpolates them over each triangle and takes the largest per pixel.
struct VertexJoints {
  std::array<std::uint32_t, 4> ids{};
  glm::vec4 weights{0.0f};
};
// One list per scene mesh, one entry per vertex. A rigid mesh gets its node's id with weight 1
// when that node is a joint, else kNoJoint.
std::vector<std::vector<VertexJoints>> pass_vertex_joints(const Scene& scene);

// What the ids of the joint and mesh passes mean (joint_palette.json, mesh_palette.json): per id,
// the name, the node (joints: its index; meshes: the instancing node's name) or mesh index, and a
// display colour (sRGB 0-255).
nlohmann::json joint_palette(const Scene& scene);
nlohmann::json mesh_palette(const Scene& scene);

// The file of `pass` for a frame whose colour file is `frame_file` ("frame_0007.png" ->
// "frame_0007.depth.exr"; joint and mesh are 16-bit PNG, the others float EXR).
std::string pass_file_name(const std::string& frame_file, const std::string& pass);

}  // namespace skinbake
