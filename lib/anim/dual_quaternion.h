// Unit dual quaternions for dual-quaternion skinning (Kavan, Collins, Zara, O'Sullivan,
// "Geometric Skinning with Approximate Dual Quaternion Blending", ACM TOG 27(4), 2008).
// A skin matrix M = [A | t] is split by polar decomposition, A = R * S; the rigid part (R, t)
// becomes a unit dual quaternion and the stretch S is blended linearly beside it, so that
// v' = R_blend * (S_blend * v) + t_blend.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace skinbake {

// real + eps * dual; unit when |real| = 1 and real . dual = 0.
struct DualQuaternion {
  glm::dquat real{1.0, 0.0, 0.0, 0.0};
  glm::dquat dual{0.0, 0.0, 0.0, 0.0};
};

// The rigid motion "rotate by r, then translate by t" as a unit dual quaternion.
DualQuaternion dual_quaternion(const glm::dquat& r, const glm::dvec3& t);

// The rotation and translation of a dual quaternion; it is normalized first (the blend of unit
// dual quaternions is not unit), and must have a non-zero real part.
void rigid_parts(const DualQuaternion& dq, glm::dmat3& rotation, glm::dvec3& translation);

// One joint's skin matrix for dual-quaternion skinning: its rigid part and its stretch
// (anim/polar_decomposition.h; a reflection or a singular joint lands in the stretch).
struct DqJoint {
  DualQuaternion rigid;
  glm::dmat3 stretch{1.0};
};
DqJoint dq_joint(const glm::dmat4& skin);

}  // namespace skinbake
