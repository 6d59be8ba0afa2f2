// Morph targets, file to skinned vertices (glTF import, weight sampling, morph then skin on the
// CPU reference), on hand-built files whose expected positions are worked out in the comments,
// and on the shared RobotExpressive.glb.
#include "skin/morph.h"

#include <cmath>

#include <gtest/gtest.h>

#include "anim/frame_range.h"
#include "anim/pose.h"
#include "anim/sampler.h"
#include "import/gltf_import.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/gltf_json.h"
#include "support/morph_assets.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

void expect_vec3(const glm::vec3& actual, const glm::dvec3& expected, double tol = 1e-6) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

SkinnedVertices at(const Scene& scene, double t) {
  return cpu_pose_meshes(scene, sample_clip(scene, scene.clips.at(0), t)).at(0);
}

Scene triangle(const test::TempDir& dir, const std::string& interpolation,
               const std::vector<double>& node_weights = {}) {
  const auto path = dir / ("triangle_" + interpolation + ".gltf");
  test::write_morph_triangle(path, interpolation, node_weights);
  Diagnostics diagnostics;
  Scene scene = import_gltf(path.string(), diagnostics);
  EXPECT_TRUE(diagnostics.warnings.empty());
  return scene;
}

TEST(Morph, TargetsNamesAndRestWeightsAreRead) {
  test::TempDir dir;
  const Scene scene = triangle(dir, "LINEAR");
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  ASSERT_EQ(mesh.targets.size(), 2u);
  EXPECT_EQ(mesh.targets[0].name, "A");
  EXPECT_EQ(mesh.targets[1].name, "B");
  EXPECT_EQ(mesh.targets[0].normal_deltas.size(), 3u);
  EXPECT_TRUE(mesh.targets[1].normal_deltas.empty());
  EXPECT_EQ(scene.nodes[mesh.node].weights, (std::vector<float>{0.5f, 0.0f}));
  // A clip of weight channels only has their duration (a morph-only clip used to be 0 s).
  EXPECT_FLOAT_EQ(scene.clips.at(0).duration, 2.0f);
  // Rest pose: mesh.weights (0.5, 0): v0 = (0,0,0.5), then the node's +1 z.
  const SkinnedVertices rest = cpu_pose_meshes(scene, rest_pose(scene)).at(0);
  expect_vec3(rest.positions[0], {0, 0, 1.5});
  expect_vec3(rest.positions[1], {1, 0, 1});
}

TEST(Morph, NodeWeightsOverrideMeshWeights) {
  test::TempDir dir;
  const Scene scene = triangle(dir, "LINEAR", {0.0, 1.0});
  // node.weights (0, 1): only B, every vertex +1 x; then +1 z.
  const SkinnedVertices rest = cpu_pose_meshes(scene, rest_pose(scene)).at(0);
  expect_vec3(rest.positions[0], {1, 0, 1});
  expect_vec3(rest.positions[2], {1, 1, 1});
}

TEST(Morph, LinearWeightsAtKeysAndBetween) {
  test::TempDir dir;
  const Scene scene = triangle(dir, "LINEAR");
  // Keys (0,0) at 0, (1,0.5) at 1, (0,1) at 2.
  expect_vec3(at(scene, 0.0).positions[0], {0, 0, 1});
  // t = 1: v0 = (0,0,0) + 1 (0,0,1) + 0.5 (1,0,0) = (0.5,0,1), +z -> (0.5,0,2); v1 (1.5,0,1).
  SkinnedVertices v = at(scene, 1.0);
  expect_vec3(v.positions[0], {0.5, 0, 2});
  expect_vec3(v.positions[1], {1.5, 0, 1});
  // Normal of v0: (0,0,1) + 1 (1,0,0), renormalized.
  expect_vec3(v.normals[0], {M_SQRT1_2, 0, M_SQRT1_2});
  expect_vec3(v.normals[1], {0, 0, 1});
  // t = 0.5: weights (0.5, 0.25): v0 (0.25, 0, 0.5) -> (0.25,0,1.5); normal ~ (0.5, 0, 1).
  v = at(scene, 0.5);
  expect_vec3(v.positions[0], {0.25, 0, 1.5});
  expect_vec3(v.positions[1], {1.25, 0, 1});
  expect_vec3(v.normals[0], glm::normalize(glm::dvec3(0.5, 0, 1)));
  // t = 1.5: weights (0.5, 0.75): v0 (0.75, 0, 0.5) -> (0.75,0,1.5).
  expect_vec3(at(scene, 1.5).positions[0], {0.75, 0, 1.5});
}

