// `skinbake bake --format usda` read back with the real OpenUSD library (PyPI's usd-core, which
// scripts/setup.sh installs into a test-only venv): tests/e2e/usd_read_back.py checks the stage
// metadata, one Mesh per cache mesh in cache order, and points, extent and normals at every time
// code against the PC2 and NPY bakes of the same frames, float for float.
#include <filesystem>

#include <gtest/gtest.h>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

const std::filesystem::path kVenvPython = std::filesystem::path(SKINBAKE_TEST_VENV) / "bin/python";
const std::filesystem::path kReadBack = test::source_dir() / "tests/e2e/usd_read_back.py";

#define SKIP_WITHOUT_USD()                                              \
  if (!std::filesystem::exists(kVenvPython))                            \
  GTEST_SKIP() << "usd-core is not installed in " << SKINBAKE_TEST_VENV \
               << " (scripts/setup.sh installs it; SKINBAKE_TEST_VENV names another venv)"

// Bakes `asset` to USD, PC2 and (with normals) NPY, and reads the USD back against them.
void expect_usd_equals_pc2(const std::filesystem::path& asset, const std::string& frames,
                           bool normals) {
  SCOPED_TRACE(asset.string());
  test::TempDir dir;
  const std::string stem = asset.stem().string();
  std::vector<std::string> common = {"--frames", frames, "--quiet", "--fps", "24"};
  if (normals) common.push_back("--normals");
  for (const char* ext : {"usda", "pc2", "npy"}) {
    std::vector<std::string> args = {"bake", asset.string(), (dir / (stem + "." + ext)).string()};
    args.insert(args.end(), common.begin(), common.end());
    const auto r = run_skinbake(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::vector<std::string> check = {kVenvPython.string(), kReadBack.string(),
                                    (dir / (stem + ".usda")).string(),
                                    (dir / (stem + ".pc2")).string(), "24"};
  if (normals) check.push_back((dir / (stem + "_normals.npy")).string());
  const auto r = test::run_command(check);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("\nok\n"), std::string::npos) << r.out << r.err;
}

TEST(CliUsd, TheExampleReadsBackInOpenUsdEqualToItsPc2WithNormals) {
  SKIP_WITHOUT_USD();
  expect_usd_equals_pc2(test::source_dir() / "examples/tube/tube.gltf", "3-20", true);
}

TEST(CliUsd, SharedAssetsWithManyMeshesAndColladaReadBackEqualToTheirPc2) {
  SKIP_WITHOUT_USD();
  SKIP_WITHOUT_SHARED_ASSETS();
  // BrainStem: 59 meshes, most of them named alike (prim names are made unique); CesiumMan
  // through Assimp's COLLADA importer.
  expect_usd_equals_pc2(test::shared_assets() / "gltf/BrainStem/BrainStem.glb", "0-5", false);
  expect_usd_equals_pc2(test::shared_assets() / "collada/CesiumMan/CesiumMan.dae", "0-5", true);
}

TEST(CliUsd, PrimNamesAreValidAndUniqueAndTheStageSaysItsFrameRange) {
  test::TempDir dir;
  const auto out = dir / "tube.usda";
  ASSERT_EQ(run_skinbake({"bake", (test::source_dir() / "examples/tube/tube.gltf").string(),
                          out.string(), "--frames", "7-9", "--quiet"})
                .exit_code,
            0);
  const std::string text = test::read_file(out);
  EXPECT_EQ(text.rfind("#usda 1.0\n", 0), 0u);
  for (const char* line : {"startTimeCode = 7\n", "endTimeCode = 9\n", "timeCodesPerSecond = 30\n",
                           "upAxis = \"Y\"\n", "def Mesh \"tube\"\n", "            9: [("})
    EXPECT_NE(text.find(line), std::string::npos) << line;
  EXPECT_EQ(text.find("            6: "), std::string::npos);
}

}  // namespace
}  // namespace skinbake
