#include "render/passes.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"
#include "render/weight_colors.h"
#include "skin/skin_weights.h"

namespace skinbake {

namespace {
const char* const kPassNames[] = {"depth", "normal", "joint", "mesh", "uv"};

bool* pass_flag(PassSet& passes, const std::string& name) {
  bool* flags[] = {&passes.depth, &passes.normal, &passes.joint, &passes.mesh, &passes.uv};
  for (int i = 0; i < 5; ++i)
    if (name == kPassNames[i]) return flags[i];
  return nullptr;
}

nlohmann::json srgb8(glm::vec3 srgb) {
  return {std::lround(srgb.r * 255), std::lround(srgb.g * 255), std::lround(srgb.b * 255)};
}
}  // namespace

PassSet parse_passes(const std::string& names) {
  PassSet passes;
  std::stringstream list(names);
  for (std::string name; std::getline(list, name, ',');) {
    bool* flag = pass_flag(passes, name);
    if (!flag)
      throw InputError(fmt::format(
          "--passes: '{}' is not a pass (depth, normal, joint, mesh, uv, comma-separated)", name));
    *flag = true;
  }
  return passes;
}

std::vector<std::string> pass_names(const PassSet& passes) {
  std::vector<std::string> names;
  PassSet copy = passes;
  for (const char* name : kPassNames)
    if (*pass_flag(copy, name)) names.push_back(name);
  return names;
}

std::vector<int> pass_joint_nodes(const Scene& scene) {
  std::vector<int> nodes;
  for (const Skin& skin : scene.skins)
    for (int node : skin.joints)
      if (std::find(nodes.begin(), nodes.end(), node) == nodes.end()) nodes.push_back(node);
  return nodes;
}

std::vector<std::vector<VertexJoints>> pass_vertex_joints(const Scene& scene) {
  const std::vector<int> nodes = pass_joint_nodes(scene);
  std::map<int, std::uint32_t> id_of_node;
  for (size_t i = 0; i < nodes.size(); ++i)
    id_of_node[nodes[i]] = static_cast<std::uint32_t>(i + 1);
  std::vector<std::vector<VertexJoints>> all;
  for (const Mesh& mesh : scene.meshes) {
    std::vector<VertexJoints>& out = all.emplace_back(mesh.positions.size());
    if (!mesh.skinned()) {
      const auto it = id_of_node.find(mesh.node);
      for (VertexJoints& v : out) {
        v.ids[0] = it != id_of_node.end() ? it->second : kNoJoint;
        v.weights[0] = 1.0f;
      }
      continue;
    }
    const Skin& skin = scene.skins[mesh.skin];
    const NormalizedWeights normalized = normalize_weights(mesh);
    for (size_t v = 0; v < out.size(); ++v) {
      // The same joint can sit in several slots: sum them before ranking.
      std::map<std::uint32_t, float> by_id;
      for (int k = 0; k < kMaxInfluences; ++k) {
        const float w = normalized.weights[v][k];
        const int joint = mesh.joints[v][k];
        if (w > 0.0f && joint < static_cast<int>(skin.joints.size()))
          by_id[id_of_node.at(skin.joints[joint])] += w;
      }
      std::vector<std::pair<std::uint32_t, float>> ranked(by_id.begin(), by_id.end());
      std::stable_sort(ranked.begin(), ranked.end(),
                       [](const auto& a, const auto& b) { return a.second > b.second; });
      for (size_t k = 0; k < std::min<size_t>(4, ranked.size()); ++k) {
        out[v].ids[k] = ranked[k].first;
        out[v].weights[static_cast<int>(k)] = ranked[k].second;
      }
    }
  }
  return all;
}

nlohmann::json joint_palette(const Scene& scene) {
  const std::vector<int> nodes = pass_joint_nodes(scene);
  nlohmann::json ids = nlohmann::json::array();
  ids.push_back({{"id", 0}, {"name", nullptr}, {"node", nullptr}, {"color", {0, 0, 0}}});
  for (size_t i = 0; i < nodes.size(); ++i)
    ids.push_back({{"id", i + 1},
                   {"name", scene.nodes[nodes[i]].name},
                   {"node", nodes[i]},
                   {"color", srgb8(categorical_srgb(static_cast<int>(i)))}});
  ids.push_back(
      {{"id", kNoJoint}, {"name", nullptr}, {"node", nullptr}, {"color", {128, 128, 128}}});
  return {{"pass", "joint"}, {"background", 0}, {"no_joint", kNoJoint}, {"ids", ids}};
}

nlohmann::json mesh_palette(const Scene& scene) {
  nlohmann::json ids = nlohmann::json::array();
  ids.push_back(
      {{"id", 0}, {"name", nullptr}, {"mesh", nullptr}, {"node", nullptr}, {"color", {0, 0, 0}}});
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const int node = scene.meshes[m].node;
    ids.push_back({{"id", m + 1},
                   {"name", scene.meshes[m].name},
                   {"mesh", m},
                   {"node", node >= 0 ? nlohmann::json(scene.nodes[node].name) : nlohmann::json()},
                   {"color", srgb8(categorical_srgb(static_cast<int>(m)))}});
  }
  return {{"pass", "mesh"}, {"background", 0}, {"ids", ids}};
}

std::string pass_file_name(const std::string& frame_file, const std::string& pass) {
  const std::string stem = std::filesystem::path(frame_file).stem().string();
  return stem + "." + pass + (pass == "joint" || pass == "mesh" ? ".png" : ".exr");
}

}  // namespace skinbake
