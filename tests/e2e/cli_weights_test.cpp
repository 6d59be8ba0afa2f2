// `skinbake weights` through the real binary, on a hand-built rig whose weights are known: four
// separate triangles facing the camera, each with one set of weights on all three corners.
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "gltf_builder.h"
#include "import/load_scene.h"
#include "render/weight_colors.h"
#include "support/gltf_json.h"
#include "support/image_read.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"
#include "support/weights_rig.h"

namespace skinbake {
namespace {

using test::run_skinbake;

using test::kCentres;
using test::write_rig;
using test::write_two_joint_mesh;

// The sRGB colour of the image at the projection of world point p (manifest camera, square image).
glm::vec3 colour_at(const std::filesystem::path& dir, const std::string& file, glm::dvec3 p) {
  const test::ReadImage image = test::read_image(dir / file);
  const glm::ivec2 at = test::manifest_pixel(dir, image.width, image.height, p);
  return {image.at(at.x, at.y, 0), image.at(at.x, at.y, 1), image.at(at.x, at.y, 2)};
}

void expect_colour(glm::vec3 actual, glm::vec3 expected, const std::string& what) {
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(actual[c], expected[c], 3.0f / 255) << what << " channel " << c;
}

std::vector<std::string> args(const std::string& asset, const std::filesystem::path& out,
                              std::vector<std::string> extra) {
  std::vector<std::string> a = {"weights", asset,      out.string(), "--size",
                                "192x192", "--camera", "front",      "--shading",
                                "unlit",   "--msaa",   "1",          "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(CliWeights, JointModeShowsTheTotalWeightThroughTheColourMap) {
  test::TempDir dir;
  const std::string rig = write_rig(dir / "rig.gltf");
  auto r = run_skinbake(args(rig, dir / "by_index", {"--joint", "1"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const float expected[4] = {0.0f, 0.5f, 1.0f, 0.0f};  // B's weight sits in slot 2, C's in slot 3
  for (int t = 0; t < 4; ++t)
    expect_colour(colour_at(dir / "by_index", "weights_0000.png", {kCentres[t], -0.27, 0}),
                  turbo_srgb(expected[t]), fmt::format("triangle {}", t));
  r = run_skinbake(args(rig, dir / "by_name", {"--joint", "child"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(test::read_file(dir / "by_index/weights_0000.png") ==
              test::read_file(dir / "by_name/weights_0000.png"));
  const nlohmann::json legend =
      nlohmann::json::parse(test::read_file(dir / "by_name/weights_legend.json"));
  EXPECT_EQ(legend["joint"]["name"], "child");
}

// A strip from x = -2 to 2 facing the camera: joint 0 weighs 0.25 on its left edge (the rest on
// joint 1) and 1.0 on its right edge, so its weight is 0.25 + 0.75 (x + 2) / 4 everywhere.
std::string write_strip(const std::filesystem::path& path) {
  const std::vector<glm::vec3> positions = {
      {-2, -0.5f, 0}, {2, -0.5f, 0}, {2, 0.5f, 0}, {-2, 0.5f, 0}};
  const std::vector<glm::u8vec4> joints(4, glm::u8vec4(0, 1, 0, 0));
  const std::vector<glm::vec4> weights = {
      {0.25f, 0.75f, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {0.25f, 0.75f, 0, 0}};
  return write_two_joint_mesh(path, "strip", positions, joints, weights, {0, 1, 2, 0, 2, 3});
}

TEST(CliWeights, TheWeightIsInterpolatedAndMappedPerFragment) {
  // Turbo is not monotonic in RGB: interpolating the corner colours (cyan to dark red) would show
  // grey-blue in the middle, which means nothing on the scale; the weight is interpolated instead.
  test::TempDir dir;
  const std::string strip = write_strip(dir / "strip.gltf");
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"weights", strip, (dir / "weights").string(), "--joint", "0"},
        std::vector<std::string>{"render", strip, (dir / "pass").string(), "--frames", "0",
                                 "--weights-pass", "--joint", "0"}}) {
    std::vector<std::string> argv = command;
    for (const char* a :
         {"--size", "512x512", "--camera", "front", "--shading", "unlit", "--msaa", "1", "--quiet"})
      argv.push_back(a);
    const auto r = run_skinbake(argv);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const auto& [folder, file] :
       {std::pair<std::string, std::string>{"weights", "weights_0000.png"},
        {"pass", "weights_0000.png"}})
    for (const float along : {0.25f, 0.5f, 0.75f}) {
      const float weight = 0.25f + 0.75f * along;
      expect_colour(colour_at(dir / folder, file, {-2.0 + 4.0 * along, 0.0, 0.0}),
                    turbo_srgb(weight), fmt::format("{}: {} along the strip", folder, along));
    }
}

TEST(CliWeights, ContoursDrawIsoLinesAtMultiplesOfOneOverK) {
  test::TempDir dir;
  const std::string strip = write_strip(dir / "strip.gltf");
  const auto r = run_skinbake({"weights", strip, dir.path().string(), "--joint", "0", "--contours",
                               "4", "--size", "512x512", "--camera", "front", "--shading", "unlit",
                               "--msaa", "1", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Weight 0.5 and 0.75 are crossed at x = -2/3 and 2/3: dark there, Turbo half-way between.
  for (const double x : {-2.0 / 3, 2.0 / 3}) {
    const glm::vec3 line = colour_at(dir.path(), "weights_0000.png", {x, 0.0, 0.0});
    const glm::vec3 turbo = turbo_srgb(x < 0 ? 0.5f : 0.75f);
    EXPECT_LT(line.r + line.g + line.b, 0.3f * (turbo.r + turbo.g + turbo.b)) << "x = " << x;
  }
  expect_colour(colour_at(dir.path(), "weights_0000.png", {0.0, 0.0, 0.0}), turbo_srgb(0.625f),
                "between the lines");
  EXPECT_EQ(
      run_skinbake({"weights", strip, dir.path().string(), "--joint", "0", "--contours", "-1"})
          .exit_code,
      2);
}

TEST(CliWeights, DominantAndSumModes) {
  test::TempDir dir;
  const std::string rig = write_rig(dir / "rig.gltf");
  auto r = run_skinbake(args(rig, dir / "dominant", {"--joint", "0", "--mode", "dominant"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> colours;
  for (int t = 0; t < 4; ++t) {
    const glm::vec3 c = colour_at(dir / "dominant", "weights_0000.png", {kCentres[t], -0.27, 0});
    colours.insert(fmt::format("{:.2f} {:.2f} {:.2f}", c.r, c.g, c.b));
  }
  EXPECT_EQ(colours.size(),
            2u);  // joint 0 dominates A, B (a tie keeps the first slot) and D; joint 1 dominates C
  const nlohmann::json legend =
      nlohmann::json::parse(test::read_file(dir / "dominant/weights_legend.json"));
  EXPECT_EQ(legend["joints"].size(), 2u);
  expect_colour(colour_at(dir / "dominant", "weights_0000.png", {kCentres[2], -0.27, 0}),
                categorical_srgb(1), "C");

  r = run_skinbake(args(rig, dir / "sum", {"--joint", "0", "--mode", "sum"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int t = 0; t < 4; ++t)
    expect_colour(colour_at(dir / "sum", "weights_0000.png", {kCentres[t], -0.27, 0}),
                  t == 3 ? glm::vec3(1, 0, 1) : glm::vec3(0.6f), fmt::format("triangle {}", t));
}

TEST(CliWeights, UnknownJointListsTheValidOnes) {
  test::TempDir dir;
  const std::string rig = write_rig(dir / "rig.gltf");
  const auto r = run_skinbake(args(rig, dir / "x", {"--joint", "elbow"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no joint 'elbow' in skin 0 (joints: 0 root, 1 child)"), std::string::npos)
      << r.err;
  EXPECT_EQ(run_skinbake(args(rig, dir / "y", {"--joint", "7"})).exit_code, 2);
  EXPECT_EQ(run_skinbake(args(rig, dir / "z", {"--joint", "0", "--skin", "3"})).exit_code, 2);
  EXPECT_EQ(run_skinbake(args(rig, dir / "w", {"--joint", "0", "--mode", "heat"})).exit_code, 2);
}

TEST(CliWeights, AnimateAndLegend) {
  test::TempDir dir;
  const std::string tube = (test::source_dir() / "examples/tube/tube.gltf").string();
  const auto r =
      run_skinbake({"weights", tube, dir.path().string(), "--joint", "spine_2", "--animate",
                    "--frames", "0-5", "--legend", "--size", "64x64", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int f = 0; f <= 5; ++f)
    EXPECT_TRUE(std::filesystem::exists(dir / fmt::format("weights_{:04d}.png", f)));
  // The colour bar's top (weight 1) sits in the bottom-right corner: red.
  const test::ReadImage image = test::read_image(dir / "weights_0000.png");
  const int margin = 2, bar_h = 64 * 2 / 5;
  const int x = 64 - margin - 2, y = 64 - margin - 1 - (bar_h - 1);
  expect_colour({image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)}, turbo_srgb(1.0f),
                "legend top");
}

TEST(CliWeights, LegendLabelsAreDrawnBesideTheBar) {
  test::TempDir dir;
  const std::string tube = (test::source_dir() / "examples/tube/tube.gltf").string();
  for (const char* legend : {"--legend", "--quiet"}) {
    const auto r = run_skinbake({"weights", tube, (dir / legend).string(), "--joint", "spine_2",
                                 "--size", "256x256", legend, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const test::ReadImage with = test::read_image(dir / "--legend/weights_0000.png");
  const test::ReadImage without = test::read_image(dir / "--quiet/weights_0000.png");
  // Left of the bar's ticks (bar 6 px wide at 4 px from the edge, ticks 3 px) and above it: the
  // values 0 .. 1 and the joint's name, drawn in white over the background.
  int label_pixels = 0, bright = 0;
  for (int y = 256 - 4 - 102 - 24; y < 256; ++y)
    for (int x = 256 - 4 - 6 - 3 - 40; x < 256 - 4 - 6 - 3; ++x) {
      float diff = 0;
      for (int c = 0; c < 3; ++c) diff += std::abs(with.at(x, y, c) - without.at(x, y, c));
      label_pixels += diff > 0.12f;
      bright += with.at(x, y, 0) > 0.86f && with.at(x, y, 1) > 0.86f && with.at(x, y, 2) > 0.86f;
    }
  EXPECT_GT(label_pixels, 100);
  EXPECT_GT(bright, 40);
  // Without its font a labelled legend is exit 4, naming the font; a small one needs none.
  auto r = run_skinbake({"weights", tube, (dir / "nofont").string(), "--joint", "1", "--size",
                         "128x128", "--legend", "--quiet"},
                        {"SKINBAKE_FONT=/nonexistent/font.ttf"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/font.ttf"), std::string::npos) << r.err;
  r = run_skinbake({"weights", tube, (dir / "small").string(), "--joint", "1", "--size", "48x48",
                    "--legend", "--quiet"},
                   {"SKINBAKE_FONT=/nonexistent/font.ttf"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliWeights, RenderWeightsPassMatchesTheWeightsCommand) {
  test::TempDir dir;
  const std::string rig = write_rig(dir / "rig.gltf");
  auto r = run_skinbake({"render", rig, (dir / "render").string(), "--size", "96x96", "--camera",
                         "front", "--shading", "unlit", "--weights-pass", "--joint", "child",
                         "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "render/frame_0000.png"));
  r = run_skinbake({"weights", rig, (dir / "weights").string(), "--size", "96x96", "--camera",
                    "front", "--shading", "unlit", "--joint", "child", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The rig has no clip: both draw the rest pose with the same camera and colours.
  EXPECT_TRUE(test::read_file(dir / "render/weights_0000.png") ==
              test::read_file(dir / "weights/weights_0000.png"));
  EXPECT_EQ(run_skinbake({"render", rig, (dir / "x").string(), "--weights-pass"}).exit_code,
            2);  // no --joint
}

TEST(CliWeights, EverySkinnedSharedAssetRendersJointZero) {
  SKIP_WITHOUT_SHARED_ASSETS();
  for (const auto& file : test::loadable_shared_assets()) {
    SCOPED_TRACE(file.string());
    Diagnostics diagnostics;
    const bool skinned = !load_scene(file.string(), diagnostics).skins.empty();
    test::TempDir dir;
    const auto r = run_skinbake({"weights", file.string(), dir.path().string(), "--joint", "0",
                                 "--size", "48x48", "--quiet"});
    if (skinned) {
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_TRUE(std::filesystem::exists(dir / "weights_0000.png"));
    } else {
      EXPECT_EQ(r.exit_code, 2);  // no skin: a clear error
      EXPECT_NE(r.err.find("has no skin"), std::string::npos) << r.err;
    }
  }
}

}  // namespace
}  // namespace skinbake
