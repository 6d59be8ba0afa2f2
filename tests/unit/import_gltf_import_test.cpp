// glTF import of hand-built files (written with the authoring builder), checked against values
// computed by hand: the full path file -> scene -> pose -> CPU skinning.
#include "import/gltf_import.h"

#include <cmath>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "anim/pose.h"
#include "anim/sampler.h"
#include "gltf_builder.h"
#include "skin/cpu_skinner.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

using authoring::GltfBuilder;

void expect_vec3(const glm::vec3& actual, const glm::dvec3& expected, double tol = 1e-5) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

glm::vec4 quat_xyzw(float degrees, glm::vec3 axis) {
  const glm::quat q = glm::angleAxis(glm::radians(degrees), axis);
  return {q.x, q.y, q.z, q.w};
}

void add_channel(GltfBuilder& b, tinygltf::Animation& anim, int node, const char* path,
                 std::vector<float> times, const std::vector<glm::vec4>& values,
                 const char* interpolation = "LINEAR") {
  tinygltf::AnimationSampler sampler;
  sampler.input = b.add_floats(times);
  if (std::string(path) == "rotation") {
    sampler.output = b.add_vec4(values);
  } else {
    std::vector<glm::vec3> v3;
    for (const glm::vec4& v : values) v3.emplace_back(v);
    sampler.output = b.add_vec3(v3);
  }
  sampler.interpolation = interpolation;
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(anim.samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = path;
  anim.channels.push_back(channel);
}

// A two-joint rig: root at (1,0,0), child 1 above it. In the clip the root turns 0 -> 90 degrees
// about Y and the child's scale goes (1,1,1) -> (2,1,1) over one second. The skinned mesh node
// has its own transform, which glTF says to ignore.
struct RigFile {
  GltfBuilder b;
  int mesh_node = -1;
  RigFile() {
    const int root = b.add_node("root");
    b.model.nodes[root].translation = {1, 0, 0};
    const int child = b.add_node("child", root);
    b.model.nodes[child].translation = {0, 1, 0};

    tinygltf::Skin skin;
    skin.joints = {root, child};
    glm::mat4 ib0(1.0f), ib1(1.0f);
    ib0[3] = glm::vec4(-1, 0, 0, 1);  // bind pose: joints at (1,0,0) and (1,1,0)
    ib1[3] = glm::vec4(-1, -1, 0, 1);
    skin.inverseBindMatrices = b.add_mat4({ib0, ib1});
    b.model.skins.push_back(skin);

    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = b.add_vec3({{2, 0, 0}, {2, 1, 0}, {1.5f, 1.5f, 0}}, true);
    prim.attributes["NORMAL"] =
        b.add_vec3({{1, 0, 0}, glm::normalize(glm::vec3(1, 1, 0)), {0, 0, 1}});
    prim.attributes["JOINTS_0"] = b.add_joints_u16({{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}});
    prim.attributes["WEIGHTS_0"] = b.add_vec4({{1, 0, 0, 0}, {1, 0, 0, 0}, {0.25f, 0.75f, 0, 0}});
    prim.indices = b.add_indices({0, 1, 2});
    tinygltf::Mesh mesh;
    mesh.name = "rig";
    mesh.primitives.push_back(prim);
    b.model.meshes.push_back(mesh);
    mesh_node = b.add_node("skinned");
    b.model.nodes[mesh_node].mesh = 0;
    b.model.nodes[mesh_node].skin = 0;
    b.model.nodes[mesh_node].translation = {100, 0, 0};  // must not move skinned vertices

    tinygltf::Animation anim;
    anim.name = "turn";
    add_channel(b, anim, root, "rotation", {0.0f, 1.0f},
                {quat_xyzw(0, {0, 1, 0}), quat_xyzw(90, {0, 1, 0})});
    add_channel(b, anim, child, "scale", {0.0f, 1.0f}, {{1, 1, 1, 0}, {2, 1, 1, 0}});
    b.model.animations.push_back(anim);
  }
};

SkinnedVertices skin_at(const Scene& scene, double t) {
  return cpu_pose_meshes(scene, sample_clip(scene, scene.clips.at(0), t)).at(0);
}

TEST(GltfImport, HandRigSkinsToHandComputedPositions) {
  test::TempDir dir;
  RigFile rig;
  const std::string path = (dir / "rig.gltf").string();
  rig.b.write(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.clips.size(), 1u);
  EXPECT_EQ(scene.clips[0].name, "turn");
  EXPECT_FLOAT_EQ(scene.clips[0].duration, 1.0f);
  EXPECT_TRUE(diagnostics.warnings.empty());

  // t = 0 is the bind pose: vertices as stored.
  SkinnedVertices v = skin_at(scene, 0.0);
  expect_vec3(v.positions[0], {2, 0, 0});
  expect_vec3(v.positions[1], {2, 1, 0});
  expect_vec3(v.positions[2], {1.5, 1.5, 0});

  // t = 1: root turned 90 degrees (x -> -z), child scaled (2,1,1).
  v = skin_at(scene, 1.0);
  expect_vec3(v.positions[0], {1, 0, -1});  // (1,0,0) from the root, turned, shifted
  expect_vec3(v.positions[1],
              {1, 1, -2});  // (1,0,0) from the child, stretched to 2, lifted, turned
  expect_vec3(v.positions[2], {1, 1.5, -0.875});  // 0.25 * (1,1.5,-0.5) + 0.75 * (1,1.5,-1)
  expect_vec3(v.normals[0], {0, 0, -1});
  expect_vec3(v.normals[1],
              {0, 2 / std::sqrt(5.0), -1 / std::sqrt(5.0)});  // inverse transpose of the stretch
  expect_vec3(v.normals[2], {1, 0, 0});

  // t = 0.5: 45 degrees (slerp), scale 1.5 (lerp).
  v = skin_at(scene, 0.5);
  const double c = std::cos(M_PI / 4);
  expect_vec3(v.positions[0], {1 + c, 0, -c});
  expect_vec3(v.positions[1], {1 + 1.5 * c, 1, -1.5 * c});
}

TEST(GltfImport, GlbAndGltfGiveTheSameScene) {
  test::TempDir dir;
  RigFile rig;
  rig.b.write((dir / "rig.gltf").string());
  rig.b.write((dir / "rig.glb").string(), /*binary=*/true);
  Diagnostics d1, d2;
  const Scene a = import_gltf((dir / "rig.gltf").string(), d1);
  const Scene b = import_gltf((dir / "rig.glb").string(), d2);
  const SkinnedVertices va = skin_at(a, 0.7), vb = skin_at(b, 0.7);
  ASSERT_EQ(va.positions.size(), vb.positions.size());
  for (size_t i = 0; i < va.positions.size(); ++i) EXPECT_EQ(va.positions[i], vb.positions[i]);
}

TEST(GltfImport, NormalizedIntegerWeightsAndByteJoints) {
  test::TempDir dir;
  RigFile rig;
  auto& prim = rig.b.model.meshes[0].primitives[0];
  prim.attributes["JOINTS_0"] = rig.b.add_joints_u8({{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}});
  // unsigned byte weights: 255 -> 1.0, 64 -> 64/255, 191 -> 191/255.
  const std::vector<glm::u8vec4> w8 = {{255, 0, 0, 0}, {255, 0, 0, 0}, {64, 191, 0, 0}};
  prim.attributes["WEIGHTS_0"] =
      rig.b.add_accessor(w8.data(), w8.size() * 4, 3, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                         TINYGLTF_TYPE_VEC4, /*normalized=*/true);
  const std::string path = (dir / "u8.gltf").string();
  rig.b.write(path);
  Diagnostics diagnostics;
  Scene scene = import_gltf(path, diagnostics);
  EXPECT_FLOAT_EQ(scene.meshes[0].weights[2][0], 191 / 255.0f);  // packed largest first
  EXPECT_FLOAT_EQ(scene.meshes[0].weights[2][1], 64 / 255.0f);
  EXPECT_EQ(scene.meshes[0].joints[2][0], 1);

  // unsigned short weights.
  const std::vector<glm::u16vec4> w16 = {{65535, 0, 0, 0}, {65535, 0, 0, 0}, {16384, 49151, 0, 0}};
  prim.attributes["WEIGHTS_0"] =
      rig.b.add_accessor(w16.data(), w16.size() * 8, 3, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                         TINYGLTF_TYPE_VEC4, true);
  rig.b.write(path);
  scene = import_gltf(path, diagnostics);
  EXPECT_FLOAT_EQ(scene.meshes[0].weights[2][0], 49151 / 65535.0f);
  expect_vec3(skin_at(scene, 1.0).positions[2],
              {1, 1.5, -0.5 * 16384 / 65535.0 - 1.0 * 49151 / 65535.0}, 1e-5);
}

TEST(GltfImport, InterleavedByteStrideIsHonoured) {
  test::TempDir dir;
  RigFile rig;
  // POSITION and NORMAL interleaved in one view: [p0 n0 p1 n1 p2 n2], stride 24.
  const std::vector<glm::vec3> data = {{2, 0, 0}, {1, 0, 0},       {2, 1, 0},
                                       {0, 1, 0}, {1.5f, 1.5f, 0}, {0, 0, 1}};
  const int view = rig.b.add_view(data.data(), data.size() * sizeof(glm::vec3), 24);
  for (int k = 0; k < 2; ++k) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = k * 12;
    a.count = 3;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    if (k == 0) a.minValues = {1.5, 0, 0}, a.maxValues = {2, 1.5, 0};
    rig.b.model.accessors.push_back(a);
  }
  const int n = static_cast<int>(rig.b.model.accessors.size());
  rig.b.model.meshes[0].primitives[0].attributes["POSITION"] = n - 2;
  rig.b.model.meshes[0].primitives[0].attributes["NORMAL"] = n - 1;
  const std::string path = (dir / "strided.gltf").string();
  rig.b.write(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  expect_vec3(scene.meshes[0].positions[1], {2, 1, 0});
  expect_vec3(scene.meshes[0].normals[1], {0, 1, 0});
  expect_vec3(scene.meshes[0].positions[2], {1.5, 1.5, 0});
}

TEST(GltfImport, SparseAccessorsSubstituteValues) {
  test::TempDir dir;
  RigFile rig;
  // Positions: a dense base of zeros-but-one, with vertices 0 and 2 replaced by sparse values.
  const std::vector<glm::vec3> base = {{9, 9, 9}, {2, 1, 0}, {9, 9, 9}};
  const int pos = rig.b.add_vec3(base, true);
  const std::vector<std::uint16_t> idx = {0, 2};
  const std::vector<glm::vec3> values = {{2, 0, 0}, {1.5f, 1.5f, 0}};
  tinygltf::Accessor& a = rig.b.model.accessors[pos];
  a.sparse.isSparse = true;
  a.sparse.count = 2;
  a.sparse.indices.bufferView = rig.b.add_view(idx.data(), idx.size() * 2);
  a.sparse.indices.byteOffset = 0;
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  a.sparse.values.bufferView = rig.b.add_view(values.data(), values.size() * sizeof(glm::vec3));
  a.sparse.values.byteOffset = 0;
  rig.b.model.accessors[pos].minValues = {1.5, 0, 0};
  rig.b.model.accessors[pos].maxValues = {2, 1.5, 0};
  rig.b.model.meshes[0].primitives[0].attributes["POSITION"] = pos;
  const std::string path = (dir / "sparse.gltf").string();
  rig.b.write(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  expect_vec3(scene.meshes[0].positions[0], {2, 0, 0});
  expect_vec3(scene.meshes[0].positions[1], {2, 1, 0});
  expect_vec3(scene.meshes[0].positions[2], {1.5, 1.5, 0});
}

TEST(GltfImport, NodeMatrixIsUsed) {
  test::TempDir dir;
  RigFile rig;
  // Replace the root's TRS by the same transform as a matrix; the rest pose must agree.
  rig.b.model.nodes[0].translation.clear();
  rig.b.model.nodes[0].matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1};
  rig.b.model.animations.clear();
  const std::string path = (dir / "matrix.gltf").string();
  rig.b.write(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  ASSERT_TRUE(scene.nodes[0].rest.matrix.has_value());
  const auto v = cpu_pose_meshes(scene, rest_pose(scene)).at(0);
  expect_vec3(v.positions[1], {2, 1, 0});
}

TEST(GltfImport, MoreThanFourInfluencesFromSeveralSets) {
  test::TempDir dir;
  GltfBuilder b;
  std::vector<int> joints;
  for (int j = 0; j < 12; ++j) {
    joints.push_back(b.add_node("j" + std::to_string(j)));
    b.model.nodes.back().translation = {0, static_cast<double>(j), 0};
  }
  tinygltf::Skin skin;
  skin.joints = joints;
  b.model.skins.push_back(skin);
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3({{0, 0, 0}}, true);
  // 12 influences over three sets, weights 1..12 / 78 on joints 0..11.
  for (int set = 0; set < 3; ++set) {
    prim.attributes["JOINTS_" + std::to_string(set)] =
        b.add_joints_u8({{4 * set, 4 * set + 1, 4 * set + 2, 4 * set + 3}});
    glm::vec4 w;
    for (int c = 0; c < 4; ++c) w[c] = (4 * set + c + 1) / 78.0f;
    prim.attributes["WEIGHTS_" + std::to_string(set)] = b.add_vec4({w});
  }
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  const int node = b.add_node("mesh");
  b.model.nodes[node].mesh = 0;
  b.model.nodes[node].skin = 0;
  const std::string path = (dir / "twelve.gltf").string();
  b.write(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  EXPECT_EQ(scene.report.max_influences_in_file, 12);
  EXPECT_EQ(scene.report.dropped_influences, 4);
  EXPECT_EQ(scene.meshes[0].joints[0][0], 11);
  EXPECT_EQ(scene.meshes[0].joints[0][7], 4);
  // Skinned with the 8 largest (joints 4..11, weights 5..12), renormalized: y = sum w_j * j / sum
  // w_j.
  double num = 0, den = 0;
  for (int j = 4; j < 12; ++j) num += (j + 1) * j, den += j + 1;
  expect_vec3(cpu_pose_meshes(scene, rest_pose(scene))[0].positions[0], {0, num / den, 0}, 1e-5);
}

TEST(GltfImport, SeveralPrimitivesSkinsAndTheDefaultScene) {
  test::TempDir dir;
  GltfBuilder b;
  // Scene 0 holds a decoy; the default scene (1) holds two skinned meshes with separate skins.
  const int decoy = b.add_node("decoy");
  (void)decoy;
  b.model.scenes.emplace_back();
  b.model.defaultScene = 1;
  auto add_root = [&](const std::string& name) {
    tinygltf::Node n;
    n.name = name;
    b.model.nodes.push_back(n);
    const int index = static_cast<int>(b.model.nodes.size()) - 1;
    b.model.scenes[1].nodes.push_back(index);
    return index;
  };
  const int ja = add_root("joint_a");
  b.model.nodes[ja].translation = {0, 1, 0};
  const int jb = add_root("joint_b");
  b.model.nodes[jb].translation = {0, 0, 1};
  for (int j : {ja, jb}) {
    tinygltf::Skin skin;
    skin.joints = {j};
    b.model.skins.push_back(skin);
  }
  auto primitive = [&](glm::vec3 p) {
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = b.add_vec3({p, p, p}, true);
    prim.attributes["JOINTS_0"] = b.add_joints_u8({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}});
    prim.attributes["WEIGHTS_0"] = b.add_vec4({{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}});
    return prim;
  };
  tinygltf::Mesh two;
  two.name = "two";
  two.primitives = {primitive({1, 0, 0}), primitive({2, 0, 0})};
  two.primitives[1].targets.push_back(
      {{"POSITION", two.primitives[1].attributes["POSITION"]}});  // a morph target
  tinygltf::Mesh one;
  one.name = "one";
  one.primitives = {primitive({3, 0, 0})};
  b.model.meshes = {two, one};
  const int na = add_root("mesh_a");
  b.model.nodes[na].mesh = 0;
  b.model.nodes[na].skin = 0;
  const int nb = add_root("mesh_b");
  b.model.nodes[nb].mesh = 1;
  b.model.nodes[nb].skin = 1;
  const std::string path = (dir / "multi.gltf").string();
  b.write(path);
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  EXPECT_EQ(scene.nodes.size(), 4u);  // the decoy in scene 0 is not imported
  ASSERT_EQ(scene.meshes.size(), 3u);
  EXPECT_EQ(scene.meshes[0].name, "two/0");
  EXPECT_EQ(scene.meshes[1].name, "two/1");
  EXPECT_EQ(scene.meshes[2].name, "one");
  EXPECT_EQ(scene.skins.size(), 2u);
  EXPECT_EQ(scene.meshes[2].skin, 1);
  const auto v = cpu_pose_meshes(scene, rest_pose(scene));
  expect_vec3(v[0].positions[0], {1, 1, 0});
  expect_vec3(v[1].positions[0], {2, 1, 0});
  expect_vec3(v[2].positions[0], {3, 0, 1});
  // The morph target is read (its deltas equal the positions), at weight 0: no effect.
  ASSERT_EQ(scene.meshes[1].targets.size(), 1u);
  EXPECT_EQ(scene.meshes[1].targets[0].position_deltas[0], glm::vec3(2, 0, 0));
  EXPECT_TRUE(diagnostics.warnings.empty());
}

TEST(GltfImport, BaseColourTexturesStayEncodedAndMissingOnesWarn) {
  test::TempDir dir;
  RigFile rig;
  tinygltf::Material material;
  material.pbrMetallicRoughness.baseColorFactor = {0.5, 0.25, 1.0, 1.0};
  material.pbrMetallicRoughness.baseColorTexture.index = 0;
  rig.b.model.materials.push_back(material);
  rig.b.model.meshes[0].primitives[0].material = 0;
  tinygltf::Texture texture;
  texture.source = 0;
  rig.b.model.textures.push_back(texture);
  tinygltf::Image image;
  image.uri = "skin.png";
  rig.b.model.images.push_back(image);
  const std::string path = (dir / "textured.gltf").string();
  rig.b.write(path, /*binary=*/false, /*embed_images=*/false);  // the image stays an external file

  {
    Diagnostics diagnostics;  // the image file is absent: a warning, and the factor alone
    const Scene scene = import_gltf(path, diagnostics);
    ASSERT_EQ(scene.images.size(), 1u);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_TRUE(scene.images[0].encoded.empty());
    EXPECT_EQ(scene.images[0].uri, "skin.png");
    EXPECT_EQ(scene.meshes[0].material.base_color_texture, 0);
    EXPECT_EQ(scene.meshes[0].material.base_color_factor, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
    ASSERT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_NE(diagnostics.warnings[0].find("skin.png"), std::string::npos)
        << diagnostics.warnings[0];
  }
  const std::string bytes = "\x89PNG not really decoded here";
  std::ofstream(dir / "skin.png", std::ios::binary) << bytes;
  Diagnostics diagnostics;
  const Scene scene = import_gltf(path, diagnostics);
  EXPECT_TRUE(diagnostics.warnings.empty());
  EXPECT_EQ(std::string(scene.images[0].encoded.begin(), scene.images[0].encoded.end()), bytes);
}

}  // namespace
}  // namespace skinbake
