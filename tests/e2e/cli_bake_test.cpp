// `skinbake bake` through the real binary: caches read back and compared with the CPU reference
// computed here, on both GL backends and the CPU skinner; exit codes 2, 3 and 4 with nothing
// written; memory flat with the frame count.
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "anim/frame_range.h"
#include "anim/sampler.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/broken_assets.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

struct Pc2 {
  int points = 0, samples = 0;
  float start = 0, rate = 0;
  std::vector<glm::vec3> data;
};

Pc2 read_pc2(const std::filesystem::path& path) {
  const std::string bytes = test::read_file(path);
  Pc2 pc2;
  EXPECT_EQ(bytes.substr(0, 12), std::string("POINTCACHE2\0", 12));
  int version = 0;
  std::memcpy(&version, bytes.data() + 12, 4);
  EXPECT_EQ(version, 1);
  std::memcpy(&pc2.points, bytes.data() + 16, 4);
  std::memcpy(&pc2.start, bytes.data() + 20, 4);
  std::memcpy(&pc2.rate, bytes.data() + 24, 4);
  std::memcpy(&pc2.samples, bytes.data() + 28, 4);
  EXPECT_EQ(bytes.size(), 32 + size_t(pc2.points) * pc2.samples * 12);
  pc2.data.resize(size_t(pc2.points) * pc2.samples);
  std::memcpy(static_cast<void*>(pc2.data.data()), bytes.data() + 32, pc2.data.size() * 12);
  return pc2;
}

// The CPU reference, frame by frame, for the skinned meshes of `asset`.
double worst_against_reference(const std::string& asset, const Pc2& pc2, int first, double fps) {
  Diagnostics diagnostics;
  const Scene scene = load_scene(asset, diagnostics);
  double worst = 0;
  for (int k = 0; k < pc2.samples; ++k) {
    const auto posed =
        cpu_pose_meshes(scene, sample_clip(scene, scene.clips[0], (first + k) / fps));
    size_t v = 0;
    glm::vec3 lo(1e30f), hi(-1e30f);
    double frame_worst = 0;
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
      if (!scene.meshes[m].skinned()) continue;
      for (const glm::vec3& p : posed[m].positions) {
        lo = glm::min(lo, p), hi = glm::max(hi, p);
        frame_worst =
            std::max(frame_worst, double(glm::length(p - pc2.data[k * pc2.points + v++])));
      }
    }
    EXPECT_EQ(v, size_t(pc2.points));
    worst = std::max(worst, frame_worst / glm::length(hi - lo));
  }
  return worst;
}

class CliBake : public testing::TestWithParam<std::vector<std::string>> {};

