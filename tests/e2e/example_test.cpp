// The bundled example is what its generator makes, byte for byte, and it animates.

#include <gtest/gtest.h>

#include "anim/sampler.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

const std::filesystem::path kTube = test::source_dir() / "examples/tube/tube.gltf";

TEST(Example, RegeneratesByteForByte) {
  test::TempDir dir;
  const auto r = test::run_command({test::make_tube_binary(), (dir / "tube.gltf").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(test::read_file(dir / "tube.gltf") == test::read_file(kTube))
      << "examples/tube/tube.gltf is stale: run examples/regenerate.sh";
}

TEST(Example, IsASkinnedTubeThatBends) {
  Diagnostics diagnostics;
  const Scene scene = load_scene(kTube.string(), diagnostics);
  EXPECT_TRUE(diagnostics.warnings.empty());
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].positions.size(), 2112u);
  EXPECT_FALSE(scene.meshes[0].colors.empty());
  ASSERT_EQ(scene.skins.size(), 1u);
  EXPECT_EQ(scene.skins[0].joints.size(), 5u);
  ASSERT_EQ(scene.clips.size(), 1u);
  EXPECT_FLOAT_EQ(scene.clips[0].duration, 2.0f);
  // The tip ring moves sideways over the wave, and the wave loops (t = 0 and t = 2 agree).
  const auto at = [&](double t) {
    return cpu_pose_meshes(scene, sample_clip(scene, scene.clips[0], t))[0].positions;
  };
  const auto p0 = at(0.0), p1 = at(0.5), p2 = at(2.0);
  const size_t tip = p0.size() - 1;
  EXPECT_GT(glm::length(p1[tip] - p0[tip]), 0.1f);
  EXPECT_LT(glm::length(p2[tip] - p0[tip]), 1e-4f);
}

}  // namespace
}  // namespace skinbake
