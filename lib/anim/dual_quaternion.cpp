#include "anim/dual_quaternion.h"

#include "anim/polar_decomposition.h"

namespace skinbake {

DualQuaternion dual_quaternion(const glm::dquat& r, const glm::dvec3& t) {
  DualQuaternion dq;
  dq.real = r;
  dq.dual = 0.5 * (glm::dquat(0.0, t.x, t.y, t.z) * r);
  return dq;
}

void rigid_parts(const DualQuaternion& dq, glm::dmat3& rotation, glm::dvec3& translation) {
  const double length = glm::length(dq.real);
  const glm::dquat real = dq.real / length, dual = dq.dual / length;
  rotation = glm::mat3_cast(real);
  const glm::dquat t = 2.0 * (dual * glm::conjugate(real));
  translation = glm::dvec3(t.x, t.y, t.z);
}

DqJoint dq_joint(const glm::dmat4& skin) {
  const PolarDecomposition polar = polar_decompose(glm::dmat3(skin));
  DqJoint joint;
  joint.rigid =
      dual_quaternion(glm::normalize(glm::quat_cast(polar.rotation)), glm::dvec3(skin[3]));
  joint.stretch = polar.stretch;
  return joint;
}

}  // namespace skinbake