TEST_P(CliBake, Pc2MatchesTheCpuReference) {
  test::TempDir dir;
  std::vector<std::string> args = {"bake", kTube, (dir / "tube.pc2").string(), "--frames", "5-40"};
  args.insert(args.end(), GetParam().begin(), GetParam().end());
  const auto r = run_skinbake(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pc2 pc2 = read_pc2(dir / "tube.pc2");
  EXPECT_EQ(pc2.points, 2112);
  EXPECT_EQ(pc2.samples, 36);
  EXPECT_EQ(pc2.start, 5.0f);
  EXPECT_EQ(pc2.rate, 1.0f);
  EXPECT_LE(worst_against_reference(kTube, pc2, 5, 30.0), 1e-5);
  const nlohmann::json manifest = nlohmann::json::parse(test::read_file(dir / "tube.pc2.json"));
  EXPECT_EQ(manifest["frames"], 36);
  EXPECT_EQ(manifest["clip"], "wave");
  EXPECT_EQ(manifest["skinner"], GetParam()[1]);
  if (GetParam()[1] == "gpu") {
    EXPECT_NE(manifest["gl"]["renderer"].get<std::string>(), "") << manifest.dump();
  }
  // Nothing else is left in the folder (no temporary files).
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
}

INSTANTIATE_TEST_SUITE_P(
    Skinners, CliBake,
    testing::Values(std::vector<std::string>{"--skinner", "gpu", "--gl", "egl"},
                    std::vector<std::string>{"--skinner", "gpu", "--gl", "osmesa"},
                    std::vector<std::string>{"--skinner", "cpu"},
                    std::vector<std::string>{"--skinner", "reference"}),
    [](const auto& info) {
      return info.param[1] == "gpu" ? "Gpu_" + info.param[3] : info.param[1];
    });

TEST(CliBakeColladaRig, WorldAndRestSpace) {
  test::TempDir dir;
  const std::string rig = test::collada_rig().string();
  auto r = run_skinbake({"bake", rig, (dir / "w.pc2").string(), "--frames", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pc2 world = read_pc2(dir / "w.pc2");
  ASSERT_EQ(world.samples, 1);
  // t = 1 s, Y up metres (tests/unit/import_assimp_import_test.cpp derives these by hand).
  EXPECT_NEAR(world.data[1].x, 1.0, 1e-5);
  EXPECT_NEAR(world.data[1].y, 2.5, 1e-5);
  EXPECT_NEAR(world.data[1].z, -0.2, 1e-5);
  r = run_skinbake({"bake", rig, (dir / "r.pc2").string(), "--frames", "30", "--space", "rest"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pc2 rest = read_pc2(dir / "r.pc2");
  // Rest space is the mesh node's object space: undo the root's Z-up/centimetre conversion and
  // the node's own (500, 0, 0): (100, 20, 250) cm in the file's axes, minus 500 in x.
  EXPECT_NEAR(rest.data[1].x, -400.0, 1e-3);
  EXPECT_NEAR(rest.data[1].y, 20.0, 1e-3);
  EXPECT_NEAR(rest.data[1].z, 250.0, 1e-3);
}

TEST(CliBakeFailures, ExitCodesAndNothingWritten) {
  test::TempDir dir;
  const std::string out = (dir / "x.pc2").string();
  auto r = run_skinbake({"bake", kTube, out, "--gl", "egl", "--skinner", "gpu"},
                        {"SKINBAKE_LIBEGL=/nonexistent/libEGL.so"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("no usable OpenGL"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/libEGL.so"), std::string::npos) << r.err;
  r = run_skinbake({"bake", kTube, out, "--gl", "osmesa", "--skinner", "gpu"},
                   {"SKINBAKE_LIBOSMESA=/nonexistent/libOSMesa.so"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("OSMesa: cannot load /nonexistent/libOSMesa.so"), std::string::npos)
      << r.err;
  ASSERT_TRUE(std::filesystem::is_empty(dir.path()));
  // --skinner auto (the default) bakes on the fast CPU skinner when no GL context can be made,
  // and says so.
  r = run_skinbake({"bake", kTube, out, "--gl", "egl", "--verbose"},
                   {"SKINBAKE_LIBEGL=/nonexistent/libEGL.so"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("skinner cpu (auto: no GL context could be made)"), std::string::npos)
      << r.err;
  // ... and which build of its kernel this CPU ran (skin/fast_skinner.h).
  EXPECT_NE(r.err.find("fast CPU skinner kernel x86-64"), std::string::npos) << r.err;
  const nlohmann::json manifest = nlohmann::json::parse(test::read_file(out + ".json"));
  EXPECT_EQ(manifest["skinner"], "cpu");
  EXPECT_EQ(manifest["skinner_reason"], "auto: no GL context could be made");
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".json");
  EXPECT_EQ(run_skinbake({"bake", kTube, (dir / "x.abc").string()}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"bake", kTube, out, "--format", "abc"}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"bake", kTube, out, "--space", "camera"}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"bake", kTube, out, "--clip", "nope"}).exit_code, 2);
  EXPECT_EQ(run_skinbake({"bake", (dir / "missing.gltf").string(), out}).exit_code, 2);
  // A folder that cannot be made (a file is in the way): exit 4, and nothing else written.
  std::ofstream(dir / "file") << "x";
  r = run_skinbake({"bake", kTube, (dir / "file/sub/x.pc2").string()});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
  // Missing folders are made, as render makes its output folder.
  r = run_skinbake({"bake", kTube, (dir / "new/sub/x.pc2").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "new/sub/x.pc2"));
}

TEST(CliBakeOptions, RigidMeshesNormalsAndDevices) {
  SKIP_WITHOUT_SHARED_ASSETS();
  test::TempDir dir;
  // An asset without skins: nothing to bake unless rigid meshes are asked for.
  const std::string rigid =
      (test::shared_assets() / "gltf/03_all_animations/03_all_animations.gltf").string();
  auto r = run_skinbake({"bake", rigid, (dir / "r.pc2").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--include-rigid"), std::string::npos) << r.err;
  r = run_skinbake({"bake", rigid, (dir / "r.pc2").string(), "--include-rigid", "--frames", "0-2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_pc2(dir / "r.pc2").points, 518);  // SOURCES.md: 518 vertices
  // OBJ with normals: every frame file has as many vn as v lines, and faces use both.
  r = run_skinbake({"bake", kTube, (dir / "seq.obj").string(), "--frames", "7", "--normals"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string obj = test::read_file(dir / "seq_0007.obj");
  size_t v = 0, vn = 0;
  for (size_t at = obj.find("\nv "); at != std::string::npos; at = obj.find("\nv ", at + 1)) ++v;
  for (size_t at = obj.find("\nvn "); at != std::string::npos; at = obj.find("\nvn ", at + 1)) ++vn;
  EXPECT_EQ(v, 2112u);
  EXPECT_EQ(vn, 2112u);
  EXPECT_NE(obj.find("\nf 1/1/1 "), std::string::npos);
  // A device that does not exist: exit 3 and says so.
  r = run_skinbake({"bake", kTube, (dir / "d.pc2").string(), "--gl", "egl", "--device", "99",
                    "--skinner", "gpu"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("--device 99 does not exist"), std::string::npos) << r.err;
}

TEST(CliBakeMemory, PeakRssDoesNotGrowWithTheFrameCount) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP()
      << "peak RSS is not meaningful under AddressSanitizer (its quarantine holds freed memory)";
#endif
  test::TempDir dir;
  const auto small = run_skinbake({"bake", kTube, (dir / "a.pc2").string(), "--frames", "0-9"});
  const auto large = run_skinbake({"bake", kTube, (dir / "b.pc2").string(), "--frames", "0-999"});
  ASSERT_EQ(small.exit_code, 0) << small.err;
  ASSERT_EQ(large.exit_code, 0) << large.err;
  EXPECT_LE(large.max_rss_kb, small.max_rss_kb * 1.10)
      << small.max_rss_kb << " kB vs " << large.max_rss_kb << " kB";
}

}  // namespace
}  // namespace skinbake
