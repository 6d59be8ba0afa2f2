// `skinbake render` through the real binary: image sizes and channels, the auto camera framing
// every frame, motion, transparency, linear EXR, determinism across runs and backends, resume, a
// CPU projection of the CPU-skinned mesh, and every shared asset.
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "anim/sampler.h"
#include "image/image_io.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/broken_assets.h"
#include "support/gltf_json.h"
#include "support/image_read.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();
const float kGrey =
    std::round(0.46f * 255.0f) / 255.0f;  // the default background, as stored in PNG
const float kBackground[3] = {kGrey, kGrey, kGrey};

// Silhouette non-empty and at least `margin` pixels away from every border.
void expect_framed(const test::ReadImage& image, int margin, const std::string& what) {
  const std::vector<bool> mask = test::silhouette(image, kBackground);
  size_t inside = 0, near_border = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (!mask[static_cast<size_t>(y) * image.width + x]) continue;
      ++inside;
      if (x < margin || y < margin || x >= image.width - margin || y >= image.height - margin)
        ++near_border;
    }
  EXPECT_GT(inside, 20u) << what << ": empty silhouette";
  EXPECT_EQ(near_border, 0u) << what << ": silhouette touches the border margin";
}

double mean_abs_difference(const test::ReadImage& a, const test::ReadImage& b) {
  double sum = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(a.pixels[i] - b.pixels[i]);
  return sum / a.pixels.size();
}

