// Polar decomposition and the TRS split (anim/polar_decomposition.h), and the dual quaternions
// built on it (anim/dual_quaternion.h), on matrices with known factors.
#include "anim/polar_decomposition.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/dual_quaternion.h"

namespace skinbake {
namespace {

void expect_mat3(const glm::dmat3& a, const glm::dmat3& b, double tol = 1e-12) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "element " << c << r;
}

const glm::dquat kTurn = glm::normalize(glm::angleAxis(1.1, glm::normalize(glm::dvec3(1, 2, 3))));

TEST(PolarDecomposition, RotationTimesStretchGivesBothBack) {
  const glm::dmat3 r = glm::mat3_cast(kTurn);
  // A symmetric positive-definite stretch that is not diagonal (a scale along skew axes).
  const glm::dmat3 q = glm::mat3_cast(glm::angleAxis(0.4, glm::dvec3(0, 0, 1)));
  const glm::dmat3 s = q *
                       glm::dmat3(glm::dvec3(2, 0, 0), glm::dvec3(0, 0.5, 0), glm::dvec3(0, 0, 3)) *
                       glm::transpose(q);
  const PolarDecomposition p = polar_decompose(r * s);
  EXPECT_FALSE(p.reflected);
  EXPECT_FALSE(p.singular);
  expect_mat3(p.rotation, r);
  expect_mat3(p.stretch, s);
}

TEST(PolarDecomposition, AReflectionIsFoldedIntoTheStretch) {
  const glm::dmat3 r = glm::mat3_cast(kTurn);
  const glm::dmat3 a =
      r * glm::dmat3(glm::dvec3(-2, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  const PolarDecomposition p = polar_decompose(a);
  EXPECT_TRUE(p.reflected);
  EXPECT_NEAR(glm::determinant(p.rotation), 1.0, 1e-12);
  expect_mat3(p.rotation * p.stretch, a);
  EXPECT_LT(glm::determinant(p.stretch), 0.0);
}

TEST(PolarDecomposition, SingularMatricesAreFlagged) {
  const glm::dmat3 a(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 0), glm::dvec3(0, 0, 1));
  const PolarDecomposition p = polar_decompose(a);
  EXPECT_TRUE(p.singular);
  expect_mat3(p.rotation * p.stretch, a);
}

TEST(DecomposeTrs, NonUniformScaleAndMirror) {
  const glm::dvec3 t(1, -2, 3), s(2, 0.5, 3);
  glm::dmat4 m =
      glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(kTurn) * glm::scale(glm::dmat4(1.0), s);
  auto parts = decompose_trs(m);
  ASSERT_TRUE(parts);
  EXPECT_NEAR(glm::distance(parts->translation, t), 0.0, 1e-12);
  EXPECT_NEAR(glm::distance(parts->scale, s), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(glm::dot(parts->rotation, kTurn)), 1.0, 1e-12);
  // Mirrored on x: the reflection lands on one axis; T * R * S rebuilds the matrix exactly.
  m = m * glm::scale(glm::dmat4(1.0), glm::dvec3(-1, 1, 1));
  parts = decompose_trs(m);
  ASSERT_TRUE(parts);
  EXPECT_LT(parts->scale.x * parts->scale.y * parts->scale.z, 0.0);
  const glm::dmat4 rebuilt = glm::translate(glm::dmat4(1.0), parts->translation) *
                             glm::mat4_cast(parts->rotation) *
                             glm::scale(glm::dmat4(1.0), parts->scale);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(rebuilt[c][r], m[c][r], 1e-12);
}

TEST(DecomposeTrs, ShearAndProjectionHaveNone) {
  glm::dmat4 shear(1.0);
  shear[1][0] = 0.3;  // x += 0.3 y
  EXPECT_FALSE(decompose_trs(shear));
  glm::dmat4 projective(1.0);
  projective[2][3] = -1.0;
  EXPECT_FALSE(decompose_trs(projective));
  // A scale along rotated axes is no T * R * S either.
  const glm::dmat4 q = glm::mat4_cast(glm::angleAxis(0.5, glm::dvec3(0, 0, 1)));
  EXPECT_FALSE(
      decompose_trs(q * glm::scale(glm::dmat4(1.0), glm::dvec3(2, 1, 1)) * glm::transpose(q)));
}

TEST(DualQuaternion, RigidMotionRoundTrips) {
  const glm::dvec3 t(0.5, -1, 2);
  const DualQuaternion dq = dual_quaternion(kTurn, t);
  glm::dmat3 r;
  glm::dvec3 back;
  rigid_parts(dq, r, back);
  expect_mat3(r, glm::mat3_cast(kTurn));
  EXPECT_NEAR(glm::distance(back, t), 0.0, 1e-12);
  // A scaled copy (as a blend gives) normalizes to the same motion.
  rigid_parts(DualQuaternion{3.0 * dq.real, 3.0 * dq.dual}, r, back);
  EXPECT_NEAR(glm::distance(back, t), 0.0, 1e-12);
}

TEST(DualQuaternion, JointSplitRebuildsTheSkinMatrix) {
  const glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(3, 2, 1)) *
                       glm::mat4_cast(kTurn) * glm::scale(glm::dmat4(1.0), glm::dvec3(1, 2, 0.5));
  const DqJoint joint = dq_joint(m);
  glm::dmat3 r;
  glm::dvec3 t;
  rigid_parts(joint.rigid, r, t);
  expect_mat3(r * joint.stretch, glm::dmat3(m));
  EXPECT_NEAR(glm::distance(t, glm::dvec3(m[3])), 0.0, 1e-12);
}

}  // namespace
}  // namespace skinbake