TEST(Morph, StepWeightsHoldUntilTheNextKey) {
  test::TempDir dir;
  const Scene scene = triangle(dir, "STEP");
  expect_vec3(at(scene, 0.5).positions[0], {0, 0, 1});
  expect_vec3(at(scene, 1.5).positions[0], {0.5, 0, 2});
  expect_vec3(at(scene, 2.0).positions[0], {1, 0, 1});
}

TEST(Morph, CubicSplineWeightsAtKeysAndBetween) {
  test::TempDir dir;
  const Scene scene = triangle(dir, "CUBICSPLINE");
  // Keys at 0 and 2 (t_d = 2): values (0,0) -> (1,1); out-tangent of key 0 (1,0), in-tangent of
  // key 1 (0,2). Hermite basis at s: h00 = 2s^3-3s^2+1, h10 = s^3-2s^2+s, h01 = -2s^3+3s^2,
  // h11 = s^3-s^2; w = h00 v0 + t_d h10 b0 + h01 v1 + t_d h11 a1.
  expect_vec3(at(scene, 0.0).positions[0], {0, 0, 1});
  expect_vec3(at(scene, 2.0).positions[0], {1, 0, 2});
  // t = 1 (s = 0.5): wA = 2 * 0.125 * 1 + 0.5 = 0.75; wB = 0.5 + 2 * (-0.125) * 2 = 0.
  expect_vec3(at(scene, 1.0).positions[0], {0, 0, 1.75});
  // t = 0.5 (s = 0.25): wA = 2 * 0.140625 + 0.15625 = 0.4375;
  // wB = 0.15625 + 2 * (-0.046875) * 2 = -0.03125 (negative: weights are never clamped).
  expect_vec3(at(scene, 0.5).positions[0], {-0.03125, 0, 1.4375});
  expect_vec3(at(scene, 0.5).positions[1], {1 - 0.03125, 0, 1});
}

TEST(Morph, MorphComesBeforeSkinning) {
  test::TempDir dir;
  const auto path = dir / "morph_skin.gltf";
  test::write_morph_skin(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path.string(), diagnostics);
  ASSERT_TRUE(scene.meshes.at(0).skinned());
  // t = 1: the target puts v0 at (2,1,0); the child's skin matrix T(0,1,0) Rz90 T(0,-1,0) takes
  // it to (2,0,0) -> (0,2,0) -> (0,3,0). (Skinning first, then adding the delta, would give
  // (1,2,0).)
  expect_vec3(at(scene, 1.0).positions[0], {0, 3, 0});
  // t = 0.5: weight 0.5 -> (1.5,1,0) -> (1.5,0,0) -> Rz45 (1.06066,1.06066,0) ->
  // (1.06066,2.06066,0).
  expect_vec3(at(scene, 0.5).positions[0], {1.5 * M_SQRT1_2, 1 + 1.5 * M_SQRT1_2, 0});
  // v2, half root half child at the child's pivot, stays put; v1 on the root stays too.
  expect_vec3(at(scene, 0.5).positions[2], {0, 1, 0});
  expect_vec3(at(scene, 0.5).positions[1], {0, 0, 0});
}

TEST(Morph, SparseTargetWithoutBufferView) {
  test::TempDir dir;
  const auto path = dir / "sparse.gltf";
  test::write_sparse_morph(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path.string(), diagnostics);
  const MorphTarget& b = scene.meshes.at(0).targets.at(1);
  expect_vec3(b.position_deltas[0], {0, 0, 0});
  expect_vec3(b.position_deltas[1], {0, 2, 0});
  // t = 1, weights (1, 0.5): v1 = (1,0,0) + 0.5 (0,2,0) = (1,1,0) -> (1,1,1); v0 (0,0,1) ->
  // (0,0,2).
  expect_vec3(at(scene, 1.0).positions[1], {1, 1, 1});
  expect_vec3(at(scene, 1.0).positions[0], {0, 0, 2});
}

TEST(Morph, HundredAndTwentyEightTargets) {
  test::TempDir dir;
  const auto path = dir / "many.gltf";
  test::write_many_targets(path, 128);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path.string(), diagnostics);
  ASSERT_EQ(scene.meshes.at(0).targets.size(), 128u);
  // Vertex i moves by the targets t = i (mod 3), each (t + 1) / 1000 in x, at weight 1 (even t)
  // or 0.5 (odd t).
  const glm::dvec3 base[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const SkinnedVertices v = cpu_pose_meshes(scene, rest_pose(scene)).at(0);
  for (int i = 0; i < 3; ++i) {
    double dx = 0.0;
    for (int t = i; t < 128; t += 3) dx += (t % 2 == 0 ? 1.0 : 0.5) * (t + 1) / 1000.0;
    expect_vec3(v.positions[i], base[i] + glm::dvec3(dx, 0, 0), 1e-5);
  }
}

