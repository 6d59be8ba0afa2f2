#include "report/scene_info.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "anim/frame_range.h"
#include "skin/skin_weights.h"

namespace skinbake {
namespace {

const char* interpolation_name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kStep:
      return "STEP";
    case Interpolation::kLinear:
      return "LINEAR";
    case Interpolation::kCubicSpline:
      return "CUBICSPLINE";
  }
  return "?";
}

std::string format_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".glb") return "glTF binary";
  if (ext == ".gltf") return "glTF";
  if (ext == ".dae") return "COLLADA";
  if (ext == ".zae") return "COLLADA (zipped)";
  if (ext == ".fbx") return "FBX";
  return ext.empty() ? "unknown" : ext.substr(1);
}

// How many clips key a target's weight (a weights channel on the mesh's node), and whether any
// of them changes it (animated) rather than holding one value.
struct TargetKeys {
  int clips = 0;
  bool animated = false;
};
TargetKeys target_keys(const Scene& scene, const Mesh& mesh, size_t target) {
  TargetKeys keys;
  for (const Clip& clip : scene.clips)
    for (const Channel& channel : clip.channels) {
      if (channel.path != ChannelPath::kWeights || channel.node != mesh.node ||
          target >= static_cast<size_t>(channel.targets))
        continue;
      ++keys.clips;
      const size_t stride = channel.weights.size() / channel.times.size();
      const size_t offset =
          channel.interpolation == Interpolation::kCubicSpline ? channel.targets : 0;
      for (size_t k = 1; k < channel.times.size(); ++k)
        if (channel.weights[k * stride + offset + target] != channel.weights[offset + target])
          keys.animated = true;
    }
  return keys;
}

nlohmann::json targets_info(const Scene& scene, const Mesh& mesh) {
  nlohmann::json targets = nlohmann::json::array();
  for (size_t t = 0; t < mesh.targets.size(); ++t) {
    const std::vector<float>& rest = scene.nodes[mesh.node].weights;
    const TargetKeys keys = target_keys(scene, mesh, t);
    targets.push_back({{"index", t},
                       {"name", mesh.targets[t].name},
                       {"rest_weight", t < rest.size() ? rest[t] : 0.0f},
                       {"keyed_in_clips", keys.clips},
                       {"animated", keys.animated},
                       {"has_normals", !mesh.targets[t].normal_deltas.empty()}});
  }
  return targets;
}

nlohmann::json mesh_info(const Scene& scene, const Mesh& mesh, size_t index, size_t first_vertex,
                         std::vector<std::set<int>>& used_joints,
                         std::vector<std::string>& warnings) {
  nlohmann::json m;
  m["index"] = index;
  m["name"] = mesh.name;
  m["skinned"] = mesh.skinned();
  m["skin"] = mesh.skinned() ? nlohmann::json(mesh.skin) : nlohmann::json(nullptr);
  m["node"] = mesh.node >= 0 ? scene.nodes[mesh.node].name : "";
  m["first_vertex"] = first_vertex;
  m["vertices"] = mesh.positions.size();
  m["triangles"] = mesh.indices.size() / 3;
  m["has_normals"] = !mesh.normals.empty();
  m["has_uv"] = !mesh.uv0.empty();
  m["has_colors"] = !mesh.colors.empty();
  m["morph_targets"] = targets_info(scene, mesh);
  m["material"] = {{"name", mesh.material.name},
                   {"base_color_factor",
                    {mesh.material.base_color_factor.r, mesh.material.base_color_factor.g,
                     mesh.material.base_color_factor.b, mesh.material.base_color_factor.a}},
                   {"base_color_texture", mesh.material.base_color_texture}};
  int max_influences = 0;
  double total_influences = 0;
  if (mesh.skinned()) {
    for (size_t v = 0; v < mesh.weights.size(); ++v) {
      int count = 0;
      for (int i = 0; i < kMaxInfluences; ++i)
        if (mesh.weights[v][i] > 0.0f) {
          ++count;
          used_joints[mesh.skin].insert(mesh.joints[v][i]);
        }
      max_influences = std::max(max_influences, count);
      total_influences += count;
    }
    const NormalizedWeights weights = normalize_weights(mesh);
    m["weights_not_normalized"] = weights.not_normalized;
    m["unweighted_vertices"] = weights.unweighted;
    if (weights.not_normalized)
      warnings.push_back(fmt::format(
          "mesh '{}': {} vertices have weights that do not sum to 1 (smallest sum {:.3g}); "
          "they are renormalized",
          mesh.name, weights.not_normalized, weights.min_sum));
    if (weights.unweighted)
      warnings.push_back(
          fmt::format("mesh '{}': {} vertices have no weight; they keep their rest position",
                      mesh.name, weights.unweighted));
    if (max_influences > 4)
      warnings.push_back(fmt::format("mesh '{}': up to {} influences per vertex (more than 4)",
                                     mesh.name, max_influences));
  }
  m["max_influences"] = max_influences;
  m["mean_influences"] =
      mesh.positions.empty() || !mesh.skinned() ? 0.0 : total_influences / mesh.positions.size();
  return m;
}

