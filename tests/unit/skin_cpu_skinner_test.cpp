// The CPU reference skinner on a hand-built rig with hand-computed results: a rotated,
// translated root and a non-uniformly scaled child (whose normals need the inverse transpose).
#include "skin/cpu_skinner.h"

#include <algorithm>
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

// A cylinder of radius 0.1 along +Y, y = 0..2, 16 segments per ring and rings every 0.1, with a
// centre vertex per ring (so each ring's own centre is skinned with the ring's weights). The root
// joint sits at the origin, the child at (0,1,0); the child's weight ramps 0 -> 1 over
// y = 0.8..1.2.
struct Cylinder {
  static constexpr int kSegments = 16, kRings = 21;
  static constexpr double kRadius = 0.1;
  Scene scene;
  Cylinder() {
    scene.source = "cylinder";
    scene.nodes.resize(2);
    scene.nodes[0].name = "root";
    scene.nodes[0].children = {1};
    scene.nodes[1].name = "child";
    scene.nodes[1].parent = 0;
    scene.nodes[1].rest.translation = {0, 1, 0};
    Skin skin;
    skin.joints = {0, 1};
    glm::mat4 ib1(1.0f);
    ib1[3] = glm::vec4(0, -1, 0, 1);
    skin.inverse_bind = {glm::mat4(1.0f), ib1};
    scene.skins.push_back(skin);
    Mesh mesh;
    mesh.skin = 0;
    for (int r = 0; r < kRings; ++r) {
      const float y = 0.1f * r;
      const float w = std::clamp((y - 0.8f) / 0.4f, 0.0f, 1.0f);
      for (int k = 0; k <= kSegments; ++k) {  // k == kSegments: the ring's centre
        const double a = 2 * M_PI * k / kSegments;
        const bool centre = k == kSegments;
        mesh.positions.emplace_back(centre ? 0.0 : kRadius * std::cos(a), y,
                                    centre ? 0.0 : kRadius * std::sin(a));
        mesh.normals.emplace_back(centre ? 0.0 : std::cos(a), 0.0f, centre ? 0.0 : std::sin(a));
        mesh.joints.push_back({0, 1});
        mesh.weights.push_back({1.0f - w, w});
      }
    }
    scene.meshes.push_back(mesh);
  }
  // The child bent by `degrees` about +Z.
  Pose bent(double degrees) const {
    Pose pose = rest_pose(scene);
    pose[1].rotation = glm::angleAxis(glm::radians(degrees), glm::dvec3(0, 0, 1));
    return pose;
  }
  // Smallest and largest distance of a ring vertex from its skinned ring centre, relative to the
  // radius, over all rings.
  static std::pair<double, double> radius_range(const SkinnedVertices& v) {
    double lo = 1e300, hi = 0.0;
    for (int r = 0; r < kRings; ++r) {
      const size_t first = static_cast<size_t>(r) * (kSegments + 1);
      const glm::dvec3 centre(v.positions[first + kSegments]);
      for (int k = 0; k < kSegments; ++k) {
        const double d = glm::distance(glm::dvec3(v.positions[first + k]), centre) / kRadius;
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
    }
    return {lo, hi};
  }
};

TEST(CpuSkinnerDualQuaternion, BentCylinderKeepsItsRadiusWhereLinearShrinks) {
  const Cylinder cylinder;
  for (double degrees : {90.0, 150.0}) {
    SCOPED_TRACE(degrees);
    const Pose pose = cylinder.bent(degrees);
    const auto linear = Cylinder::radius_range(cpu_pose_meshes(cylinder.scene, pose)[0]);
    const auto dq = Cylinder::radius_range(
        cpu_pose_meshes(cylinder.scene, pose, SkinningMethod::kDualQuaternion)[0]);
    // Linear blending at the half-way ring averages two rotations: the section collapses to
    // cos(degrees / 2) of its radius in the bending plane (0.707 at 90, 0.259 at 150).
    EXPECT_NEAR(linear.first, std::cos(glm::radians(degrees / 2)), 1e-3);
    EXPECT_NEAR(dq.first, 1.0, 1e-3);
    EXPECT_NEAR(dq.second, 1.0, 1e-3);
  }
}

TEST(CpuSkinnerDualQuaternion, SingleInfluencesAreTheSameUnderBothMethods) {
  HandRig rig;
  rig.mesh.positions.resize(2);
  rig.mesh.normals.resize(2);
  rig.mesh.joints.resize(2);
  rig.mesh.weights = {{1.0f}, {1.0f}};  // vertex 0 on the root, vertex 1 on the scaled child
  rig.scene.meshes[0] = rig.mesh;
  Mesh rigid;
  rigid.node = 1;
  rigid.positions = {{1, 2, 3}};
  rig.scene.meshes.push_back(rigid);
  const auto linear = cpu_pose_meshes(rig.scene, rig.pose());
  const auto dq = cpu_pose_meshes(rig.scene, rig.pose(), SkinningMethod::kDualQuaternion);
  for (size_t m = 0; m < linear.size(); ++m)
    for (size_t v = 0; v < linear[m].positions.size(); ++v) {
      expect_vec3(dq[m].positions[v], glm::dvec3(linear[m].positions[v]), 1e-6);
      if (!linear[m].normals.empty())
        expect_vec3(dq[m].normals[v], glm::dvec3(linear[m].normals[v]), 1e-6);
    }
}

TEST(CpuSkinnerDualQuaternion, NonUniformScaleFollowsThePolarSplit) {
  // Joint 0 is the identity; joint 1's skin matrix is [A | t] with A = Rz90 * diag(2,1,1), given
  // as its raw columns (0,2,0), (-1,0,0), (0,0,1), and t = (1,0,0). Vertex (1,0,0), weight
  // 0.5 / 0.5. By hand: polar split A = R S with R = Rz90 (quaternion (w, z) = (c, s),
  // c = s = 1/sqrt 2) and S = diag(2,1,1).
  //  real blend 0.5 (1 + c, 0, 0, s) -> normalized: Rz45.
  //  translation 2 dual conj(real) / |real|^2 = (0,t) (1 + q1) / (2 + sqrt 2) = (1 + c, -s, 0) /
  //  (2 + sqrt 2) = (0.5, -0.207107, 0).
  //  stretch blend diag(1.5, 1, 1): (1,0,0) -> (1.5,0,0) -> Rz45 (1.06066, 1.06066, 0) -> + t
  //  = (1.56066, 0.853553, 0).
  Scene scene;
  scene.source = "scaled joint";
  scene.nodes.resize(2);
  Skin skin;
  skin.joints = {0, 1};
  skin.inverse_bind = {glm::mat4(1.0f), glm::mat4(1.0f)};
  scene.skins.push_back(skin);
  Mesh mesh;
  mesh.skin = 0;
  mesh.positions = {{1, 0, 0}};
  mesh.normals = {{0, 1, 0}};
  mesh.joints = {{0, 1}};
  mesh.weights = {{0.5f, 0.5f}};
  scene.meshes.push_back(mesh);
  Pose pose = rest_pose(scene);
  pose[1].use_matrix = true;
  pose[1].matrix = glm::dmat4(glm::dvec4(0, 2, 0, 0), glm::dvec4(-1, 0, 0, 0),
                              glm::dvec4(0, 0, 1, 0), glm::dvec4(1, 0, 0, 1));
  const SkinnedVertices v = cpu_pose_meshes(scene, pose, SkinningMethod::kDualQuaternion)[0];
  expect_vec3(v.positions[0],
              {1.5 * M_SQRT1_2 + 0.5, 1.5 * M_SQRT1_2 - M_SQRT1_2 / (2 + M_SQRT2), 0});
  // Normal (0,1,0): S_b^-T keeps it, Rz45 turns it to (-c, c, 0).
  expect_vec3(v.normals[0], {-M_SQRT1_2, M_SQRT1_2, 0});
}

}  // namespace
}  // namespace skinbake