TEST(Morph, WeightsOfAMeshPadAndCut) {
  Mesh mesh;
  mesh.node = 0;
  mesh.targets.resize(3);
  Pose pose(1);
  pose[0].weights = {0.25};
  EXPECT_EQ(mesh_morph_weights(mesh, pose), (std::vector<double>{0.25, 0.0, 0.0}));
  pose[0].weights = {1, 2, 3, 4};
  EXPECT_EQ(mesh_morph_weights(mesh, pose), (std::vector<double>{1, 2, 3}));
  mesh.node = -1;
  EXPECT_EQ(mesh_morph_weights(mesh, pose), (std::vector<double>{0, 0, 0}));
}

// RobotExpressive (CC0): the face meshes (nodes 6-8 in the file) have 3 targets each, which every
// clip keys at weight 0.
TEST(Morph, RobotExpressiveFaceTargetsMoveTheFaceByTheirDeltas) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const auto original = test::shared_assets() / "gltf/RobotExpressive/RobotExpressive.glb";
  const nlohmann::json json = test::read_gltf_json(original);
  Diagnostics diagnostics;
  const Scene scene = load_scene(original.string(), diagnostics);
  ASSERT_EQ(scene.clips.size(), 14u);
  int morphed_meshes = 0;
  for (const Mesh& mesh : scene.meshes) morphed_meshes += mesh.targets.size() == 3;
  EXPECT_EQ(morphed_meshes, 3);

  // A copy with node.weights = (0.75, 0.25, 0.5) (Angry, Surprised, Sad) on every face node.
  test::TempDir dir;
  const auto copy = dir / "robot_weighted.glb";
  std::vector<int> face_nodes;
  for (size_t n = 0; n < json["nodes"].size(); ++n) {
    const auto& node = json["nodes"][n];
    if (node.contains("mesh") &&
        json["meshes"][node["mesh"].get<int>()]["primitives"][0].contains("targets"))
      face_nodes.push_back(static_cast<int>(n));
  }
  ASSERT_EQ(face_nodes.size(), 3u);
  test::write_edited_glb(original, copy, [&](nlohmann::json& j) {
    for (int n : face_nodes) j["nodes"][n]["weights"] = {0.75, 0.25, 0.5};
  });
  const Scene weighted = load_scene(copy.string(), diagnostics);
  const auto before = cpu_pose_meshes(scene, rest_pose(scene));
  const auto after = cpu_pose_meshes(weighted, rest_pose(weighted));
  const std::vector<glm::dmat4> globals = global_matrices(scene, rest_pose(scene));
  // Expected: world3x3 * (0.75 dA + 0.25 dU + 0.5 dS), the deltas read from the file's bytes.
  int checked = 0;
  double largest = 0.0;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    if (mesh.targets.empty()) {
      EXPECT_EQ(before[m].positions, after[m].positions);
      continue;
    }
    int gltf_mesh = -1;
    for (int n : face_nodes)
      if (scene.nodes[mesh.node].name == json["nodes"][n].value("name", ""))
        gltf_mesh = json["nodes"][n]["mesh"].get<int>();
    ASSERT_GE(gltf_mesh, 0) << mesh.name;
    const auto& targets = json["meshes"][gltf_mesh]["primitives"][0]["targets"];
    const auto angry = test::read_glb_vec3(original, targets[0]["POSITION"].get<int>());
    const auto surprised = test::read_glb_vec3(original, targets[1]["POSITION"].get<int>());
    const auto sad = test::read_glb_vec3(original, targets[2]["POSITION"].get<int>());
    const glm::dmat3 world(globals[mesh.node]);
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 delta =
          0.75 * glm::dvec3(angry[v][0], angry[v][1], angry[v][2]) +
          0.25 * glm::dvec3(surprised[v][0], surprised[v][1], surprised[v][2]) +
          0.5 * glm::dvec3(sad[v][0], sad[v][1], sad[v][2]);
      const glm::dvec3 moved =
          glm::dvec3(after[m].positions[v]) - glm::dvec3(before[m].positions[v]);
      EXPECT_NEAR(glm::length(moved - world * delta), 0.0, 1e-6) << mesh.name << " vertex " << v;
      largest = std::max(largest, glm::length(moved));
    }
    ++checked;
  }
  EXPECT_EQ(checked, 3);
  EXPECT_GT(largest, 1e-3) << "the targets must visibly move the face";
}

}  // namespace
}  // namespace skinbake
