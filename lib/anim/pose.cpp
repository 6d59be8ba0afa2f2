#include "anim/pose.h"

namespace skinbake {

glm::dmat4 local_matrix(const NodePose& pose) {
  if (pose.use_matrix) return pose.matrix;
  return trs_matrix(pose.translation, pose.rotation, pose.scale);
}

std::vector<glm::dmat4> global_matrices(const Scene& scene, const Pose& pose) {
  std::vector<glm::dmat4> globals(scene.nodes.size());
  for (size_t i = 0; i < scene.nodes.size(); ++i) {
    const int parent = scene.nodes[i].parent;  // parents come first (scene.h invariant)
    const glm::dmat4 local = local_matrix(pose[i]);
    globals[i] = parent >= 0 ? globals[parent] * local : local;
  }
  return globals;
}

std::vector<glm::dmat4> skin_matrices(const Skin& skin, const std::vector<glm::dmat4>& globals) {
  std::vector<glm::dmat4> out(skin.joints.size());
  const glm::dmat4 bind_shape(skin.bind_shape);
  for (size_t j = 0; j < skin.joints.size(); ++j)
    out[j] = globals[skin.joints[j]] * glm::dmat4(skin.inverse_bind[j]) * bind_shape;
  return out;
}

}  // namespace skinbake
