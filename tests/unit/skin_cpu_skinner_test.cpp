// The CPU reference skinner on a hand-built rig with hand-computed results: a rotated,
// translated root and a non-uniformly scaled child (whose normals need the inverse transpose).
#include "skin/cpu_skinner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "anim/pose.h"

namespace skinbake {
namespace {

void expect_vec3(const glm::vec3& actual, const glm::dvec3& expected, double tol = 1e-6) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

// Root joint at (1, 0, 0) turned +90 degrees about Y (x -> -z); child joint 1 above it, scaled
// (2, 1, 1). Inverse binds are the identity, so skin(j) = global(j).
struct HandRig {
  Scene scene;
  Mesh mesh;
  HandRig() {
    scene.source = "hand rig";
    scene.nodes.resize(2);
    scene.nodes[0].name = "root";
    scene.nodes[0].children = {1};
    scene.nodes[1].name = "child";
    scene.nodes[1].parent = 0;
    Skin skin;
    skin.joints = {0, 1};
    skin.inverse_bind = {glm::mat4(1.0f), glm::mat4(1.0f)};
    scene.skins.push_back(skin);

    mesh.skin = 0;
    mesh.positions = {{1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {3, 4, 5}};
    mesh.normals = {{1, 0, 0}, glm::normalize(glm::vec3(1, 1, 0)), {0, 0, 1}, {0, 0, 1}, {0, 1, 0}};
    mesh.joints = {{0}, {1}, {0, 1}, {0, 1}, {0, 1}};
    mesh.weights = {{1.0f}, {1.0f}, {0.25f, 0.75f}, {0.1f, 0.3f}, {0.0f, 0.0f}};
    scene.meshes.push_back(mesh);
  }
  Pose pose() const {
    Pose p = rest_pose(scene);
    p[0].translation = {1, 0, 0};
    p[0].rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0));
    p[1].translation = {0, 1, 0};
    p[1].scale = {2, 1, 1};
    return p;
  }
};

TEST(CpuSkinner, HandRigPositionsAndNormals) {
  HandRig rig;
  const auto skin = skin_matrices(rig.scene.skins[0], global_matrices(rig.scene, rig.pose()));
  const SkinnedVertices out = cpu_skin(rig.mesh, normalize_weights(rig.mesh), skin);
  ASSERT_EQ(out.positions.size(), 5u);
  // Root only: (1,0,0) turns to (0,0,-1), then shifts by +x.
  expect_vec3(out.positions[0], {1, 0, -1});
  expect_vec3(out.normals[0], {0, 0, -1});
  // Child only: scale (2,0,0), lift (2,1,0), turn (0,1,-2), shift (1,1,-2).
  expect_vec3(out.positions[1], {1, 1, -2});
  // Normal of the plane x + y = 0 after stretching x by 2 is (1, 2, 0) / sqrt 5; then turned.
  expect_vec3(out.normals[1], {0, 2 / std::sqrt(5.0), -1 / std::sqrt(5.0)});
  // Blend: root gives (1,1,0), child gives (1,2,0); 0.25 / 0.75 -> (1, 1.75, 0).
  expect_vec3(out.positions[2], {1, 1.75, 0});
  // Normal (0,0,1): root turns it to (1,0,0); child: S^-T keeps it, turn gives (1,0,0).
  expect_vec3(out.normals[2], {1, 0, 0});
  // Weights 0.1 / 0.3 sum to 0.4: renormalized to 0.25 / 0.75, the same result.
  expect_vec3(out.positions[3], {1, 1.75, 0});
  // No weight: stays where the asset put it.
  expect_vec3(out.positions[4], {3, 4, 5});
  expect_vec3(out.normals[4], {0, 1, 0});
}

TEST(CpuSkinner, RestPoseWithMatchingInverseBindsIsTheIdentity) {
  HandRig rig;
  const Pose pose = rig.pose();
  const auto globals = global_matrices(rig.scene, pose);
  for (int j = 0; j < 2; ++j)
    rig.scene.skins[0].inverse_bind[j] = glm::mat4(glm::inverse(globals[j]));
  const auto skin = skin_matrices(rig.scene.skins[0], globals);
  const SkinnedVertices out = cpu_skin(rig.mesh, normalize_weights(rig.mesh), skin);
  for (size_t v = 0; v < rig.mesh.positions.size(); ++v) {
    expect_vec3(out.positions[v], glm::dvec3(rig.mesh.positions[v]), 1e-6);
    expect_vec3(out.normals[v], glm::dvec3(rig.mesh.normals[v]), 1e-6);
  }
}

TEST(CpuSkinner, PoseMeshesMovesRigidMeshesByTheirNode) {
  HandRig rig;
  Mesh rigid;
  rigid.node = 1;
  rigid.positions.push_back(glm::vec3(1, 0, 0));
  rigid.normals.push_back(glm::vec3(1, 1, 0));
  rig.scene.meshes.push_back(rigid);
  const auto out = cpu_pose_meshes(rig.scene, rig.pose());
  ASSERT_EQ(out.size(), 2u);
  expect_vec3(out[0].positions[0], {1, 0, -1});  // the skinned mesh, as above
  expect_vec3(out[1].positions[0], {1, 1, -2});  // node 1's world matrix
  expect_vec3(out[1].normals[0], {0, 2 / std::sqrt(5.0), -1 / std::sqrt(5.0)});
}

}  // namespace
}  // namespace skinbake