nlohmann::json skin_info(const Scene& scene, const Skin& skin, size_t index,
                         const std::set<int>& used, std::vector<std::string>& warnings) {
  nlohmann::json s;
  s["index"] = index;
  s["name"] = skin.name;
  s["skeleton_root"] = skin.skeleton_root >= 0 ? scene.nodes[skin.skeleton_root].name : "";
  nlohmann::json joints = nlohmann::json::array();
  std::vector<std::string> unused;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const int node = skin.joints[j];
    // Parent in joint terms: the nearest ancestor that is a joint of this skin.
    int parent_joint = -1;
    for (int a = scene.nodes[node].parent; a >= 0 && parent_joint < 0; a = scene.nodes[a].parent) {
      auto it = std::find(skin.joints.begin(), skin.joints.end(), a);
      if (it != skin.joints.end()) parent_joint = static_cast<int>(it - skin.joints.begin());
    }
    const bool skins_vertices = used.count(static_cast<int>(j)) > 0;
    if (!skins_vertices) unused.push_back(scene.nodes[node].name);
    joints.push_back({{"index", j},
                      {"name", scene.nodes[node].name},
                      {"parent", parent_joint},
                      {"node", node},
                      {"used", skins_vertices}});
  }
  s["joints"] = joints;
  s["joint_count"] = skin.joints.size();
  if (!unused.empty()) {
    std::string names;
    for (size_t i = 0; i < unused.size() && i < 8; ++i)
      names += fmt::format("{}{}", i ? ", " : "", unused[i]);
    if (unused.size() > 8) names += fmt::format(", ... ({} more)", unused.size() - 8);
    warnings.push_back(
        fmt::format("skin '{}': {} joints skin no vertex: {}", skin.name, unused.size(), names));
  }
  return s;
}

nlohmann::json clip_info(const Clip& clip, size_t index, double fps) {
  std::set<std::string> interpolations;
  size_t keys = 0;
  for (const Channel& channel : clip.channels) {
    interpolations.insert(interpolation_name(channel.interpolation));
    keys += channel.times.size();
  }
  const FrameRange range = frame_range(clip.duration, fps, "");
  return {{"index", index},
          {"name", clip.name},
          {"duration", clip.duration},
          {"channels", clip.channels.size()},
          {"keys", keys},
          {"interpolations", interpolations},
          {"frames", {{"fps", fps}, {"first", range.first}, {"last", range.last}}}};
}

}  // namespace

