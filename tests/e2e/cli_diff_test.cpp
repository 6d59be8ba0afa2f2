// `skinbake diff` and `--check`: verdicts, thresholds, reports and exit codes, on images and
// caches made by the real binary and then altered by hand.
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "support/image_read.h"
#include "support/nudged_asset.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

// A 10x10 grey PNG, with `changed` pixels raised by `delta` (0..1).
void write_grey(const std::filesystem::path& path, int changed, float delta) {
  Image image;
  image.width = image.height = 10;
  image.rgba.assign(400, 0.2f);
  for (size_t p = 3; p < 400; p += 4) image.rgba[p] = 1.0f;
  for (int i = 0; i < changed; ++i)
    image.rgba[i * 4] = 0.2f + delta;  // linear, PNG stores sRGB of it
  write_image(path, ImageFormat::kPng, image, false);
}

TEST(CliDiff, ThresholdsBehaveLikeIdiff) {
  test::TempDir dir;
  write_grey(dir / "a.png", 0, 0);
  write_grey(dir / "same.png", 0, 0);
  write_grey(dir / "one.png", 1, 0.5f);   // one pixel far off
  write_grey(dir / "two.png", 2, 0.05f);  // 2 % of pixels, moderately off
  auto diff = [&](const char* other, std::vector<std::string> extra) {
    std::vector<std::string> args = {"diff", (dir / "a.png").string(), (dir / other).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_skinbake(args).exit_code;
  };
  EXPECT_EQ(diff("same.png", {}), 0);
  EXPECT_EQ(diff("one.png", {}), 1);                      // any pixel above --fail
  EXPECT_EQ(diff("one.png", {"--failpercent", "5"}), 0);  // 1 % is allowed
  EXPECT_EQ(diff("one.png", {"--failpercent", "5", "--hardfail", "0.3"}),
            1);                                           // but not above --hardfail
  EXPECT_EQ(diff("two.png", {"--fail", "0.5"}), 0);       // below --fail
  EXPECT_EQ(diff("two.png", {"--failpercent", "1"}), 1);  // 2 % > 1 %
  EXPECT_EQ(diff("two.png", {"--failpercent", "2"}), 0);  // 2 % is not more than 2 %
  const auto warn = run_skinbake({"diff", (dir / "a.png").string(), (dir / "two.png").string(),
                                  "--fail", "0.5", "--warn", "0.01"});
  EXPECT_EQ(warn.exit_code, 0);  // warnings pass
  EXPECT_NE(warn.out.find("warned 1"), std::string::npos) << warn.out;
}

TEST(CliDiff, FoldersReportMissingExtraSizeAndUnreadable) {
  test::TempDir dir;
  ASSERT_EQ(run_skinbake({"render", kTube, (dir / "golden").string(), "--size", "32x32", "--frames",
                          "0-3", "--quiet"})
                .exit_code,
            0);
  std::filesystem::copy(dir / "golden", dir / "actual");
  auto r = run_skinbake({"diff", (dir / "golden").string(), (dir / "actual").string()});
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("compared 5, passed 5"), std::string::npos) << r.out;

  std::filesystem::remove(dir / "actual/frame_0001.png");  // missing
  std::filesystem::copy_file(dir / "golden/frame_0000.png",
                             dir / "actual/frame_0009.png");    // extra
  write_grey(dir / "actual/frame_0002.png", 0, 0);              // different size
  std::ofstream(dir / "actual/frame_0003.png") << "not a png";  // unreadable
  r = run_skinbake({"diff", (dir / "golden").string(), (dir / "actual").string(), "--report",
                    (dir / "r.json").string(), "--junit", (dir / "r.xml").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("fail frame_0001.png: missing from ACTUAL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fail frame_0009.png: not in EXPECTED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fail frame_0002.png: size differs: expected 32x32x4, actual 10x10x4"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("fail frame_0003.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("compared 6, passed 2, warned 0, failed 4"), std::string::npos) << r.out;
  // The JSON report matches the summary; the JUnit XML has one case per file and 4 failures.
  const nlohmann::json report = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_EQ(report["summary"]["failed"], 4);
  EXPECT_EQ(report["summary"]["passed"], 2);
  EXPECT_EQ(report["files"].size(), 6u);
  const std::string xml = test::read_file(dir / "r.xml");
  EXPECT_NE(xml.find("<testsuite name=\"skinbake diff\" tests=\"6\" failures=\"4\""),
            std::string::npos)
      << xml;
  size_t cases = 0, failures = 0;
  for (size_t at = xml.find("<testcase "); at != std::string::npos;
       at = xml.find("<testcase ", at + 1))
    ++cases;
  for (size_t at = xml.find("<failure "); at != std::string::npos;
       at = xml.find("<failure ", at + 1))
    ++failures;
  EXPECT_EQ(cases, 6u);
  EXPECT_EQ(failures, 4u);
  EXPECT_EQ(run_skinbake({"diff", (dir / "golden").string(), (dir / "nowhere").string()}).exit_code,
            2);
}

TEST(CliDiff, ACacheWithOneVertexMovedFails) {
  test::TempDir dir;
  ASSERT_EQ(run_skinbake({"bake", kTube, (dir / "a.pc2").string(), "--frames", "0-4", "--quiet"})
                .exit_code,
            0);
  std::string bytes = test::read_file(dir / "a.pc2");
  // Frame 2, vertex 100, x += 1e-3 of a diagonal: the tube's frames are about 2.2 m across.
  const size_t at = 32 + (2 * 2112 + 100) * 12;
  float x;
  std::memcpy(&x, bytes.data() + at, 4);
  x += 2.2e-3f;
  std::memcpy(bytes.data() + at, &x, 4);
  std::ofstream(dir / "b.pc2", std::ios::binary) << bytes;
  auto r = run_skinbake({"diff", (dir / "a.pc2").string(), (dir / "b.pc2").string()});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("frame 2 moves a vertex"), std::string::npos) << r.out;
  EXPECT_EQ(run_skinbake({"diff", (dir / "a.pc2").string(), (dir / "a.pc2").string()}).exit_code,
            0);
  ASSERT_EQ(run_skinbake({"bake", kTube, (dir / "c.pc2").string(), "--frames", "0-3", "--quiet"})
                .exit_code,
            0);
  r = run_skinbake({"diff", (dir / "a.pc2").string(), (dir / "c.pc2").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("layout differs: expected 5 frames x 2112 vertices, actual 4 x 2112"),
            std::string::npos)
      << r.out;
}

TEST(CliDiff, OneDegreeOnOneJointFailsAndNamesTheFrames) {
  test::TempDir dir;
  const std::string nudged = (dir / "nudged.gltf").string();
  test::write_nudged_tube(nudged, "spine_2", 1.0f);
  for (const auto& [asset, out] : {std::pair{kTube, "golden"}, std::pair{nudged, "actual"}})
    ASSERT_EQ(run_skinbake({"render", asset, (dir / out).string(), "--size", "128x128", "--frames",
                            "0-60", "--quiet"})
                  .exit_code,
              0);
  std::filesystem::remove(
      dir / "golden/manifest.json");  // the camera moves with the pose; compare the images
  std::filesystem::remove(dir / "actual/manifest.json");
  // The golden tolerance of tests/golden: pixels off by more than 12/255, more than 0.1 % of them.
  const auto r =
      run_skinbake({"diff", (dir / "golden").string(), (dir / "actual").string(), "--fail", "0.047",
                    "--failpercent", "0.1", "--diff-dir", (dir / "heat").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("fail frame_0020.png"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "heat/frame_0020_diff.png"));
}

TEST(CliCheck, RenderAndBakeCheckUpdateAndKeep) {
  test::TempDir dir;
  const std::vector<std::string> render = {
      "render", kTube, (dir / "unused").string(), "--size", "32x32", "--frames", "0-2", "--quiet"};
  auto with = [&](std::vector<std::string> base, std::vector<std::string> extra) {
    base.insert(base.end(), extra.begin(), extra.end());
    return run_skinbake(base);
  };
  // No goldens yet: --update-goldens creates them; then the check passes and writes nothing else.
  EXPECT_EQ(with(render, {"--check", (dir / "golden").string(), "--update-goldens"}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "golden/frame_0002.png"));
  auto r = with(render, {"--check", (dir / "golden").string()});
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "unused"));
  // Alter a golden: the check fails and keeps the actual frames where asked.
  write_grey(dir / "golden/frame_0001.png", 0, 0);
  r = with(render,
           {"--check", (dir / "golden").string(), "--keep-actual", (dir / "kept").string()});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "kept/frame_0001.png"));
  // bake --check compares the cache.
  const std::vector<std::string> bake = {"bake",     kTube, (dir / "tube.pc2").string(),
                                         "--frames", "0-3", "--quiet"};
  EXPECT_EQ(
      with(bake, {"--check", (dir / "tube_golden.pc2").string(), "--update-goldens"}).exit_code, 0);
  EXPECT_EQ(with(bake, {"--check", (dir / "tube_golden.pc2").string()}).exit_code, 0);
  EXPECT_EQ(with({"bake", kTube, (dir / "tube.pc2").string(), "--frames", "0-4", "--quiet"},
                 {"--check", (dir / "tube_golden.pc2").string()})
                .exit_code,
            1);
}

}  // namespace
}  // namespace skinbake
