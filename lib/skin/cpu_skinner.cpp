#include "skin/cpu_skinner.h"

#include "anim/dual_quaternion.h"
#include "anim/pose.h"
#include "skin/morph.h"

namespace skinbake {
namespace {

glm::dmat3 normal_matrix(const glm::dmat3& m) {
  return glm::transpose(glm::inverse(m));
}

glm::vec3 unit_or_zero(const glm::dvec3& n) {
  const double length = glm::length(n);
  return length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f);
}

SkinnedVertices transform_rigid(const MorphedVertices& mesh, const glm::dmat4& world) {
  SkinnedVertices out;
  const glm::dmat3 nm = normal_matrix(glm::dmat3(world));
  for (const glm::dvec3& p : mesh.positions) out.positions.emplace_back(world * glm::dvec4(p, 1.0));
  for (const glm::dvec3& n : mesh.normals) out.normals.push_back(unit_or_zero(nm * n));
  return out;
}

void skin_linear(const Mesh& mesh, const NormalizedWeights& weights,
                 const std::vector<glm::dmat4>& skin, const MorphedVertices& in,
                 SkinnedVertices& out) {
  std::vector<glm::dmat3> normal_matrices;
  normal_matrices.reserve(skin.size());
  for (const glm::dmat4& m : skin) normal_matrices.push_back(normal_matrix(glm::dmat3(m)));
  for (size_t v = 0; v < in.positions.size(); ++v) {
    const glm::dvec4 p(in.positions[v], 1.0);
    const glm::dvec3 n = in.normals.empty() ? glm::dvec3(0.0) : in.normals[v];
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
    if (!in.normals.empty()) out.normals[v] = unit_or_zero(n_sum);
  }
}

void skin_dual_quaternion(const Mesh& mesh, const NormalizedWeights& weights,
                          const std::vector<glm::dmat4>& skin, const MorphedVertices& in,
                          SkinnedVertices& out) {
  std::vector<DqJoint> joints;
  joints.reserve(skin.size());
  for (const glm::dmat4& m : skin) joints.push_back(dq_joint(m));
  for (size_t v = 0; v < in.positions.size(); ++v) {
    const glm::dvec3 p = in.positions[v];
    const glm::dvec3 n = in.normals.empty() ? glm::dvec3(0.0) : in.normals[v];
    DualQuaternion blend{glm::dquat(0.0, 0.0, 0.0, 0.0), glm::dquat(0.0, 0.0, 0.0, 0.0)};
    glm::dmat3 stretch(0.0);
    const glm::dquat* first = nullptr;  // antipodality is resolved against the first influence
    for (int i = 0; i < kMaxInfluences; ++i) {
      const double w = weights.weights[v][i];
      if (w == 0.0) continue;
      const DqJoint& joint = joints[mesh.joints[v][i]];
      if (!first) first = &joint.rigid.real;
      const double signed_w = glm::dot(joint.rigid.real, *first) < 0.0 ? -w : w;
      blend.real += signed_w * joint.rigid.real;
      blend.dual += signed_w * joint.rigid.dual;
      stretch += w * joint.stretch;
    }
    if (!first) {  // no influence: stays where the asset put it
      out.positions[v] = glm::vec3(p);
      if (!in.normals.empty()) out.normals[v] = unit_or_zero(n);
      continue;
    }
    glm::dmat3 rotation;
    glm::dvec3 translation;
    rigid_parts(blend, rotation, translation);
    out.positions[v] = glm::vec3(rotation * (stretch * p) + translation);
    if (!in.normals.empty()) out.normals[v] = unit_or_zero(rotation * (normal_matrix(stretch) * n));
  }
}

}  // namespace

SkinnedVertices cpu_skin(const Mesh& mesh, const NormalizedWeights& weights,
                         const std::vector<glm::dmat4>& skin,
                         const std::vector<double>& morph_weights, SkinningMethod method) {
  const MorphedVertices morphed = morph_vertices(mesh, morph_weights);
  SkinnedVertices out;
  out.positions.resize(mesh.positions.size());
  out.normals.resize(mesh.normals.size());
  if (method == SkinningMethod::kDualQuaternion)
    skin_dual_quaternion(mesh, weights, skin, morphed, out);
  else
    skin_linear(mesh, weights, skin, morphed, out);
  return out;
}

std::vector<SkinnedVertices> cpu_pose_meshes(const Scene& scene, const Pose& pose,
                                             SkinningMethod method) {
  const std::vector<glm::dmat4> globals = global_matrices(scene, pose);
  std::vector<std::vector<glm::dmat4>> skins;
  for (const Skin& skin : scene.skins) skins.push_back(skin_matrices(skin, globals));
  std::vector<SkinnedVertices> out;
  out.reserve(scene.meshes.size());
  for (const Mesh& mesh : scene.meshes) {
    const std::vector<double> morph_weights = mesh_morph_weights(mesh, pose);
    if (mesh.skinned()) {
      out.push_back(
          cpu_skin(mesh, normalize_weights(mesh), skins[mesh.skin], morph_weights, method));
    } else {
      out.push_back(transform_rigid(morph_vertices(mesh, morph_weights),
                                    mesh.node >= 0 ? globals[mesh.node] : glm::dmat4(1.0)));
    }
  }
  return out;
}

}  // namespace skinbake