TEST(CliRender, TubeSequenceIsFramedMovesAndHasAManifest) {
  test::TempDir dir;
  const auto r =
      run_skinbake({"render", kTube, dir.path().string(), "--size", "128x96", "--frames", "0-60"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json manifest = nlohmann::json::parse(test::read_file(dir / "manifest.json"));
  ASSERT_EQ(manifest["frames"].size(), 61u);
  EXPECT_EQ(manifest["asset"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(manifest["image"]["width"], 128);
  EXPECT_FALSE(manifest["gl"]["renderer"].get<std::string>().empty());
  test::ReadImage previous;
  for (int frame = 0; frame <= 60; frame += 6) {
    const std::string name = manifest["frames"][frame]["file"];
    EXPECT_EQ(name, fmt::format("frame_{:04d}.png", frame));
    const test::ReadImage image = test::read_image(dir / name);
    ASSERT_EQ(image.width, 128);
    ASSERT_EQ(image.height, 96);
    ASSERT_EQ(image.channels, 4);
    EXPECT_NEAR(image.at(0, 0, 0), kGrey, 0.5f / 255) << "background";
    expect_framed(image, 2, name);
    if (!previous.pixels.empty()) {
      EXPECT_GT(mean_abs_difference(image, previous), 1e-4) << name << " did not move";
    }
    previous = image;
  }
}

TEST(CliRender, TransparentBackgroundAndLinearExr) {
  test::TempDir dir;
  auto r = run_skinbake({"render", kTube, (dir / "png").string(), "--size", "64x64", "--frames",
                         "9", "--background", "transparent", "--msaa", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_skinbake({"render", kTube, (dir / "exr").string(), "--size", "64x64", "--frames", "9",
                    "--background", "transparent", "--msaa", "1", "--format", "exr", "--depth"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const test::ReadImage png = test::read_image(dir / "png/frame_0009.png");
  const test::ReadImage exr = test::read_image(dir / "exr/frame_0009.exr");
  ASSERT_EQ(png.channels, 4);
  ASSERT_EQ(exr.channels, 5);  // RGBA + Z
  size_t transparent = 0, opaque = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float alpha = png.at(x, y, 3);
      if (alpha == 0.0f) {
        ++transparent;
        EXPECT_EQ(exr.at(x, y, 3), 0.0f);
        EXPECT_EQ(exr.at(x, y, 4), 0.0f);  // no depth where nothing was drawn
      } else if (alpha == 1.0f) {
        ++opaque;
        EXPECT_GT(exr.at(x, y, 4), 0.1f);  // eye distance in metres
        // The PNG holds the sRGB encoding of the EXR's linear value (half float: 3 levels of
        // slack).
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(png.at(x, y, c), linear_to_srgb(exr.at(x, y, c)), 3.0f / 255)
              << x << "," << y;
      }
    }
  EXPECT_GT(transparent, 1000u);
  EXPECT_GT(opaque, 50u);
}

TEST(CliRender, PngStoresStraightAlphaAndExrAssociatedAlpha) {
  test::TempDir dir;
  // A half-transparent grey background: sRGB 0.5 is stored as 128 with alpha 128 in the PNG (127
  // or 128: the RGBA16F framebuffer holds 0.107 to 4 digits), and as linear 0.214 x 0.5 with
  // alpha 0.5 in the EXR. Dividing the sRGB value by alpha once more would store 253.
  for (const char* format : {"png", "exr"}) {
    const auto r =
        run_skinbake({"render", kTube, (dir / format).string(), "--size", "64x64", "--frames", "9",
                      "--background", "0.5,0.5,0.5,0.5", "--format", format, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const test::ReadImage png = test::read_image(dir / "png/frame_0009.png", /*as_stored=*/true);
  const test::ReadImage exr = test::read_image(dir / "exr/frame_0009.exr");
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(png.at(0, 0, c), 128.0f / 255, 1.0f / 255);
    EXPECT_NEAR(exr.at(0, 0, c), srgb_to_linear(0.5f) * 0.5f, 1e-3f);
  }
  EXPECT_EQ(png.at(0, 0, 3), 128.0f / 255);
  EXPECT_EQ(exr.at(0, 0, 3), 0.5f);
  // Edge pixels of an MSAA render on a transparent background hold partial coverage: the PNG's
  // colour is the EXR's colour divided by its alpha, then sRGB-encoded.
  for (const char* format : {"png", "exr"}) {
    const auto r = run_skinbake({"render", kTube, (dir / "edge" / format).string(), "--size",
                                 "64x64", "--frames", "9", "--background", "transparent",
                                 "--format", format, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const test::ReadImage edge_png = test::read_image(dir / "edge/png/frame_0009.png", true);
  const test::ReadImage edge_exr = test::read_image(dir / "edge/exr/frame_0009.exr");
  size_t edges = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float alpha = edge_exr.at(x, y, 3);
      if (alpha < 0.2f || alpha > 0.8f) continue;  // half float: keep the division well posed
      ++edges;
      EXPECT_NEAR(edge_png.at(x, y, 3), alpha, 1.0f / 255);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(edge_png.at(x, y, c), linear_to_srgb(edge_exr.at(x, y, c) / alpha), 4.0f / 255)
            << x << "," << y;
    }
  EXPECT_GT(edges, 5u);
}

TEST(CliRender, DeterministicAndBackendsAgree) {
  test::TempDir dir;
  for (const char* run : {"egl1", "egl2", "osmesa"}) {
    const std::string backend = std::string(run).substr(0, std::string(run).find_first_of("12"));
    const auto r = run_skinbake({"render", kTube, (dir / run).string(), "--size", "96x96",
                                 "--frames", "12-13", "--gl", backend});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* frame : {"frame_0012.png", "frame_0013.png"}) {
    EXPECT_TRUE(test::read_file(dir / "egl1" / frame) == test::read_file(dir / "egl2" / frame))
        << frame << " differs between runs";
    const test::ReadImage a = test::read_image(dir / "egl1" / frame),
                          b = test::read_image(dir / "osmesa" / frame);
    float worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
      worst = std::max(worst, std::abs(a.pixels[i] - b.pixels[i]));
    EXPECT_LE(worst, 3.0f / 255) << frame << ": EGL and OSMesa differ";
  }
}

TEST(CliRender, ResumeSkipsCompleteFrames) {
  test::TempDir dir;
  auto r = run_skinbake(
      {"render", kTube, dir.path().string(), "--size", "32x32", "--frames", "0-4", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::filesystem::remove(dir / "frame_0003.png");
  r = run_skinbake(
      {"render", kTube, dir.path().string(), "--size", "32x32", "--frames", "0-4", "--resume"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 frames rendered, 4 skipped"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_0003.png"));
}

// Frame 0 of the example and of two shared rigs (glTF and COLLADA), rendered without MSAA, against
// the CPU-skinned triangles projected with the manifest's camera and filled at pixel centres.
class CliRenderProjection : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Assets, CliRenderProjection,
                         testing::Values("examples/tube/tube.gltf",
                                         "shared:gltf/CesiumMan/CesiumMan.gltf",
                                         "shared:collada/stormtrooper/stormtrooper.dae"),
                         [](const auto& info) { return std::to_string(info.index); });

TEST_P(CliRenderProjection, SilhouetteMatchesACpuProjectionOfTheCpuSkinnedMesh) {
  std::string asset = GetParam();
  if (asset.rfind("shared:", 0) == 0) {
    SKIP_WITHOUT_SHARED_ASSETS();
    asset = (test::shared_assets() / asset.substr(7)).string();
  } else {
    asset = (test::source_dir() / asset).string();
  }
  test::TempDir dir;
  constexpr int kSize = 256;
  const auto r = run_skinbake(
      {"render", asset, dir.path().string(), "--size", "256x256", "--frames", "0", "--msaa", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json camera =
      nlohmann::json::parse(test::read_file(dir / "manifest.json"))["camera"];
  auto vec = [](const nlohmann::json& j) {
    return glm::dvec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  };
  const glm::dmat4 view =
      glm::lookAt(vec(camera["position"]), vec(camera["target"]), vec(camera["up"]));
  const glm::dmat4 projection =
      glm::perspective(glm::radians(camera["fov_y"].get<double>()), 1.0, 0.01, 1000.0);

  Diagnostics diagnostics;
  const Scene scene = load_scene(asset, diagnostics);
  const auto posed = cpu_pose_meshes(scene, sample_clip(scene, scene.clips[0], 0.0));
  std::vector<bool> expected(kSize * kSize, false);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    std::vector<glm::dvec2> screen;
    for (const glm::vec3& p : posed[m].positions) {
      const glm::dvec4 clip = projection * view * glm::dvec4(p, 1.0);
      screen.emplace_back((clip.x / clip.w * 0.5 + 0.5) * kSize,
                          (0.5 - clip.y / clip.w * 0.5) * kSize);
    }
    const auto& idx = scene.meshes[m].indices;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      const glm::dvec2 a = screen[idx[t]], b = screen[idx[t + 1]], c = screen[idx[t + 2]];
      auto edge = [](glm::dvec2 p, glm::dvec2 q, glm::dvec2 r) {
        return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
      };
      const double area = edge(a, b, c);
      if (area == 0) continue;
      const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))),
                x1 = std::min(kSize - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
      const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))),
                y1 = std::min(kSize - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const glm::dvec2 p(x + 0.5, y + 0.5);
          const double w0 = edge(b, c, p) / area, w1 = edge(c, a, p) / area,
                       w2 = edge(a, b, p) / area;
          if (w0 >= 0 && w1 >= 0 && w2 >= 0) expected[y * kSize + x] = true;
        }
    }
  }
  const std::vector<bool> actual =
      test::silhouette(test::read_image(dir / "frame_0000.png"), kBackground);
  size_t both = 0, either = 0;
  for (size_t i = 0; i < actual.size(); ++i)
    both += actual[i] && expected[i], either += actual[i] || expected[i];
  ASSERT_GT(either, 500u);
  EXPECT_GE(double(both) / either, 0.98) << both << " of " << either << " pixels agree";
}

TEST(CliRender, EverySharedAssetRendersFramed) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const auto files = test::loadable_shared_assets();
  ASSERT_GE(files.size(), 18u);
  for (const auto& path : files) {
    const std::string file = path.string();
    SCOPED_TRACE(file);
    test::TempDir dir;
    Diagnostics diagnostics;
    const Scene scene = load_scene(file, diagnostics);
    // 10 frames a second keeps the long clips (BrainStem: 35 s) quick; every frame is checked.
    const int last =
        scene.clips.empty() ? 0 : static_cast<int>(std::floor(scene.clips[0].duration * 10 + 1e-3));
    const auto r = run_skinbake(
        {"render", file, dir.path().string(), "--size", "64x64", "--fps", "10", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    test::ReadImage previous;
    int moved = 0;
    for (int frame = 0; frame <= last; ++frame) {
      const test::ReadImage image = test::read_image(dir / fmt::format("frame_{:04d}.png", frame));
      ASSERT_EQ(image.width, 64);
      ASSERT_EQ(image.channels, 4);
      expect_framed(image, 1, fmt::format("frame {}", frame));
      if (!previous.pixels.empty()) moved += mean_abs_difference(image, previous) > 0;
      previous = image;
    }
    if (last > 0) {
      EXPECT_GE(moved, 1)
          << "no two consecutive frames differ";  // STEP clips change only on their keys
    }
  }
}

TEST(CliRender, CameraNodeLooksThroughANodeOfTheAsset) {
  // Looking through two joints of the tube (each down its local -Z from inside the tube) gives two
  // different images, recorded in the manifest; an unknown name is exit code 2.
  test::TempDir dir;
  for (const char* camera : {"root", "spine_2"}) {
    const auto r = run_skinbake({"render", kTube, (dir / camera).string(), "--size", "48x48",
                                 "--frames", "0", "--camera", camera});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json manifest =
        nlohmann::json::parse(test::read_file(dir / camera / "manifest.json"));
    EXPECT_EQ(manifest["camera_node"], camera);
  }
  EXPECT_GT(mean_abs_difference(test::read_image(dir / "root/frame_0000.png"),
                                test::read_image(dir / "spine_2/frame_0000.png")),
            1e-4);
  const auto r =
      run_skinbake({"render", kTube, (dir / "x").string(), "--frames", "0", "--camera", "lens"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--camera 'lens' is neither a view"), std::string::npos) << r.err;
}

TEST(CliRender, TiffAndJpegToo) {
  test::TempDir dir;
  for (const char* format : {"tif", "jpg"}) {
    const auto r = run_skinbake({"render", kTube, (dir / format).string(), "--size", "40x30",
                                 "--frames", "2", "--format", format});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const test::ReadImage image =
        test::read_image(dir / format / (std::string("frame_0002.") + format));
    EXPECT_EQ(image.width, 40);
    EXPECT_EQ(image.height, 30);
    EXPECT_EQ(image.channels, std::string(format) == "jpg" ? 3 : 4);
    EXPECT_NEAR(image.at(0, 0, 0), kGrey, 2.0f / 255);  // JPEG is lossy, but flat grey survives
  }
}

TEST(CliRender, PngCompressionTradesSizeForTimeNotPixels) {
  test::TempDir dir;
  std::vector<std::uintmax_t> bytes;
  std::vector<test::ReadImage> images;
  for (const char* level : {"0", "1", "2", "9"}) {
    const auto r = run_skinbake({"render", kTube, (dir / level).string(), "--size", "128x128",
                                 "--frames", "3", "--png-compression", level, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto file = dir / level / "frame_0003.png";
    bytes.push_back(std::filesystem::file_size(file));
    images.push_back(test::read_image(file));
    const nlohmann::json manifest =
        nlohmann::json::parse(test::read_file(dir / level / "manifest.json"));
    EXPECT_EQ(manifest["options"]["png_compression"], std::atoi(level));
  }
  // Level 0 stores the rows as they are (128 x (1 + 128 x 4) bytes and more); 1 (igzip) deflates
  // fastest, 2 (zlib) smaller, 9 hardest.
  EXPECT_GT(bytes[0], 128u * (1 + 128 * 4));
  EXPECT_LT(bytes[1], bytes[0] / 4);
  EXPECT_LE(bytes[2], bytes[1]);
  EXPECT_LE(bytes[3], bytes[2]);
  for (size_t i = 1; i < images.size(); ++i)
    EXPECT_EQ(images[i].pixels, images[0].pixels) << "PNG is lossless at every level";
}

TEST(CliRender, CameraNodeOfTheAssetBringsItsFieldOfView) {
  SKIP_WITHOUT_SHARED_ASSETS();
  // simpleBone.dae has a camera: xfov 49.13434 degrees, aspect 1.777778, so the vertical field of
  // view is 2 atan(tan(49.13434 / 2) / 1.777778) = 28.84 degrees; the node's matrix places it.
  test::TempDir dir;
  const auto r =
      run_skinbake({"render", (test::shared_assets() / "collada/assimp/simpleBone.dae").string(),
                    dir.path().string(), "--size", "64x36", "--camera", "Camera"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json camera =
      nlohmann::json::parse(test::read_file(dir / "manifest.json"))["camera"];
  const double expected =
      2 * std::atan(std::tan(glm::radians(49.13434 / 2)) / 1.777778) * 180 / M_PI;
  EXPECT_NEAR(camera["fov_y"].get<double>(), expected, 1e-3);
  // The camera sits at the node's translation, converted from Z-up: (7.48, 6.51, 5.34) ->
  // (7.48, 5.34, 6.51).
  EXPECT_NEAR(camera["position"][0].get<double>(), 7.481132, 1e-4);
  EXPECT_NEAR(camera["position"][1].get<double>(), 5.343665, 1e-4);
  EXPECT_NEAR(camera["position"][2].get<double>(), 6.50764, 1e-4);
  expect_framed(test::read_image(dir / "frame_0000.png"), 0, "simpleBone through its camera");
}

TEST(CliRender, PeakRssDoesNotGrowWithTheFrameCount) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "peak RSS is not meaningful under AddressSanitizer";
#endif
  test::TempDir dir;
  const auto small = run_skinbake(
      {"render", kTube, (dir / "a").string(), "--size", "64x64", "--frames", "0-9", "--quiet"});
  const auto large = run_skinbake(
      {"render", kTube, (dir / "b").string(), "--size", "64x64", "--frames", "0-299", "--quiet"});
  ASSERT_EQ(small.exit_code, 0) << small.err;
  ASSERT_EQ(large.exit_code, 0) << large.err;
  EXPECT_LE(large.max_rss_kb, small.max_rss_kb * 1.10)
      << small.max_rss_kb << " kB vs " << large.max_rss_kb << " kB";
}

TEST(CliRender, ContactSheetIsAGridOfEvenlySpacedLabelledFrames) {
  test::TempDir dir;
  const std::filesystem::path sheet_path = dir / "sheet.png";
  auto r = run_skinbake({"render", kTube, (dir / "f").string(), "--size", "64x48", "--frames",
                         "0-9", "--contact-sheet", sheet_path.string(), "--sheet-frames", "6",
                         "--msaa", "1", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json manifest = nlohmann::json::parse(test::read_file(dir / "f/manifest.json"));
  // 6 of 10 frames, the first and last included; 3 x 2 tiles of 64 x 48 over 14-pixel labels.
  EXPECT_EQ(manifest["contact_sheet"]["frames"], nlohmann::json({0, 2, 4, 5, 7, 9}));
  const test::ReadImage sheet = test::read_image(sheet_path);
  ASSERT_EQ(sheet.width, 3 * 64);
  ASSERT_EQ(sheet.height, 2 * (48 + 14));
  // Tiles at full size are the frames themselves (the frame's pixels, opaque background).
  for (const auto& [tile, frame] : {std::pair{0, 0}, std::pair{4, 7}}) {
    const test::ReadImage image = test::read_image(dir / fmt::format("f/frame_{:04d}.png", frame));
    const int x0 = (tile % 3) * 64, y0 = (tile / 3) * 62;
    float worst = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(sheet.at(x0 + x, y0 + y, c) - image.at(x, y, c)));
    EXPECT_LE(worst, 1.5f / 255) << "tile " << tile;
  }
  // Each label strip holds text: light pixels on the dark strip.
  for (int tile = 0; tile < 6; ++tile) {
    const int x0 = (tile % 3) * 64, y0 = (tile / 3) * 62 + 48;
    int light = 0;
    for (int y = y0; y < y0 + 14; ++y)
      for (int x = x0; x < x0 + 64; ++x) light += sheet.at(x, y, 0) > 0.5f;
    EXPECT_GT(light, 10) << "label of tile " << tile;
  }
  r = run_skinbake({"render", kTube, (dir / "f").string(), "--contact-sheet",
                    (dir / "s.png").string(), "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_skinbake(
      {"render", kTube, (dir / "f").string(), "--contact-sheet", (dir / "s.gif").string()});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliRender, BadOptionsExitTwo) {
  test::TempDir dir;
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--size", "12"},
                                              {"--size", "0x10"},
                                              {"--format", "gif"},
                                              {"--camera", "sideways"},
                                              {"--msaa", "3"},
                                              {"--shading", "toon"},
                                              {"--background", "red"},
                                              {"--fov", "200"},
                                              {"--png-compression", "10"},
                                              {"--png-compression", "-1"}}) {
    std::vector<std::string> args = {"render", kTube, dir.path().string()};
    args.insert(args.end(), bad.begin(), bad.end());
    EXPECT_EQ(run_skinbake(args).exit_code, 2) << bad[0] << " " << bad[1];
  }
  EXPECT_EQ(run_skinbake({"render", kTube, dir.path().string(), "--gl", "osmesa"},
                         {"SKINBAKE_LIBOSMESA=/none"})
                .exit_code,
            3);
}

}  // namespace
}  // namespace skinbake
