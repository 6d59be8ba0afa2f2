// render --cameras through the real binary: a 3-camera run skins each frame once and writes, per
// camera, byte for byte what a run with that camera alone writes; bad camera files are exit 2.
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

const char* const kRig = R"({"cameras": [
  {"name": "front", "view": "front"},
  {"name": "quarter", "view": "three-quarter", "fov": 30},
  {"name": "high", "position": [2.5, 3, 4], "target": [0, 1, 0], "up": [0, 1, 0]}
]})";

test::CommandResult render(const fs::path& out, std::vector<std::string> extra) {
  std::vector<std::string> args = {"render",   kTube, out.string(), "--size",      "96x72",
                                   "--frames", "0-9", "--passes",   "depth,joint", "--annotations"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_skinbake(args);
}

// Every file under `dir`, relative to it.
std::set<fs::path> files_under(const fs::path& dir) {
  std::set<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), dir));
  return files;
}

TEST(CliCameras, ThreeCamerasSkinEachFrameOnceAndEqualThreeSingleRuns) {
  test::TempDir dir;
  test::write_file(dir / "rig.json", kRig);
  const auto rig = render(dir / "rig", {"--cameras", (dir / "rig.json").string(), "--verbose",
                                        "--coco", (dir / "coco.json").string()});
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  // Counted by the renderer: one GPU skinning pass per frame, for all three cameras.
  EXPECT_NE(rig.err.find("10 GPU skinning passes for 10 frames drawn"), std::string::npos)
      << rig.err;
  EXPECT_NE(rig.out.find("10 frames rendered from 3 cameras (10 skinning passes)"),
            std::string::npos)
      << rig.out;

  // The same cameras one at a time: two through --camera, the look-at through a one-camera file.
  const auto front = render(dir / "front", {"--camera", "front", "--verbose"});
  ASSERT_EQ(front.exit_code, 0) << front.err;
  EXPECT_NE(front.err.find("10 GPU skinning passes for 10 frames drawn"), std::string::npos);
  ASSERT_EQ(render(dir / "quarter", {"--camera", "three-quarter", "--fov", "30"}).exit_code, 0);
  const json high = {{"cameras", json::array({json::parse(kRig)["cameras"][2]})}};
  test::write_file(dir / "high.json", high.dump());
  ASSERT_EQ(render(dir / "high_run", {"--cameras", (dir / "high.json").string()}).exit_code, 0);
  const std::map<std::string, fs::path> single = {
      {"front", dir / "front"}, {"quarter", dir / "quarter"}, {"high", dir / "high_run/high"}};
  for (const auto& [name, alone] : single) {
    const std::set<fs::path> files = files_under(dir / "rig" / name);
    EXPECT_EQ(files, files_under(alone)) << name;
    EXPECT_EQ(files.size(), 10u * 3 + 10 + 2) << name;  // frame, depth, joint; labels; palette
    for (const fs::path& file : files) {
      const std::string a = test::read_file(dir / "rig" / name / file);
      const std::string b = test::read_file(alone / file);
      if (file != "manifest.json") {
        EXPECT_TRUE(a == b) << name << "/" << file.string() << " differs from the single run";
        continue;
      }
      // The manifests differ only in what says how the run was asked for.
      json ma = json::parse(a), mb = json::parse(b);
      EXPECT_EQ(ma["view"], name);
      EXPECT_EQ(ma["cameras"], json({"front", "quarter", "high"}));
      for (json* m : {&ma, &mb}) {
        for (const char* key : {"options", "view", "cameras"}) m->erase(key);
        (*m)["annotations"].erase("coco");  // asked of the three-camera run only
      }
      EXPECT_EQ(json::diff(ma, mb), json::array()) << name;
    }
  }
  // One COCO file for every camera's images.
  const json coco = json::parse(test::read_file(dir / "coco.json"));
  EXPECT_EQ(coco["images"].size(), 30u);
  EXPECT_EQ(coco["images"][0]["file_name"], "front/frame_0000.png");
  EXPECT_EQ(coco["images"][29]["file_name"], "high/frame_0009.png");
}

TEST(CliCameras, BadCameraFilesAreExitTwoNamingTheEntry) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{", "is not valid JSON"},
      {R"({"cameras": []})", "has no \"cameras\" list"},
      {R"({"cameras": [{"name": "a", "view": "front"}, {"name": "a", "view": "top"}]})",
       "cameras[1]: name 'a' is used twice"},
      {R"({"cameras": [{"name": "../up", "view": "front"}]})", "is not a folder name"},
      {R"({"cameras": [{"name": "a", "position": [0, 0, 1]}]})", "needs \"view\""},
      {R"({"cameras": [{"name": "a", "position": [0, 1, 0], "target": [0, 0, 0]}]})",
       "along the view direction"},
      {R"({"cameras": [{"name": "a", "view": "front", "fov": 200}]})", "outside 1..179"},
      {R"({"cameras": [{"name": "a", "view": "no-such-node"}]})",
       "camera 'a': view 'no-such-node' is neither a view"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = dir / fmt::format("bad{}.json", i);
    test::write_file(file, cases[i].first);
    const auto r = run_skinbake(
        {"render", kTube, (dir / "out").string(), "--cameras", file.string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 2) << cases[i].first;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << r.err;
  }
  test::write_file(
      dir / "two.json",
      R"({"cameras": [{"name": "a", "view": "front"}, {"name": "b", "view": "top"}]})");
  const auto video =
      run_skinbake({"render", kTube, (dir / "v").string(), "--cameras", (dir / "two.json").string(),
                    "--video", (dir / "v.mp4").string(), "--quiet"});
  EXPECT_EQ(video.exit_code, 2);
  EXPECT_NE(video.err.find("do not go with several --cameras"), std::string::npos) << video.err;
  const auto both = run_skinbake({"render", kTube, (dir / "w").string(), "--cameras",
                                  (dir / "two.json").string(), "--camera", "front"});
  EXPECT_EQ(both.exit_code, 2) << both.err;
}

}  // namespace
}  // namespace skinbake