nlohmann::json scene_info(const Scene& scene, const Diagnostics& diagnostics,
                          const FrameSelection& selection) {
  const double fps = selection.range.fps;
  nlohmann::json info;
  std::vector<std::string> warnings = diagnostics.warnings;
  info["schema"] = "skinbake-info/1";
  info["asset"] = scene.source;
  info["format"] = format_name(scene.source);
  info["nodes"] = scene.nodes.size();

  std::vector<std::set<int>> used_joints(scene.skins.size());
  nlohmann::json meshes = nlohmann::json::array();
  size_t first_vertex = 0, triangles = 0;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    meshes.push_back(mesh_info(scene, scene.meshes[i], i, first_vertex, used_joints, warnings));
    first_vertex += scene.meshes[i].positions.size();
    triangles += scene.meshes[i].indices.size() / 3;
  }
  info["meshes"] = meshes;
  info["vertices"] = first_vertex;
  info["triangles"] = triangles;

  nlohmann::json skins = nlohmann::json::array();
  for (size_t i = 0; i < scene.skins.size(); ++i)
    skins.push_back(skin_info(scene, scene.skins[i], i, used_joints[i], warnings));
  info["skins"] = skins;

  nlohmann::json clips = nlohmann::json::array();
  for (size_t i = 0; i < scene.clips.size(); ++i)
    clips.push_back(clip_info(scene.clips[i], i, fps));
  info["clips"] = clips;

  const FrameRange& range = selection.range;
  info["selection"] = {
      {"clip", selection.clip ? nlohmann::json(*selection.clip) : nlohmann::json(nullptr)},
      {"clip_name", selection.clip ? scene.clips[*selection.clip].name : ""},
      {"fps", fps},
      {"first", range.first},
      {"last", range.last},
      {"count", range.count()},
      {"first_time", range.time(range.first)},
      {"last_time", range.time(range.last)}};

  const ImportReport& report = scene.report;
  info["max_influences_in_file"] = report.max_influences_in_file;
  info["dropped_influences"] = report.dropped_influences;
  if (report.dropped_influences)
    warnings.push_back(fmt::format(
        "{} vertices had more than {} influences: kept the {} largest, dropped {} "
        "(renormalized)",
        report.vertices_over_limit, kMaxInfluences, kMaxInfluences, report.dropped_influences));
  info["matrix_tracks"] = {{"count", report.matrix_tracks},
                           {"assimp_wrong", report.matrix_tracks_assimp_wrong},
                           {"assimp_max_error", report.matrix_tracks_assimp_error},
                           {"elementwise_joints", report.elementwise_matrix_joints.size()},
                           {"elementwise_joint_names", report.elementwise_matrix_joints}};
  if (report.matrix_tracks_assimp_wrong)
    warnings.push_back(fmt::format(
        "{} of {} matrix-animated joints: Assimp's decomposed keys differ from the file's "
        "matrices (up to {:.3g} relative); the file's matrices are used",
        report.matrix_tracks_assimp_wrong, report.matrix_tracks,
        report.matrix_tracks_assimp_error));
  info["warnings"] = warnings;
  info["errors"] = report.errors;
  return info;
}

