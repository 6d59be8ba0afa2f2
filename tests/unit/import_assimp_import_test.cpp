// COLLADA through Assimp: the hand-written rig in tests/data (Z up, centimetres, a non-identity
// bind_shape_matrix, a joint that skins nothing but parents another, a rotate+translate
// animation, a non-uniformly scaled joint with a rotated child) against positions computed by
// hand in the comments below, and a glTF twin of the same rig giving the same positions.
#include "import/assimp_import.h"

#include <fstream>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include "anim/pose.h"
#include "anim/sampler.h"
#include "core/error.h"
#include "gltf_builder.h"
#include "import/gltf_import.h"
#include "skin/cpu_skinner.h"
#include "support/broken_assets.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

void expect_vec3(const glm::vec3& actual, const glm::dvec3& expected, double tol = 1e-5) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

std::vector<glm::vec3> skinned_at(const Scene& scene, double t) {
  return cpu_pose_meshes(scene, sample_clip(scene, scene.clips.at(0), t)).at(0).positions;
}

// Hand computation, in the file's Z-up centimetres, then converted: (x, y, z) -> (x, z, -y) * 0.01.
// Bind space = mesh + (0, 0, 50) (bind_shape_matrix). Joints at bind: root (100,0,0),
// upper (100,0,100), lower (100,0,200) turned 90 degrees about Z.
// t = 0 (bind pose): v0 (110,0,100), v1 (110,0,200), v2 (100,10,150), v3 (90,0,100).
const std::vector<glm::dvec3> kAtBind = {
    {1.1, 1.0, 0.0}, {1.1, 2.0, 0.0}, {1.0, 1.5, -0.1}, {0.9, 1.0, 0.0}};
// t = 1: root = T(100,0,50) Rz90, upper scale (2,1,1).
//  v0: upper-local (10,0,0) -> scaled (20,0,0) -> +100 z -> Rz90 (0,20,100) -> (100,20,150)
//  v1: lower-local (0,-10,0) -> Rz90 (10,0,0) -> (10,0,100) -> scaled (20,0,100) -> (20,0,200)
//      -> Rz90 (0,20,200) -> (100,20,250)
//  v2: half upper, half lower, both (90,0,200)
//  v3: upper-local (-10,0,0) -> (-20,0,0) -> (-20,0,100) -> (0,-20,100) -> (100,-20,150)
const std::vector<glm::dvec3> kAtOne = {
    {1.0, 1.5, -0.2}, {1.0, 2.5, -0.2}, {0.9, 2.0, 0.0}, {1.0, 1.5, 0.2}};

TEST(AssimpImport, HandRigSkinsToHandComputedPositions) {
  Diagnostics diagnostics;
  const Scene scene = import_assimp(test::collada_rig().string(), diagnostics);
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.meshes[0].positions.size(), 4u);
  ASSERT_EQ(scene.clips.size(), 1u);
  EXPECT_FLOAT_EQ(scene.clips[0].duration, 1.0f);
  // The skeleton comes from the node tree: root skins nothing but is a joint and moves the rest.
  ASSERT_EQ(scene.skins.size(), 1u);
  ASSERT_EQ(scene.skins[0].joints.size(), 3u);
  EXPECT_EQ(scene.nodes[scene.skins[0].joints[0]].name, "root");
  EXPECT_EQ(scene.nodes[scene.skins[0].joints[2]].name, "lower");
  // Assimp folds bind_shape_matrix into the offset matrices: the scene's bind_shape stays identity.
  EXPECT_EQ(scene.skins[0].bind_shape, glm::mat4(1.0f));
  // Both animated joints are matrix channels read from the file.
  EXPECT_EQ(scene.report.matrix_tracks, 2);
  EXPECT_EQ(scene.report.matrix_tracks_assimp_wrong, 0);

  std::vector<glm::vec3> p = skinned_at(scene, 0.0);
  for (int v = 0; v < 4; ++v) expect_vec3(p[v], kAtBind[v]);
  p = skinned_at(scene, 1.0);
  for (int v = 0; v < 4; ++v) expect_vec3(p[v], kAtOne[v]);
  // The rest pose (node matrices of the visual scene) is the bind pose here.
  p = cpu_pose_meshes(scene, rest_pose(scene))[0].positions;
  for (int v = 0; v < 4; ++v) expect_vec3(p[v], kAtBind[v]);
}

