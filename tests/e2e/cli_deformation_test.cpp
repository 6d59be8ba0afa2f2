// Morph targets, dual-quaternion skinning and `info`'s morph listing through the real binary:
// caches read back and compared with values computed by hand or with the CPU reference.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "anim/frame_range.h"
#include "anim/sampler.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/image_read.h"
#include "support/morph_assets.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"
#include "support/weights_rig.h"

namespace skinbake {
namespace {

using test::run_skinbake;

// Frames of a PC2 file (32-byte header, then frames x points x vec3).
std::vector<std::vector<glm::vec3>> read_pc2_frames(const std::filesystem::path& path) {
  const std::string bytes = test::read_file(path);
  int points = 0, samples = 0;
  std::memcpy(&points, bytes.data() + 16, 4);
  std::memcpy(&samples, bytes.data() + 28, 4);
  EXPECT_EQ(bytes.size(), 32 + size_t(points) * samples * 12);
  std::vector<std::vector<glm::vec3>> frames(samples, std::vector<glm::vec3>(points));
  for (int f = 0; f < samples; ++f)
    std::memcpy(static_cast<void*>(frames[f].data()), bytes.data() + 32 + size_t(f) * points * 12,
                size_t(points) * 12);
  return frames;
}

TEST(CliMorph, MorphOnlyRigidMeshBakesMovingFrames) {
  test::TempDir dir;
  const auto asset = dir / "triangle.gltf";
  test::write_morph_triangle(asset, "LINEAR");
  // Without --include-rigid there is nothing to bake (the mesh is rigid).
  EXPECT_EQ(run_skinbake({"bake", asset.string(), (dir / "none.pc2").string()}).exit_code, 2);
  for (const char* skinner : {"gpu", "cpu"}) {
    SCOPED_TRACE(skinner);
    const auto out = dir / fmt::format("triangle_{}.pc2", skinner);
    const auto r = run_skinbake(
        {"bake", asset.string(), out.string(), "--include-rigid", "--skinner", skinner});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto frames = read_pc2_frames(out);
    ASSERT_EQ(frames.size(), 61u);  // the 2 s weights clip at 30 fps
    // Frame 15 (t = 0.5): weights (0.5, 0.25) -> v0 (0.25, 0, 1.5) (skin_morph_test.cpp).
    EXPECT_NEAR(glm::distance(frames[15][0], glm::vec3(0.25f, 0, 1.5f)), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::distance(frames[30][0], glm::vec3(0.5f, 0, 2.0f)), 0.0f, 1e-6f);
    int moving = 0;
    for (size_t f = 1; f < frames.size(); ++f) moving += frames[f] != frames[f - 1];
    EXPECT_EQ(moving, 60);
  }
}

TEST(CliMorph, InfoListsTargetsNamesAndAnimation) {
  test::TempDir dir;
  const auto asset = dir / "triangle.gltf";
  test::write_morph_triangle(asset, "LINEAR");
  const auto r = run_skinbake({"info", asset.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("not supported"), std::string::npos) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  const auto& targets = info["meshes"][0]["morph_targets"];
  ASSERT_EQ(targets.size(), 2u);
  EXPECT_EQ(targets[0]["name"], "A");
  EXPECT_EQ(targets[1]["name"], "B");
  EXPECT_EQ(targets[0]["animated"], true);
  EXPECT_EQ(targets[0]["rest_weight"], 0.5);
  EXPECT_EQ(info["clips"][0]["duration"], 2.0);
  const auto text = run_skinbake({"info", asset.string()});
  EXPECT_NE(text.out.find("2 morph targets, 2 animated: A (animated), B (animated)"),
            std::string::npos)
      << text.out;
}

TEST(CliMorph, RenderSeesTheMorphedVertices) {
  // The weights clip moves the triangle; a fixed camera sees different frames.
  test::TempDir dir;
  const auto asset = dir / "triangle.gltf";
  test::write_morph_triangle(asset, "LINEAR");
  const auto r = run_skinbake({"render", asset.string(), (dir / "frames").string(), "--size",
                               "64x64", "--frames", "0-30", "--camera", "front", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(test::read_file(dir / "frames/frame_0000.png"),
            test::read_file(dir / "frames/frame_0030.png"));
}

// RobotExpressive (CC0): 14 clips; skinned body, rigid face meshes with morph targets under
// joints. Every clip bakes with --include-rigid, and the GPU cache equals the CPU cache.
TEST(CliMorph, RobotExpressiveEveryClipBakesWithGpuEqualToCpu) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string asset =
      (test::shared_assets() / "gltf/RobotExpressive/RobotExpressive.glb").string();
  Diagnostics diagnostics;
  const Scene scene = load_scene(asset, diagnostics);
  ASSERT_EQ(scene.clips.size(), 14u);
  test::TempDir dir;
  for (size_t c = 0; c < scene.clips.size(); ++c) {
    SCOPED_TRACE(scene.clips[c].name);
    std::vector<std::vector<glm::vec3>> caches[2];
    for (int s = 0; s < 2; ++s) {
      const auto out = dir / fmt::format("robot_{}_{}.pc2", c, s);
      const auto r = run_skinbake({"bake", asset, out.string(), "--include-rigid", "--clip",
                                   std::to_string(c), "--skinner", s ? "cpu" : "gpu", "--quiet"});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      caches[s] = read_pc2_frames(out);
    }
    ASSERT_EQ(caches[0].size(), caches[1].size());
    ASSERT_GT(caches[0].size(), 1u);
    double worst = 0.0;
    for (size_t f = 0; f < caches[0].size(); ++f) {
      glm::vec3 lo(1e30f), hi(-1e30f);
      for (const glm::vec3& p : caches[1][f]) lo = glm::min(lo, p), hi = glm::max(hi, p);
      for (size_t v = 0; v < caches[0][f].size(); ++v)
        worst = std::max(
            worst, double(glm::distance(caches[0][f][v], caches[1][f][v]) / glm::distance(lo, hi)));
    }
    EXPECT_LE(worst, 1e-5);
    ASSERT_EQ(caches[0][0].size(), 7214u);  // every mesh, rigid ones included
  }
}

TEST(CliSkinning, DualQuaternionBakeMatchesTheReferenceAndIsRecorded) {
  const std::string tube = (test::source_dir() / "examples/tube/tube.gltf").string();
  test::TempDir dir;
  for (const char* skinner : {"gpu", "cpu"}) {
    SCOPED_TRACE(skinner);
    const auto out = dir / fmt::format("tube_{}.pc2", skinner);
    const auto r = run_skinbake(
        {"bake", tube, out.string(), "--skinning", "dq", "--skinner", skinner, "--frames", "0-20"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json manifest = nlohmann::json::parse(test::read_file(out.string() + ".json"));
    EXPECT_EQ(manifest["skinning"], "dq");
    Diagnostics diagnostics;
    const Scene scene = load_scene(tube, diagnostics);
    const auto frames = read_pc2_frames(out);
    double worst = 0.0;
    for (int f = 0; f <= 20; ++f) {
      const auto posed = cpu_pose_meshes(scene, sample_clip(scene, scene.clips[0], f / 30.0),
                                         SkinningMethod::kDualQuaternion);
      for (size_t v = 0; v < posed[0].positions.size(); ++v)
        worst = std::max(worst, double(glm::distance(posed[0].positions[v], frames[f][v])));
    }
    EXPECT_LE(worst, 1e-5);
  }
  const auto linear = run_skinbake({"bake", tube, (dir / "linear.pc2").string(), "--frames", "10"});
  ASSERT_EQ(linear.exit_code, 0) << linear.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir / "linear.pc2.json"))["skinning"], "linear");
  // The bent frames differ between the methods.
  EXPECT_NE(read_pc2_frames(dir / "linear.pc2")[0], read_pc2_frames(dir / "tube_cpu.pc2")[10]);

  const auto bad = run_skinbake({"bake", tube, (dir / "bad.pc2").string(), "--skinning", "cubic"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--skinning must be linear or dq"), std::string::npos) << bad.err;
  const auto render = run_skinbake({"render", tube, (dir / "dq").string(), "--size", "32x32",
                                    "--frames", "0", "--skinning", "dq", "--quiet"});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir / "dq/manifest.json"))["skinning"], "dq");
}

// A flat ribbon along x whose right half is twisted 170 degrees about x at rest, the middle
// blending both joints: linear blending collapses the middle onto the axis, dual quaternions
// keep its width, turned 85 degrees, so that seen from the front only dual quaternions draw
// above the axis. The render must draw what its own skinning method gives, everywhere: the
// rectangle outside which a frame is background (render/screen_rect.h) once came from linearly
// blended vertices whatever --skinning said, and cut that part away.
TEST(CliSkinning, DualQuaternionRenderDrawsWhatLinearBlendingCollapses) {
  test::TempDir dir;
  std::vector<glm::vec3> positions;
  std::vector<glm::u8vec4> joints;
  std::vector<glm::vec4> weights;
  std::vector<std::uint32_t> indices;
  for (int column = 0; column <= 8; ++column) {
    const float x = -2.0f + 0.5f * static_cast<float>(column);
    const float w = std::clamp((x + 1.0f) / 2.0f, 0.0f, 1.0f);  // the child's weight
    for (float z : {-1.0f, 1.0f}) {
      positions.emplace_back(x, 0.0f, z);
      joints.emplace_back(0, 1, 0, 0);
      weights.emplace_back(1.0f - w, w, 0.0f, 0.0f);
    }
    if (column == 0) continue;
    const auto a = static_cast<std::uint32_t>(2 * column - 2);
    indices.insert(indices.end(), {a, a + 1, a + 2, a + 1, a + 3, a + 2});
  }
  const double half = glm::radians(85.0);
  const std::string ribbon =
      test::write_two_joint_mesh(dir / "ribbon.gltf", "ribbon", positions, joints, weights, indices,
                                 {std::sin(half), 0.0, 0.0, std::cos(half)});
  auto alpha_above_axis = [&](const char* method) {
    const std::filesystem::path out = dir / method;
    const auto r =
        run_skinbake({"render", ribbon, out.string(), "--size", "64x64", "--camera", "front",
                      "--background", "transparent", "--skinning", method, "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const glm::ivec2 p = test::manifest_pixel(out, 64, 64, {0.0, 0.6, 0.0});
    return test::read_image(out / "frame_0000.png").at(p.x, p.y, 3);
  };
  EXPECT_GT(alpha_above_axis("dq"), 0.5f);
  EXPECT_EQ(alpha_above_axis("linear"), 0.0f);
}

}  // namespace
}  // namespace skinbake
