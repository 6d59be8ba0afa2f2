// Malformed glTF input: every case is an InputError whose one-line message names the file and
// the problem; none may crash or read out of bounds (the suite is also run under ASan).
#include <gtest/gtest.h>

#include "core/error.h"
#include "import/load_scene.h"
#include "support/broken_assets.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

class GltfBadInput : public testing::TestWithParam<test::BrokenAsset> {};

TEST_P(GltfBadInput, IsAOneLineInputErrorNamingFileAndProblem) {
  const test::BrokenAsset& asset = GetParam();
  test::TempDir dir;
  const std::string path = (dir / asset.file).string();
  asset.write(path);
  Diagnostics diagnostics;
  try {
    load_scene(path, diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(asset.expect), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, GltfBadInput, testing::ValuesIn(test::broken_assets()),
                         [](const auto& info) { return info.param.name; });

TEST(GltfBadInputLenient, DataProblemsAreCollectedNotThrown) {
  test::TempDir dir;
  for (const auto& asset : test::broken_assets()) {
    if (asset.name != "NanWeights" && asset.name != "JointIndexPastTheSkin") continue;
    const std::string path = (dir / asset.file).string();
    asset.write(path);
    Diagnostics diagnostics;
    const Scene scene = load_scene(path, diagnostics, LoadOptions{.strict = false});
    ASSERT_EQ(scene.report.errors.size(), 1u) << asset.name;
    EXPECT_NE(scene.report.errors[0].find(asset.expect), std::string::npos)
        << scene.report.errors[0];
  }
}

TEST(GltfValidRig, LoadsCleanly) {
  test::TempDir dir;
  for (bool binary : {false, true}) {
    const std::string path = (dir / (binary ? "rig.glb" : "rig.gltf")).string();
    test::write_valid_rig(path, binary);
    Diagnostics diagnostics;
    const Scene scene = load_scene(path, diagnostics);
    EXPECT_EQ(scene.meshes.size(), 1u);
    EXPECT_TRUE(scene.report.errors.empty());
  }
}

}  // namespace
}  // namespace skinbake
