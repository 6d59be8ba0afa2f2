// The benchmarks' generated mesh: about one million vertices on a chain of 100 joints.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "scene/scene.h"

namespace skinbake {

// A side x side vertex sheet (1000: a million vertices) standing along +Y, skinned to a chain of
// 100 joints that sway. `targets`: the sheet also has that many morph targets (bulges along +Z of
// different shapes, their normals tilted), every weight going from 0 to a different end over the
// clip, so that no two frames share their morph weights.
inline Scene generated_scene(int influences, int side = 1000, int targets = 0) {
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
  std::vector<MorphTarget> bulges(static_cast<std::size_t>(targets));
  for (int t = 0; t < targets; ++t) bulges[t].name = "bulge" + std::to_string(t);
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
      for (int t = 0; t < targets; ++t) {
        const float bump = std::sin(3.14159f * (t + 1) * c / side) * std::sin(3.14159f * r / side);
        bulges[t].position_deltas.emplace_back(0, 0, 0.5f * bump);
        bulges[t].normal_deltas.emplace_back(0.1f * bump, 0, 0);
      }
    }
  if (targets > 0) {
    mesh.targets = std::move(bulges);
    Node node;  // instances the sheet, and carries its morph weights
    node.name = "sheet";
    node.weights.assign(static_cast<std::size_t>(targets), 0.0f);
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
  if (targets > 0) {
    Channel channel;
    channel.node = kJoints;
    channel.path = ChannelPath::kWeights;
    channel.times = {0.0f, 1.0f};
    channel.targets = targets;
    channel.weights.assign(static_cast<std::size_t>(targets), 0.0f);  // the first key's
    for (int t = 0; t < targets; ++t) channel.weights.push_back(1.0f / (t + 1));
    clip.channels.push_back(channel);
  }
  scene.clips.push_back(clip);
  return scene;
}

}  // namespace skinbake
