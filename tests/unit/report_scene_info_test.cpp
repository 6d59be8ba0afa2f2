#include "report/scene_info.h"

#include <gtest/gtest.h>

namespace skinbake {
namespace {

Scene small_scene() {
  Scene scene;
  scene.source = "small.glb";
  scene.nodes.resize(3);
  scene.nodes[0].name = "hips";
  scene.nodes[0].children = {1};
  scene.nodes[1].name = "spine";
  scene.nodes[1].parent = 0;
  scene.nodes[2].name = "unused_tip";
  scene.nodes[2].parent = 1;
  scene.nodes[1].children = {2};
  Skin skin;
  skin.name = "rig";
  skin.joints = {0, 1, 2};
  skin.inverse_bind.assign(3, glm::mat4(1.0f));
  skin.skeleton_root = 0;
  scene.skins.push_back(skin);
  Mesh mesh;
  mesh.name = "body";
  mesh.skin = 0;
  mesh.positions.resize(2);
  mesh.indices = {0, 1, 1};
  mesh.joints = {{0, 1, 0, 1, 0, 1}, {1}};
  mesh.weights = {{0.2f, 0.2f, 0.2f, 0.2f, 0.1f, 0.05f},
                  {0.5f}};  // 6 influences; sums 0.95 and 0.5
  scene.meshes.push_back(mesh);
  Clip clip;
  clip.name = "walk";
  clip.duration = 1.0f;
  Channel c;
  c.node = 1;
  c.interpolation = Interpolation::kStep;
  c.times = {0.0f, 1.0f};
  c.values = {glm::vec4(0.0f), glm::vec4(1.0f)};
  clip.channels.push_back(c);
  scene.clips.push_back(clip);
  return scene;
}

TEST(SceneInfo, JsonHoldsTheDocumentedFields) {
  const nlohmann::json info =
      scene_info(small_scene(), Diagnostics{}, FrameSelection{0, frame_range(1.0, 24.0, "")});
  EXPECT_EQ(info["schema"], "skinbake-info/1");
  EXPECT_EQ(info["vertices"], 2);
  EXPECT_EQ(info["triangles"], 1);
  const auto& mesh = info["meshes"][0];
  EXPECT_EQ(mesh["max_influences"], 6);
  EXPECT_DOUBLE_EQ(mesh["mean_influences"].get<double>(), 3.5);
  EXPECT_EQ(mesh["weights_not_normalized"], 2);
  const auto& joints = info["skins"][0]["joints"];
  ASSERT_EQ(joints.size(), 3u);
  EXPECT_EQ(joints[1]["name"], "spine");
  EXPECT_EQ(joints[1]["parent"], 0);
  EXPECT_EQ(joints[0]["parent"], -1);
  EXPECT_EQ(joints[2]["used"], false);
  const auto& clip = info["clips"][0];
  EXPECT_EQ(clip["name"], "walk");
  EXPECT_EQ(clip["keys"], 2);
  EXPECT_EQ(clip["interpolations"], nlohmann::json::array({"STEP"}));
  EXPECT_EQ(clip["frames"]["last"], 24);
  EXPECT_EQ(info["selection"]["count"], 25);
  EXPECT_EQ(info["selection"]["clip_name"], "walk");
  // Warnings: weights not normalized, more than 4 influences, a joint that skins nothing.
  const std::string warnings = info["warnings"].dump();
  EXPECT_NE(warnings.find("do not sum to 1"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("up to 6 influences"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("unused_tip"), std::string::npos) << warnings;
}

TEST(SceneInfo, TextShowsTheJointTreeAndWarnings) {
  const std::string text = format_scene_info(
      scene_info(small_scene(), Diagnostics{}, FrameSelection{0, frame_range(1.0, 30.0, "")}));
  EXPECT_NE(text.find("[0] hips\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  [1] spine\n"), std::string::npos) << text;
  EXPECT_NE(text.find("[2] unused_tip  (skins no vertex)"), std::string::npos) << text;
  EXPECT_NE(text.find("'walk': 1 s, 1 channels, 2 keys, STEP; frames 0-30 at 30 fps"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Warnings:"), std::string::npos) << text;
  EXPECT_NE(
      text.find("Frames to step: clip 0 'walk', frames 0-30 (31 frames at 30 fps, t = 0 .. 1 s)"),
      std::string::npos)
      << text;
}

}  // namespace
}  // namespace skinbake
