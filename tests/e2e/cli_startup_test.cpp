// Start-up (issue 11): commands that write no image never map OpenImageIO, which sits in a module
// loaded at the first image read or write (lib/image/image_codec.h). Which libraries a process
// maps is read from the dynamic loader itself (LD_DEBUG=files names every library it loads,
// dlopen()ed ones included), so the check sees the real binary as users run it.
#include <algorithm>

#include <gtest/gtest.h>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

struct Traced {
  test::CommandResult result;
  bool maps_openimageio = false;
};

Traced traced(const std::vector<std::string>& args) {
  Traced t;
  t.result = run_skinbake(args, {"LD_DEBUG=files"});
  t.maps_openimageio = t.result.err.find("file=libOpenImageIO") != std::string::npos;
  return t;
}

TEST(CliStartup, CommandsThatWriteNoImageNeverMapOpenImageIO) {
  test::TempDir dir;
  const std::string a = (dir / "a.pc2").string(), b = (dir / "b.pc2").string();
  const std::vector<std::vector<std::string>> commands = {
      {"--version"},
      {"info", kTube},
      {"bake", kTube, a, "--frames", "0-9", "--quiet"},
      {"bake", kTube, b, "--frames", "0-9", "--quiet", "--skinner", "reference"},
      {"diff", a, b}};
  for (const auto& args : commands) {
    SCOPED_TRACE(args[0]);
    const Traced t = traced(args);
    ASSERT_EQ(t.result.exit_code, 0) << t.result.err.substr(0, 2000);
    // The loader's trace is there: without it the absence below would prove nothing.
    EXPECT_NE(t.result.err.find("file=libassimp"), std::string::npos);
    EXPECT_FALSE(t.maps_openimageio);
  }
}

TEST(CliStartup, ImageCommandsLoadTheCodecOnFirstUse) {
  test::TempDir dir;
  const Traced render = traced(
      {"render", kTube, (dir / "frames").string(), "--frames", "0", "--size", "64x64", "--quiet"});
  ASSERT_EQ(render.result.exit_code, 0) << render.result.err.substr(0, 2000);
  EXPECT_TRUE(render.maps_openimageio);
  EXPECT_NE(render.result.err.find("/libskinbake_image_codec.so [0];  dynamically loaded by"),
            std::string::npos);
}

#if !defined(__SANITIZE_ADDRESS__)  // the sanitizer's shadow memory dwarfs these figures
TEST(CliStartup, CommandsThatWriteNoImagePeakUnder40MiB) {
  test::TempDir dir;
  const std::string a = (dir / "a.pc2").string();
  const std::vector<std::vector<std::string>> commands = {
      {"--version"},
      {"info", kTube},
      {"bake", kTube, a, "--quiet", "--skinner", "cpu"},
      {"diff", a, a}};
  for (const auto& args : commands) {
    SCOPED_TRACE(args[0]);
    const auto r = run_skinbake(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_LE(r.max_rss_kb, 40 * 1024);
  }
}
#endif

TEST(CliStartup, AMissingCodecModuleFailsImageCommandsOnlyWithExitFour) {
  test::TempDir dir;
  const std::vector<std::string> env = {"SKINBAKE_IMAGE_CODEC=" + (dir / "nowhere.so").string()};
  auto r =
      run_skinbake({"bake", kTube, (dir / "a.pc2").string(), "--frames", "0-2", "--quiet"}, env);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_skinbake(
      {"render", kTube, (dir / "frames").string(), "--frames", "0", "--size", "64x64", "--quiet"},
      env);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("cannot load the image codec module"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nowhere.so"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "frame_0000.png"));
}

}  // namespace
}  // namespace skinbake
