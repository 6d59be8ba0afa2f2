// `skinbake info` driven through the real binary: output, JSON schema against counts read from
// the files themselves, and exit codes for bad usage and bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/broken_assets.h"
#include "support/gltf_json.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

size_t line_count(const std::string& text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

TEST(CliInfo, DescribesTheExample) {
  const auto r = run_skinbake({"info", (test::source_dir() / "examples/tube/tube.gltf").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("2112 vertices"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[4] tip"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'wave': 2 s"), std::string::npos) << r.out;
}

TEST(CliInfo, DescribesTheHandWrittenColladaRig) {
  const auto r = run_skinbake({"info", "--json", test::collada_rig().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["format"], "COLLADA");
  ASSERT_EQ(info["skins"].size(), 1u);
  const auto& joints = info["skins"][0]["joints"];
  ASSERT_EQ(joints.size(), 3u);
  EXPECT_EQ(joints[0]["name"], "root");
  EXPECT_EQ(joints[0]["used"], false);  // skins nothing, parents the others
  EXPECT_EQ(joints[2]["parent"], 1);
  EXPECT_EQ(info["clips"].size(), 1u);
  EXPECT_EQ(info["matrix_tracks"]["count"], 2);
}

TEST(CliInfo, JsonMatchesCountsReadFromEverySharedAsset) {
  SKIP_WITHOUT_SHARED_ASSETS();
  for (const auto& file : test::gltf_files_under(test::shared_assets() / "gltf")) {
    SCOPED_TRACE(file.string());
    const auto r = run_skinbake({"info", "--json", file.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json info = nlohmann::json::parse(r.out);
    const test::GltfCounts counts = test::count_gltf(test::read_gltf_json(file));
    EXPECT_EQ(info["vertices"].get<size_t>(), counts.vertices);
    EXPECT_EQ(info["meshes"].size(), counts.primitives);
    ASSERT_EQ(info["skins"].size(), counts.skin_joints.size());
    for (size_t s = 0; s < counts.skin_joints.size(); ++s) {
      EXPECT_EQ(info["skins"][s]["joints"].size(), counts.skin_joints[s]);
      for (const auto& joint : info["skins"][s]["joints"]) {
        EXPECT_TRUE(joint.contains("index") && joint.contains("name") && joint.contains("parent"));
        EXPECT_LT(joint["parent"].get<int>(), static_cast<int>(counts.skin_joints[s]));
      }
    }
    EXPECT_EQ(info["clips"].size(), counts.animations);
    for (const auto& clip : info["clips"])
      EXPECT_TRUE(clip.contains("name") && clip.contains("duration"));
    // Cache order: meshes tile the vertex range without gaps.
    size_t next = 0;
    for (const auto& mesh : info["meshes"]) {
      EXPECT_EQ(mesh["first_vertex"].get<size_t>(), next);
      next += mesh["vertices"].get<size_t>();
    }
  }
}

TEST(CliInfo, SharedCesiumManWarnsAboutWeights) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const auto r =
      run_skinbake({"info", (test::shared_assets() / "gltf/CesiumMan/CesiumMan.gltf").string()});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("210 vertices have weights that do not sum to 1"), std::string::npos)
      << r.out;
}

class CliBadInput : public testing::TestWithParam<test::BrokenAsset> {};

TEST_P(CliBadInput, ExitsTwoWithOneLineNamingTheFile) {
  const test::BrokenAsset& asset = GetParam();
  test::TempDir dir;
  const std::string path = (dir / asset.file).string();
  asset.write(path);
  for (bool json : {false, true}) {
    const auto r = json ? run_skinbake({"info", "--json", path}) : run_skinbake({"info", path});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(line_count(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("skinbake: error: " + path, 0), 0u) << r.err;
    EXPECT_NE(r.err.find(asset.expect), std::string::npos) << r.err;
    if (json && !r.out.empty()) {  // the lenient report of a data problem stays valid JSON
      EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, CliBadInput, testing::ValuesIn(test::broken_assets()),
                         [](const auto& info) { return info.param.name; });

TEST(CliUsage, BadUsageExitsTwo) {
  EXPECT_EQ(run_skinbake({}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"info"}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"info", "a.gltf", "--no-such-flag"}).exit_code, 2);
  const auto fps = run_skinbake(
      {"info", (test::source_dir() / "examples/tube/tube.gltf").string(), "--fps", "0"});
  EXPECT_EQ(fps.exit_code, 2);
  EXPECT_NE(fps.err.find("--fps"), std::string::npos) << fps.err;
}

TEST(CliInfo, FrameOptionsSelectClipAndFrames) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string fox = (test::shared_assets() / "gltf/Fox/Fox.glb").string();
  auto r = run_skinbake({"info", "--json", fox, "--clip", "Walk", "--fps", "24"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json sel = nlohmann::json::parse(r.out)["selection"];
  EXPECT_EQ(sel["clip"], 1);
  EXPECT_EQ(sel["last"], 17);  // Walk lasts 0.7083 s: 17.0 frames at 24 fps, the last one included
  r = run_skinbake({"info", "--json", fox, "--clip", "2", "--frames", "5-9"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  sel = nlohmann::json::parse(r.out)["selection"];
  EXPECT_EQ(sel["clip_name"], "Run");
  EXPECT_EQ(sel["count"], 5);
  EXPECT_DOUBLE_EQ(sel["first_time"].get<double>(), 5.0 / 30.0);
  r = run_skinbake({"info", fox, "--clip", "Dance"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no clip 'Dance' (clips: 0 'Survey', 1 'Walk', 2 'Run')"), std::string::npos)
      << r.err;
  EXPECT_EQ(run_skinbake({"info", fox, "--frames", "9-5"}).exit_code, 2);
}

TEST(CliUsage, HelpAndVersionExitZero) {
  const auto help = run_skinbake({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("info"), std::string::npos);
  const auto version = run_skinbake({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("0."), std::string::npos) << version.out;
}

}  // namespace
}  // namespace skinbake
