#include "skin/cpu_skinner.h"

#include "anim/pose.h"

namespace skinbake {
namespace {

glm::dmat3 normal_matrix(const glm::dmat4& m) {
  return glm::transpose(glm::inverse(glm::dmat3(m)));
}

glm::vec3 unit_or_zero(const glm::dvec3& n) {
  const double length = glm::length(n);
  return length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f);
}

SkinnedVertices transform_rigid(const Mesh& mesh, const glm::dmat4& world) {
  SkinnedVertices out;
  const glm::dmat3 nm = normal_matrix(world);
  for (const glm::vec3& p : mesh.positions) out.positions.emplace_back(world * glm::dvec4(p, 1.0));
  for (const glm::vec3& n : mesh.normals) out.normals.push_back(unit_or_zero(nm * glm::dvec3(n)));
  return out;
}

}  // namespace

SkinnedVertices cpu_skin(const Mesh& mesh, const NormalizedWeights& weights,
                         const std::vector<glm::dmat4>& skin) {
  std::vector<glm::dmat3> normal_matrices;
  normal_matrices.reserve(skin.size());
  for (const glm::dmat4& m : skin) normal_matrices.push_back(normal_matrix(m));

  SkinnedVertices out;
  out.positions.resize(mesh.positions.size());
  out.normals.resize(mesh.normals.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::dvec4 p(mesh.positions[v], 1.0);
    const glm::dvec3 n = mesh.normals.empty() ? glm::dvec3(0.0) : glm::dvec3(mesh.normals[v]);
    glm::dvec4 p_sum(0.0);
    glm::dvec3 n_sum(0.0);
    bool weighted = false;
    for (int i = 0; i < kMaxInfluences; ++i) {
      const double w = weights.weights[v][i];
      if (w == 0.0) continue;
      const int joint = mesh.joints[v][i];
      p_sum += w * (skin[joint] * p);
      n_sum += w * (normal_matrices[joint] * n);
      weighted = true;
    }
    if (!weighted) {  // no influence: stays where the asset put it
      p_sum = p;
      n_sum = n;
    }
    out.positions[v] = glm::vec3(p_sum);
    if (!mesh.normals.empty()) out.normals[v] = unit_or_zero(n_sum);
  }
  return out;
}

std::vector<SkinnedVertices> cpu_pose_meshes(const Scene& scene, const Pose& pose) {
  const std::vector<glm::dmat4> globals = global_matrices(scene, pose);
  std::vector<std::vector<glm::dmat4>> skins;
  for (const Skin& skin : scene.skins) skins.push_back(skin_matrices(skin, globals));
  std::vector<SkinnedVertices> out;
  out.reserve(scene.meshes.size());
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.skinned()) {
      out.push_back(cpu_skin(mesh, normalize_weights(mesh), skins[mesh.skin]));
    } else {
      out.push_back(transform_rigid(mesh, mesh.node >= 0 ? globals[mesh.node] : glm::dmat4(1.0)));
    }
  }
  return out;
}

}  // namespace skinbake
