// --shard K/N on render, weights and bake, and `skinbake merge`: N shards merged are byte for
// byte what one process doing every frame writes (frames, caches and manifests), and merge
// refuses missing, repeated or mismatched shards with exit 2.
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

void run_ok(std::vector<std::string> args, const std::vector<std::string>& env = {}) {
  args.push_back("--quiet");
  const auto r = run_skinbake(args, env);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// Every file of `folder` but shard manifests, by name, with its bytes.
std::map<std::string, std::string> contents(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".shard-") == std::string::npos) files[name] = read_file(entry.path());
  }
  return files;
}

void expect_same_files(const fs::path& merged, const fs::path& single) {
  const auto a = contents(merged), b = contents(single);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : b) {
    ASSERT_TRUE(a.count(name)) << name;
    EXPECT_TRUE(a.at(name) == bytes) << name << " differs";
  }
}

TEST(CliShard, RenderShardsMergeIntoExactlyTheSingleRun) {
  test::TempDir dir;
  const std::vector<std::string> options = {"--size", "48x40", "--frames", "3-29", "--msaa", "1"};
  auto render = [&](const fs::path& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", kTube, out.string()};
    args.insert(args.end(), options.begin(), options.end());
    args.insert(args.end(), extra.begin(), extra.end());
    run_ok(args);
  };
  render(dir / "single", {});
  for (int k : {2, 0, 3, 1}) render(dir / "sharded", {"--shard", std::to_string(k) + "/4"});
  // A shard frames the whole selection: its images are the single run's, not re-framed.
  EXPECT_FALSE(fs::exists(dir / "sharded/manifest.json"));
  const auto r = run_skinbake({"merge", (dir / "sharded").string(), (dir / "sharded").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 shards merged, 27 frames"), std::string::npos) << r.out;
  expect_same_files(dir / "sharded", dir / "single");  // every frame and manifest.json
}

// With MSAA the renderer draws into targets the size of the union of the frames' rectangles
// (Renderer::confine), at that union's place: a shard must take the union over the whole
// selection, or its frames come out shifted by whole pixels there, which rounds some vertices
// differently (a union over its own frames changed 5 of CesiumMan's 10 frames).
TEST(CliShard, MultisampledShardsOfAWalkMergeIntoExactlyTheSingleRun) {
  SKIP_WITHOUT_SHARED_ASSETS();
  test::TempDir dir;
  const std::string cesium = (test::shared_assets() / "gltf/CesiumMan/CesiumMan.gltf").string();
  for (const std::string shard : {"", "1/2", "0/2"}) {
    std::vector<std::string> args = {
        "render", cesium,    (dir / (shard.empty() ? "single" : "sharded")).string(),
        "--size", "128x128", "--frames",
        "0-9",    "--msaa",  "4"};
    if (!shard.empty()) args.insert(args.end(), {"--shard", shard});
    run_ok(args);
  }
  run_ok({"merge", (dir / "sharded").string(), (dir / "sharded").string()});
  expect_same_files(dir / "sharded", dir / "single");
}

TEST(CliShard, AnimatedWeightsShardsMergeIntoTheSingleRun) {
  test::TempDir dir;
  for (const std::string shard : {"", "0/2", "1/2"}) {
    std::vector<std::string> args = {
        "weights",  kTube,     (dir / (shard.empty() ? "single" : "sharded")).string(),
        "--joint",  "1",       "--animate",
        "--frames", "0-6",     "--size",
        "32x32",    "--legend"};
    if (!shard.empty()) args.insert(args.end(), {"--shard", shard});
    run_ok(args);
  }
  run_ok({"merge", (dir / "sharded/manifest.json").string(),
          (dir / "sharded/manifest.shard-0-of-2.json").string(),
          (dir / "sharded/manifest.shard-1-of-2.json").string()});
  expect_same_files(dir / "sharded", dir / "single");
}

TEST(CliShard, CacheShardsAreValidCachesAndMergeIntoTheSingleBake) {
  for (const std::string ext : {"pc2", "mdd", "npy", "obj"}) {
    SCOPED_TRACE(ext);
    test::TempDir dir;
    fs::create_directories(dir / "single");
    fs::create_directories(dir / "sharded");
    const std::vector<std::string> options = {"--frames", "2-40", "--normals", "--fps", "24"};
    auto bake = [&](const fs::path& out, std::vector<std::string> extra) {
      std::vector<std::string> args = {"bake", kTube, out.string()};
      args.insert(args.end(), options.begin(), options.end());
      args.insert(args.end(), extra.begin(), extra.end());
      run_ok(args);
    };
    bake(dir / ("single/tube." + ext), {});
    for (int k = 0; k < 3; ++k)
      bake(dir / ("sharded/tube." + ext), {"--shard", std::to_string(k) + "/3"});
    if (ext != "obj") {
      // Each shard is a cache of its own: 13 frames from its own start frame.
      const auto diff = run_skinbake({"diff", (dir / ("sharded/tube.shard-1-of-3." + ext)).string(),
                                      (dir / ("sharded/tube.shard-1-of-3." + ext)).string()});
      EXPECT_EQ(diff.exit_code, 0) << diff.err;
      EXPECT_NE(read_file(dir / ("sharded/tube.shard-1-of-3." + ext + ".json"))
                    .find("\"first_frame\": 15"),
                std::string::npos);
    }
    run_ok({"merge", (dir / ("sharded/tube." + ext)).string(), (dir / "sharded").string()});
    expect_same_files(dir / "sharded", dir / "single");  // the cache, its manifest, OBJ frames
  }
}

TEST(CliShard, MergeRefusesMissingRepeatedAndMismatchedShards) {
  test::TempDir dir;
  const std::string out = (dir / "tube.pc2").string();
  for (int k = 0; k < 4; ++k)
    run_ok({"bake", kTube, out, "--frames", "0-11", "--shard", std::to_string(k) + "/4"});
  auto part = [&](int k) {
    return (dir / ("tube.shard-" + std::to_string(k) + "-of-4.pc2")).string();
  };

  auto r = run_skinbake({"merge", out, part(0), part(1), part(3)});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 2 of 4 missing"), std::string::npos) << r.err;
  r = run_skinbake({"merge", out, part(0), part(1), part(2), part(3), part(2)});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 2 of 4 given more than once"), std::string::npos) << r.err;
  // Shard 3 re-run with other options: not a shard of the same job.
  run_ok({"bake", kTube, out, "--frames", "0-11", "--shard", "3/4", "--space", "rest"});
  r = run_skinbake({"merge", out, dir.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("differ in \"space\""), std::string::npos) << r.err;
  // And from another split of the frames.
  run_ok({"bake", kTube, out, "--frames", "0-13", "--shard", "3/4"});
  r = run_skinbake({"merge", out, dir.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different selections"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));  // nothing written by a refused merge
  EXPECT_FALSE(fs::exists(out + ".json"));
}

TEST(CliShard, AutoTakesTheSchedulersIndexAndRefusesWhatItCannotUse) {
  test::TempDir dir;
  const std::string out = (dir / "tube.pc2").string();
  // GNU parallel's 1-based sequence number, with the count beside it.
  run_ok({"bake", kTube, out, "--shard", "auto", "--shard-count", "2"}, {"PARALLEL_SEQ=2"});
  EXPECT_TRUE(fs::exists(dir / "tube.shard-1-of-2.pc2"));
  run_ok({"bake", kTube, out, "--shard", "auto"},
         {"SLURM_ARRAY_TASK_ID=7", "SLURM_ARRAY_TASK_MIN=7", "SLURM_ARRAY_TASK_COUNT=2"});
  EXPECT_TRUE(fs::exists(dir / "tube.shard-0-of-2.pc2"));
  run_ok({"merge", out, dir.path().string()});

  // No scheduler, an index past the count, more shards than frames, USD text: exit 2.
  auto r = run_skinbake({"render", kTube, (dir / "f").string(), "--shard", "auto"},
                        {"SLURM_ARRAY_TASK_ID=", "JOB_COMPLETION_INDEX="});
  EXPECT_EQ(r.exit_code, 2);
  r = run_skinbake({"render", kTube, (dir / "f").string(), "--shard", "auto"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no scheduler index is set"), std::string::npos) << r.err;
  r = run_skinbake({"bake", kTube, out, "--shard", "auto", "--shard-count", "3"},
                   {"JOB_COMPLETION_INDEX=3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("outside 0 .. 2"), std::string::npos) << r.err;
  r = run_skinbake({"bake", kTube, out, "--frames", "0-2", "--shard", "3/4"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only 3 frames"), std::string::npos) << r.err;
  r = run_skinbake({"bake", kTube, (dir / "t.usda").string(), "--shard", "0/2"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace skinbake
