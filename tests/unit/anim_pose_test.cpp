#include "anim/pose.h"

#include <gtest/gtest.h>

namespace skinbake {
namespace {

void expect_mat(const glm::dmat4& a, const glm::dmat4& b, double tol = 1e-12) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "[" << c << "][" << r << "]";
}

TEST(AnimPose, LocalMatrixIsTranslateRotateScale) {
  NodePose p;
  p.translation = {1, 2, 3};
  p.rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1));
  p.scale = {2, 3, 4};
  const glm::dmat4 m = local_matrix(p);
  // x axis: scaled by 2 then turned onto +y; then translated.
  const glm::dvec4 x = m * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(x.x, 1.0, 1e-12);
  EXPECT_NEAR(x.y, 4.0, 1e-12);
  EXPECT_NEAR(x.z, 3.0, 1e-12);
  const glm::dvec4 y = m * glm::dvec4(0, 1, 0, 0);  // y axis scaled by 3, turned onto -x
  EXPECT_NEAR(y.x, -3.0, 1e-12);
  EXPECT_NEAR(y.y, 0.0, 1e-12);
}

TEST(AnimPose, GlobalsComposeParentTimesChild) {
  Scene scene;
  scene.nodes.resize(3);
  scene.nodes[1].parent = 0;
  scene.nodes[2].parent = 1;
  Pose pose(3);
  pose[0].translation = {1, 0, 0};
  pose[1].rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0));
  pose[2].translation = {1, 0, 0};
  const auto globals = global_matrices(scene, pose);
  // Node 2's origin: 1 along x in node 1, which turns x onto -z, then node 0 shifts by +x.
  const glm::dvec4 origin = globals[2] * glm::dvec4(0, 0, 0, 1);
  EXPECT_NEAR(origin.x, 1.0, 1e-12);
  EXPECT_NEAR(origin.y, 0.0, 1e-12);
  EXPECT_NEAR(origin.z, -1.0, 1e-12);
}

TEST(AnimPose, SkinMatrixIsGlobalTimesInverseBindTimesBindShape) {
  Skin skin;
  skin.joints = {1, 0};
  skin.inverse_bind = {glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0)), glm::mat4(1.0f)};
  skin.bind_shape = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
  std::vector<glm::dmat4> globals = {glm::dmat4(1.0),
                                     glm::translate(glm::dmat4(1.0), glm::dvec3(5, 1, 0))};
  const auto m = skin_matrices(skin, globals);
  ASSERT_EQ(m.size(), 2u);
  expect_mat(m[0], globals[1] * glm::dmat4(skin.inverse_bind[0]) * glm::dmat4(skin.bind_shape));
  // (2, 2, 2): bind shape halves it to (1, 1, 1), inverse bind drops y by 1, joint shifts (5, 1,
  // 0).
  const glm::dvec4 p = m[0] * glm::dvec4(2, 2, 2, 1);
  EXPECT_NEAR(p.x, 6.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.z, 1.0, 1e-12);
}

}  // namespace
}  // namespace skinbake