TEST(AssimpImport, MatrixKeysAreDecomposedAndSlerpedKeepingTheRadius) {
  // The root's keys are 90 degrees apart (identity -> Rz90, translation (100,0,0) -> (100,0,50));
  // upper's scale x goes 1 -> 2. At t = 0.5 the parts are interpolated as glTF's: root T(100,0,25)
  // Rz45, upper scale x 1.5 (element-wise averaging would give a shrunken xy block
  // [[0.5,-0.5],[0.5,0.5]] and put v0 at (107.5,7.5,125), 10.6 instead of 15 from the axis).
  //  v0: (10,0,0) -> (15,0,0) -> (15,0,100) -> Rz45 (10.6066,10.6066,100) -> (110.6066,10.6066,125)
  //  v3: (-10,0,0) -> (-15,0,0) -> (-15,0,100) -> (-10.6066,-10.6066,100) -> (89.3934,-10.6066,125)
  Diagnostics diagnostics;
  const Scene scene = import_assimp(test::collada_rig().string(), diagnostics);
  EXPECT_TRUE(scene.report.elementwise_matrix_joints.empty());
  const std::vector<glm::vec3> p = skinned_at(scene, 0.5);
  const double h = 0.106066017;
  expect_vec3(p[0], {1.0 + h, 1.25, -h});
  expect_vec3(p[3], {1.0 - h, 1.25, h});
  // The radius about the root's axis (100, y, .) is kept: 15 cm, as at the keys.
  EXPECT_NEAR(std::hypot(p[0].x - 1.0, p[0].z), 0.15, 1e-6);
  EXPECT_NEAR(std::hypot(p[3].x - 1.0, p[3].z), 0.15, 1e-6);
}

TEST(AssimpImport, NonUniformScaleAndMirrorKeysKeepTheirPartsBetweenKeys) {
  // upper's second key becomes S(2,3,-1): a non-uniform scale with a negative determinant. The
  // decomposition folds the mirror into one scale axis, so at t = 0.5 the scale is exactly the
  // average of the keys' parts, with no rotation creeping in. Checked on upper's local matrix.
  test::TempDir dir;
  std::string text = test::read_file(test::collada_rig());
  const std::string key = "2 0 0 0 0 1 0 0 0 0 1 100 0 0 0 1";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(), "2 0 0 0 0 3 0 0 0 0 -1 100 0 0 0 1");
  std::ofstream(dir / "scaled.dae") << text;
  Diagnostics diagnostics;
  const Scene scene = import_assimp((dir / "scaled.dae").string(), diagnostics);
  EXPECT_TRUE(scene.report.elementwise_matrix_joints.empty());
  int upper = -1;
  for (size_t n = 0; n < scene.nodes.size(); ++n)
    if (scene.nodes[n].name == "upper") upper = static_cast<int>(n);
  ASSERT_GE(upper, 0);
  for (double t : {0.0, 0.25, 0.5, 1.0}) {
    const glm::dmat4 m = local_matrix(sample_clip(scene, scene.clips[0], t)[upper]);
    // At the keys the file's matrix; between them scale (1 + t, 1 + 2t, 1 - 2t), the mirrored
    // axis moving linearly like the others, and no rotation.
    const glm::dmat4 key0(1.0), key1 = glm::scale(glm::dmat4(1.0), glm::dvec3(2, 3, -1));
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        EXPECT_NEAR(m[c][r], (1 - t) * key0[c][r] + t * key1[c][r], 1e-6)
            << "t " << t << " element " << c << r;
    EXPECT_NEAR(m[3][2], 100.0, 1e-4);
  }
}

TEST(AssimpImport, WrongAssimpDecompositionIsDetectedAndBypassed) {
  // A sheared key (scale applied after a rotation: S(2,1,1) * Rz(45)) has no TRS form, so
  // Assimp's decomposed key cannot match; the file's matrix must be used.
  test::TempDir dir;
  std::string text = test::read_file(test::collada_rig());
  const std::string key = "2 0 0 0 0 1 0 0 0 0 1 100 0 0 0 1";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(),
               "1.41421356 -1.41421356 0 0 0.70710678 0.70710678 0 0 0 0 1 100 0 0 0 1");
  std::ofstream(dir / "sheared.dae") << text;
  Diagnostics diagnostics;
  const Scene scene = import_assimp((dir / "sheared.dae").string(), diagnostics);
  EXPECT_EQ(scene.report.matrix_tracks, 2);
  EXPECT_EQ(scene.report.matrix_tracks_assimp_wrong, 1);
  EXPECT_GT(scene.report.matrix_tracks_assimp_error, 0.01);
  // v0 at t = 1: upper-local (10,0,0) -> sheared (14.142, 7.071, 100) -> root Rz90
  // (-7.071, 14.142, 100) -> (92.929, 14.142, 150).
  expect_vec3(skinned_at(scene, 1.0)[0], {0.929289, 1.5, -0.141421});
  // No TRS exists for it: upper is interpolated element-wise, named once in a warning.
  ASSERT_EQ(scene.report.elementwise_matrix_joints, std::vector<std::string>{"upper"});
  int warned = 0;
  for (const std::string& w : diagnostics.warnings)
    warned +=
        w.find("'upper'") != std::string::npos && w.find("element by element") != std::string::npos;
  EXPECT_EQ(warned, 1);
  // t = 0.5: upper's block is the average of I and the sheared key, rows (1.2071, -0.7071),
  // (0.3536, 0.8536); the root is decomposed, T(100,0,25) Rz45.
  //  v0: (10,0,0) -> (12.071, 3.536, 0) -> (12.071, 3.536, 100) -> Rz45 (6.036, 11.036, 100)
  //      -> (106.036, 11.036, 125)
  expect_vec3(skinned_at(scene, 0.5)[0], {1.060355, 1.25, -0.110355});
}

