#include "scene/scene.h"

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

glm::dmat4 rest_matrix(const LocalTransform& transform) {
  if (transform.matrix) return *transform.matrix;
  return trs_matrix(transform.translation, transform.rotation, transform.scale);
}

namespace {

[[noreturn]] void fail(const Scene& scene, const std::string& what) {
  throw InputError(fmt::format("{}: {}", scene.source, what));
}

size_t values_per_key(const Channel& channel) {
  if (channel.path == ChannelPath::kMatrix) return 4;
  if (channel.path == ChannelPath::kWeights) return 0;  // held in Channel::weights
  return channel.interpolation == Interpolation::kCubicSpline ? 3 : 1;
}

size_t weights_per_key(const Channel& channel) {
  if (channel.path != ChannelPath::kWeights) return 0;
  return static_cast<size_t>(channel.targets) *
         (channel.interpolation == Interpolation::kCubicSpline ? 3 : 1);
}

}  // namespace

std::vector<int> all_meshes(const Scene& scene) {
  std::vector<int> meshes(scene.meshes.size());
  for (size_t m = 0; m < meshes.size(); ++m) meshes[m] = static_cast<int>(m);
  return meshes;
}

void validate_scene(const Scene& scene) {
  const int node_count = static_cast<int>(scene.nodes.size());
  for (int i = 0; i < node_count; ++i) {
    const Node& node = scene.nodes[i];
    if (node.parent >= i)
      fail(scene, fmt::format("node {} has parent {} stored after it", i, node.parent));
    for (int child : node.children)
      if (child <= i || child >= node_count || scene.nodes[child].parent != i)
        fail(scene, fmt::format("node {} lists an inconsistent child {}", i, child));
  }
  for (size_t s = 0; s < scene.skins.size(); ++s) {
    const Skin& skin = scene.skins[s];
    if (skin.inverse_bind.size() != skin.joints.size())
      fail(scene, fmt::format("skin {} has {} joints but {} inverse bind matrices", s,
                              skin.joints.size(), skin.inverse_bind.size()));
    for (int joint : skin.joints)
      if (joint < 0 || joint >= node_count)
        fail(scene, fmt::format("skin {} joint {} is not a node", s, joint));
  }
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    const size_t n = mesh.positions.size();
    auto check_size = [&](size_t size, const char* what) {
      if (size != 0 && size != n)
        fail(scene, fmt::format("mesh '{}' has {} {} for {} positions", mesh.name, size, what, n));
    };
    check_size(mesh.normals.size(), "normals");
    check_size(mesh.uv0.size(), "uvs");
    check_size(mesh.colors.size(), "colours");
    if (mesh.indices.size() % 3 != 0)
      fail(scene, fmt::format("mesh '{}' index count is not a multiple of 3", mesh.name));
    for (std::uint32_t index : mesh.indices)
      if (index >= n)
        fail(scene,
             fmt::format("mesh '{}' index {} is out of range ({} vertices)", mesh.name, index, n));
    if (mesh.node < -1 || mesh.node >= node_count)
      fail(scene, fmt::format("mesh '{}' node is out of range", mesh.name));
    for (size_t t = 0; t < mesh.targets.size(); ++t) {
      check_size(mesh.targets[t].position_deltas.size(), "position deltas in a morph target");
      check_size(mesh.targets[t].normal_deltas.size(), "normal deltas in a morph target");
    }
    if (mesh.skinned()) {
      if (mesh.skin >= static_cast<int>(scene.skins.size()))
        fail(scene, fmt::format("mesh '{}' refers to a missing skin {}", mesh.name, mesh.skin));
      if (mesh.joints.size() != n || mesh.weights.size() != n)
        fail(scene, fmt::format("mesh '{}' has influences for {} of {} vertices", mesh.name,
                                mesh.joints.size(), n));
    }
  }
  for (const Clip& clip : scene.clips) {
    for (const Channel& channel : clip.channels) {
      if (channel.node < 0 || channel.node >= node_count)
        fail(scene, fmt::format("clip '{}' animates a missing node {}", clip.name, channel.node));
      if (channel.path == ChannelPath::kMatrix &&
          channel.interpolation == Interpolation::kCubicSpline)
        fail(scene, fmt::format("clip '{}' has a cubic matrix channel", clip.name));
      if (channel.times.empty())
        fail(scene, fmt::format("clip '{}' has a channel without keys", clip.name));
      if (channel.values.size() != channel.times.size() * values_per_key(channel))
        fail(scene, fmt::format("clip '{}' channel on node {} has {} values for {} keys", clip.name,
                                channel.node, channel.values.size(), channel.times.size()));
      if (channel.weights.size() != channel.times.size() * weights_per_key(channel))
        fail(scene,
             fmt::format("clip '{}' weights channel on node {} has {} weights for {} keys",
                         clip.name, channel.node, channel.weights.size(), channel.times.size()));
      for (size_t k = 1; k < channel.times.size(); ++k)
        if (!(channel.times[k] > channel.times[k - 1]))
          fail(scene, fmt::format("clip '{}' channel on node {} has key times that do not increase",
                                  clip.name, channel.node));
    }
  }
}

}  // namespace skinbake