std::string format_scene_info(const nlohmann::json& info) {
  std::string out;
  auto line = [&](const std::string& text) { out += text + "\n"; };
  line(fmt::format("{} ({})", info["asset"].get<std::string>(), info["format"].get<std::string>()));
  line(fmt::format("  {} nodes, {} meshes, {} vertices, {} triangles, {} skins, {} clips",
                   info["nodes"].get<size_t>(), info["meshes"].size(),
                   info["vertices"].get<size_t>(), info["triangles"].get<size_t>(),
                   info["skins"].size(), info["clips"].size()));
  line("");
  line("Meshes (cache vertex order):");
  for (const auto& m : info["meshes"]) {
    std::string skinning =
        m["skinned"].get<bool>()
            ? fmt::format("skin {}, influences max {} mean {:.2f}", m["skin"].get<int>(),
                          m["max_influences"].get<int>(), m["mean_influences"].get<double>())
            : "rigid";
    line(fmt::format("  [{}] {}: vertices {}..{} ({}), {} triangles, {}", m["index"].get<size_t>(),
                     m["name"].get<std::string>(), m["first_vertex"].get<size_t>(),
                     m["first_vertex"].get<size_t>() + m["vertices"].get<size_t>() -
                         (m["vertices"].get<size_t>() ? 1 : 0),
                     m["vertices"].get<size_t>(), m["triangles"].get<size_t>(), skinning));
    const auto& targets = m["morph_targets"];
    if (!targets.empty()) {
      std::string names;
      size_t animated = 0;
      for (const auto& t : targets) {
        if (names.size() < 200)
          names += fmt::format("{}{}{}", names.empty() ? "" : ", ", t["name"].get<std::string>(),
                               t["animated"].get<bool>()            ? " (animated)"
                               : t["keyed_in_clips"].get<int>() > 0 ? " (keyed, constant)"
                                                                    : "");
        animated += t["animated"].get<bool>();
      }
      if (names.size() >= 200) names += ", ...";
      line(fmt::format("      {} morph targets, {} animated: {}", targets.size(), animated, names));
    }
  }
  for (const auto& s : info["skins"]) {
    line("");
    line(fmt::format("Skin {} '{}': {} joints, skeleton root '{}'", s["index"].get<size_t>(),
                     s["name"].get<std::string>(), s["joint_count"].get<size_t>(),
                     s["skeleton_root"].get<std::string>()));
    // Joint tree: depth from the parent chain, in joint order (parents need not come first).
    const auto& joints = s["joints"];
    std::function<void(int, int)> print = [&](int parent, int depth) {
      for (const auto& j : joints) {
        if (j["parent"].get<int>() != parent) continue;
        line(fmt::format("  {:>{}}[{}] {}{}", "", depth * 2, j["index"].get<size_t>(),
                         j["name"].get<std::string>(),
                         j["used"].get<bool>() ? "" : "  (skins no vertex)"));
        print(j["index"].get<int>(), depth + 1);
      }
    };
    print(-1, 0);
  }
  line("");
  line(info["clips"].empty() ? "Clips: none (commands use the rest pose)" : "Clips:");
  for (const auto& c : info["clips"]) {
    std::string interpolations;
    for (const auto& i : c["interpolations"])
      interpolations +=
          fmt::format("{}{}", interpolations.empty() ? "" : "/", i.get<std::string>());
    const std::string name = c["name"].get<std::string>();
    line(fmt::format("  [{}] {}: {:.4g} s, {} channels, {} keys, {}; frames {}-{} at {:g} fps",
                     c["index"].get<size_t>(),
                     name.empty() ? std::string("(unnamed)") : fmt::format("'{}'", name),
                     c["duration"].get<double>(), c["channels"].get<size_t>(),
                     c["keys"].get<size_t>(), interpolations, c["frames"]["first"].get<int>(),
                     c["frames"]["last"].get<int>(), c["frames"]["fps"].get<double>()));
  }
  const auto& sel = info["selection"];
  line("");
  const std::string clip = sel["clip"].is_null()
                               ? "the rest pose"
                               : fmt::format("clip {} '{}'", sel["clip"].get<int>(),
                                             sel["clip_name"].get<std::string>());
  line(fmt::format(
      "Frames to step: {}, frames {}-{} ({} frames at {:g} fps, t = {:.4g} .. {:.4g} s)", clip,
      sel["first"].get<int>(), sel["last"].get<int>(), sel["count"].get<int>(),
      sel["fps"].get<double>(), sel["first_time"].get<double>(), sel["last_time"].get<double>()));
  if (!info["warnings"].empty()) {
    line("");
    line("Warnings:");
    for (const auto& w : info["warnings"]) line(fmt::format("  - {}", w.get<std::string>()));
  }
  if (!info["errors"].empty()) {
    line("");
    line("Errors:");
    for (const auto& e : info["errors"]) line(fmt::format("  - {}", e.get<std::string>()));
  }
  return out;
}

}  // namespace skinbake