// The same rig written as glTF (Y up, metres, TRS animation): root at (1,0,0) turning about +Y
// (Z-up's +Z) and rising 0.5, upper 1 above scaling x, lower 1 above turned 90 degrees about +Y.
void write_gltf_twin(const std::string& path) {
  authoring::GltfBuilder b;
  const int root = b.add_node("root");
  b.model.nodes[root].translation = {1, 0, 0};
  const int upper = b.add_node("upper", root);
  b.model.nodes[upper].translation = {0, 1, 0};
  const int lower = b.add_node("lower", upper);
  b.model.nodes[lower].translation = {0, 1, 0};
  const glm::quat ry90 = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  b.model.nodes[lower].rotation = {ry90.x, ry90.y, ry90.z, ry90.w};
  tinygltf::Skin skin;
  skin.joints = {root, upper, lower};
  const glm::mat4 bind_root = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0));
  const glm::mat4 bind_upper = glm::translate(bind_root, glm::vec3(0, 1, 0));
  const glm::mat4 bind_lower =
      glm::translate(bind_upper, glm::vec3(0, 1, 0)) * glm::mat4_cast(ry90);
  skin.inverseBindMatrices =
      b.add_mat4({glm::inverse(bind_root), glm::inverse(bind_upper), glm::inverse(bind_lower)});
  b.model.skins.push_back(skin);
  tinygltf::Primitive prim;
  std::vector<glm::vec3> bind_positions;
  for (const glm::dvec3& p : kAtBind) bind_positions.emplace_back(p);
  prim.attributes["POSITION"] = b.add_vec3(bind_positions, true);
  prim.attributes["JOINTS_0"] =
      b.add_joints_u8({{1, 0, 0, 0}, {2, 0, 0, 0}, {1, 2, 0, 0}, {1, 0, 0, 0}});
  prim.attributes["WEIGHTS_0"] =
      b.add_vec4({{1, 0, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}});
  prim.indices = b.add_indices({0, 1, 2, 0, 2, 3});
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  const int node = b.add_node("strip");
  b.model.nodes[node].mesh = 0;
  b.model.nodes[node].skin = 0;
  tinygltf::Animation anim;
  auto channel = [&](int target, const char* path, int output) {
    tinygltf::AnimationSampler sampler;
    sampler.input = b.add_floats({0.0f, 1.0f});
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(anim.samplers.size()) - 1;
    c.target_node = target;
    c.target_path = path;
    anim.channels.push_back(c);
  };
  channel(root, "translation", b.add_vec3({{1, 0, 0}, {1, 0.5f, 0}}));
  channel(root, "rotation", b.add_vec4({{0, 0, 0, 1}, {ry90.x, ry90.y, ry90.z, ry90.w}}));
  channel(upper, "scale", b.add_vec3({{1, 1, 1}, {2, 1, 1}}));
  b.model.animations.push_back(anim);
  b.write(path);
}

TEST(AssimpImport, GltfTwinGivesTheSamePositionsAtTheKeys) {
  test::TempDir dir;
  write_gltf_twin((dir / "twin.gltf").string());
  Diagnostics diagnostics;
  const Scene dae = import_assimp(test::collada_rig().string(), diagnostics);
  const Scene gltf = import_gltf((dir / "twin.gltf").string(), diagnostics);
  // Between keys the two formats interpolate differently by definition (matrix elements vs
  // TRS with slerp), so they are compared on the keys.
  for (double t : {0.0, 1.0}) {
    const std::vector<glm::vec3> a = skinned_at(dae, t), b = skinned_at(gltf, t);
    for (int v = 0; v < 4; ++v) expect_vec3(a[v], glm::dvec3(b[v]));
  }
  for (int v = 0; v < 4; ++v) expect_vec3(skinned_at(gltf, 1.0)[v], kAtOne[v]);
}

}  // namespace
}  // namespace skinbake

namespace skinbake {
namespace {

TEST(AssimpImport, ColladaMorphControllersGiveAClearError) {
  // Assimp 5.2 cannot read COLLADA <morph> controllers (it fails on skin_and_morph.dae too): the
  // error says why (README "Morph targets").
  test::TempDir dir;
  std::string text = test::read_file(test::collada_rig());
  const std::string tag = "<library_controllers>";
  text.replace(text.find(tag), tag.size(),
               tag +
                   R"(<controller id="face-morph"><morph source="#strip-mesh" method="NORMALIZED">)"
                   R"(<targets/></morph></controller>)");
  std::ofstream(dir / "morph.dae") << text;
  Diagnostics diagnostics;
  try {
    import_assimp((dir / "morph.dae").string(), diagnostics);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("morph controller 'face-morph': Assimp 5.2 cannot read"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace skinbake
