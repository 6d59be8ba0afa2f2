// The benchmarks' generated mesh: about one million vertices on a chain of 100 joints.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "scene/scene.h"

namespace skinbake {

// A side x side vertex sheet (1000: a million vertices) standing along +Y, skinned to a chain of
// 100 joints that sway. `morphed`: the sheet also has one morph target (a bulge along +Z, its
// normals tilted) whose weight goes from 0 to 1 over the clip, so that no two frames share their
// morphed vertices and the fast skinner skins every frame alone.
inline Scene generated_scene(int influences, int side = 1000, bool morphed = false) {
  constexpr int kJoints = 100;
  Scene scene;
  scene.source = "generated";
  Skin skin;
  for (int j = 0; j < kJoints; ++j) {
    Node node;
    node.name = "j" + std::to_string(j);
    node.parent = j - 1;
    node.rest.translation = glm::vec3(0, j ? 0.1f : 0.0f, 0);
    if (j > 0) scene.nodes[j - 1].children.push_back(j);
    scene.nodes.push_back(node);
    skin.joints.push_back(j);
    glm::mat4 inverse_bind(1.0f);
    inverse_bind[3] = glm::vec4(0, -0.1f * j, 0, 1);
    skin.inverse_bind.push_back(inverse_bind);
  }
  scene.skins.push_back(skin);
  Mesh mesh;
  mesh.name = "sheet";
  mesh.skin = 0;
  MorphTarget bulge;
  bulge.name = "bulge";
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      const float y = 10.0f * r / side;
      mesh.positions.emplace_back(c / 100.0f, y, 0.0f);
      mesh.normals.emplace_back(0, 0, 1);
      std::array<std::uint16_t, kMaxInfluences> joints{};
      std::array<float, kMaxInfluences> weights{};
      const int base = std::min(static_cast<int>(y / 0.1f), kJoints - influences);
      for (int i = 0; i < influences; ++i)
        joints[i] = static_cast<std::uint16_t>(base + i), weights[i] = 1.0f / influences;
      mesh.joints.push_back(joints);
      mesh.weights.push_back(weights);
      if (!morphed) continue;
      const float bump = std::sin(3.14159f * c / side) * std::sin(3.14159f * r / side);
      bulge.position_deltas.emplace_back(0, 0, 0.5f * bump);
      bulge.normal_deltas.emplace_back(0.1f * bump, 0, 0);
    }
  if (morphed) {
    mesh.targets.push_back(std::move(bulge));
    Node node;  // instances the sheet, and carries its morph weight
    node.name = "sheet";
    node.weights = {0.0f};
    mesh.node = static_cast<int>(scene.nodes.size());
    scene.nodes.push_back(node);
  }
  scene.meshes.push_back(std::move(mesh));
  Clip clip;
  clip.name = "sway";
  clip.duration = 1.0f;
  for (int j = 0; j < kJoints; ++j) {
    Channel channel;
    channel.node = j;
    channel.path = ChannelPath::kRotation;
    channel.times = {0.0f, 1.0f};
    const glm::quat q = glm::angleAxis(0.01f, glm::vec3(0, 0, 1));
    channel.values = {glm::vec4(0, 0, 0, 1), glm::vec4(q.x, q.y, q.z, q.w)};
    clip.channels.push_back(channel);
  }
  if (morphed) {
    Channel channel;
    channel.node = kJoints;
    channel.path = ChannelPath::kWeights;
    channel.times = {0.0f, 1.0f};
    channel.targets = 1;
    channel.weights = {0.0f, 1.0f};
    clip.channels.push_back(channel);
  }
  scene.clips.push_back(clip);
  return scene;
}

}  // namespace skinbake
