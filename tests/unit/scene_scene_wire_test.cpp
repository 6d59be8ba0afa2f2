// The scene byte encoding (scene/scene_wire.h): a real scene survives the round trip field for
// field, and a cut or corrupted stream is an error, not garbage.
#include "scene/scene_wire.h"

#include <gtest/gtest.h>

#include "anim/sampler.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/morph_assets.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

TEST(SceneWire, RoundTripKeepsEverything) {
  test::TempDir dir;
  test::write_morph_skin(dir / "rig.gltf");
  Diagnostics diagnostics;
  Scene scene = load_scene((dir / "rig.gltf").string(), diagnostics);
  scene.images.push_back(TextureImage{"img", "a.png", "image/png", {1, 2, 3}});
  scene.cameras.push_back(SceneCamera{0, 40.0f});
  scene.report.errors = {"e1"};
  scene.report.elementwise_matrix_joints = {"j"};
  scene.nodes[1].rest.matrix = glm::dmat4(2.0);
  std::string bytes;
  encode_scene(scene, {"w1", "w2"}, bytes);
  Scene back;
  std::vector<std::string> warnings;
  decode_scene(bytes, back, warnings);
  EXPECT_EQ(warnings, (std::vector<std::string>{"w1", "w2"}));
  EXPECT_EQ(back.source, scene.source);
  ASSERT_EQ(back.nodes.size(), scene.nodes.size());
  EXPECT_EQ(back.nodes[1].rest.matrix, scene.nodes[1].rest.matrix);
  EXPECT_EQ(back.nodes[1].children, scene.nodes[1].children);
  EXPECT_EQ(back.skins[0].inverse_bind, scene.skins[0].inverse_bind);
  EXPECT_EQ(back.meshes[0].positions, scene.meshes[0].positions);
  EXPECT_EQ(back.meshes[0].joints, scene.meshes[0].joints);
  EXPECT_EQ(back.meshes[0].targets[0].position_deltas, scene.meshes[0].targets[0].position_deltas);
  EXPECT_EQ(back.clips[0].channels.size(), scene.clips[0].channels.size());
  EXPECT_EQ(back.clips[0].channels[0].weights, scene.clips[0].channels[0].weights);
  EXPECT_EQ(back.images[0].encoded, scene.images[0].encoded);
  EXPECT_EQ(back.cameras[0].yfov_degrees, 40.0f);
  EXPECT_EQ(back.report.errors, scene.report.errors);
  EXPECT_EQ(back.report.elementwise_matrix_joints, scene.report.elementwise_matrix_joints);
  // The same skinned result at a pose of the clip.
  const auto a = cpu_pose_meshes(scene, sample_clip(scene, scene.clips[0], 0.5));
  const auto b = cpu_pose_meshes(back, sample_clip(back, back.clips[0], 0.5));
  EXPECT_EQ(a[0].positions, b[0].positions);
}

TEST(SceneWire, CutOrCorruptStreamsAreErrors) {
  test::TempDir dir;
  test::write_morph_skin(dir / "rig.gltf");
  Diagnostics diagnostics;
  const Scene scene = load_scene((dir / "rig.gltf").string(), diagnostics);
  std::string bytes;
  encode_scene(scene, {}, bytes);
  Scene back;
  std::vector<std::string> warnings;
  EXPECT_THROW(decode_scene(bytes.substr(0, bytes.size() / 2), back, warnings), std::runtime_error);
  std::string huge = bytes;
  huge[0] = '\xff', huge[7] = '\x7f';  // the source string's length: larger than the stream
  EXPECT_THROW(decode_scene(huge, back, warnings), std::runtime_error);
  EXPECT_THROW(decode_scene(bytes + "x", back, warnings), std::runtime_error);
}

}  // namespace
}  // namespace skinbake
