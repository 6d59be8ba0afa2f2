#include "skin/morph.h"

namespace skinbake {

std::vector<double> mesh_morph_weights(const Mesh& mesh, const Pose& pose) {
  std::vector<double> weights(mesh.targets.size(), 0.0);
  if (mesh.node < 0 || mesh.node >= static_cast<int>(pose.size())) return weights;
  const std::vector<double>& node_weights = pose[mesh.node].weights;
  for (size_t t = 0; t < weights.size() && t < node_weights.size(); ++t)
    weights[t] = node_weights[t];
  return weights;
}

MorphedVertices morph_vertices(const Mesh& mesh, const std::vector<double>& weights) {
  MorphedVertices out;
  out.positions.assign(mesh.positions.begin(), mesh.positions.end());
  out.normals.assign(mesh.normals.begin(), mesh.normals.end());
  for (size_t t = 0; t < mesh.targets.size() && t < weights.size(); ++t) {
    const double w = weights[t];
    if (w == 0.0) continue;  // most targets are idle in most frames
    const MorphTarget& target = mesh.targets[t];
    for (size_t v = 0; v < target.position_deltas.size(); ++v)
      out.positions[v] += w * glm::dvec3(target.position_deltas[v]);
    if (!out.normals.empty())
      for (size_t v = 0; v < target.normal_deltas.size(); ++v)
        out.normals[v] += w * glm::dvec3(target.normal_deltas[v]);
  }
  return out;
}

}  // namespace skinbake
