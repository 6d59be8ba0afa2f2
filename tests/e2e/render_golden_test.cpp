// The project's own CI regression of baked frames: the example rendered now against the goldens
// in tests/golden (made by tests/golden/regenerate.sh). llvmpipe JIT-compiles for the host CPU,
// so another CPU model may shift shading by 2-3 levels of 255; the tolerance absorbs that while a
// 1 degree change of one joint's rotation (checked below on a modified copy) still fails it.
#include <cmath>

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <glm/gtc/quaternion.hpp>

#include "support/image_read.h"
#include "support/nudged_asset.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

const char* kFrames[] = {"0000", "0020", "0040"};

// Pixels off by more than 12/255 in any channel; a frame fails when more than 0.1 % of its pixels
// are (16 of 16,384 at 128x128).
struct Verdict {
  size_t differing = 0, pixels = 0;
  bool passes() const { return differing * 1000 <= pixels; }
};

Verdict compare(const test::ReadImage& actual, const test::ReadImage& golden) {
  Verdict v;
  v.pixels = static_cast<size_t>(golden.width) * golden.height;
  if (actual.width != golden.width || actual.height != golden.height ||
      actual.channels != golden.channels) {
    v.differing = v.pixels;
    return v;
  }
  for (size_t p = 0; p < v.pixels; ++p) {
    bool off = false;
    for (int c = 0; c < golden.channels; ++c)
      off = off || std::abs(actual.pixels[p * golden.channels + c] -
                            golden.pixels[p * golden.channels + c]) > 12.0f / 255;
    v.differing += off;
  }
  return v;
}

void render(const std::string& asset, const std::filesystem::path& dir) {
  const auto r = test::run_skinbake(
      {"render", asset, dir.string(), "--size", "128x128", "--frames", "0-60", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(RenderGolden, ExampleMatchesTheGoldens) {
  test::TempDir dir;
  render((test::source_dir() / "examples/tube/tube.gltf").string(), dir.path());
  for (const char* frame : kFrames) {
    const Verdict v = compare(test::read_image(dir / (std::string("frame_") + frame + ".png")),
                              test::read_image(test::source_dir() / "tests/golden" /
                                               (std::string("tube_") + frame + ".png")));
    EXPECT_TRUE(v.passes())
        << "frame " << frame << ": " << v.differing << " of " << v.pixels
        << " pixels differ from tests/golden (tests/golden/regenerate.sh after an accepted change)";
  }
}

TEST(RenderGolden, ExampleCiGoldensPassTheirCheck) {
  // examples/ci/check_example.sh's command, against the goldens it committed.
  test::TempDir dir;
  const auto r = test::run_skinbake(
      {"render", (test::source_dir() / "examples/tube/tube.gltf").string(),
       (dir / "frames").string(), "--size", "128x128", "--frames", "0-60", "--quiet", "--check",
       (test::source_dir() / "examples/ci/goldens").string(), "--fail", "0.047", "--failpercent",
       "0.1"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("compared 62, passed 62"), std::string::npos) << r.out;
}

TEST(RenderGolden, OneDegreeOnOneJointIsCaught) {
  test::TempDir dir;
  const std::string copy = (dir / "tube_nudged.gltf").string();
  test::write_nudged_tube(copy, "spine_1", 1.0f);
  render(copy, dir / "out");
  int failed = 0;
  for (const char* frame : kFrames) {
    const Verdict v =
        compare(test::read_image(dir / "out" / (std::string("frame_") + frame + ".png")),
                test::read_image(test::source_dir() / "tests/golden" /
                                 (std::string("tube_") + frame + ".png")));
    failed += !v.passes();
    std::cout << "frame " << frame << ": " << v.differing << " pixels differ\n";
  }
  EXPECT_EQ(failed, 3) << "a 1 degree joint change must fail every golden frame";
}

}  // namespace
}  // namespace skinbake
