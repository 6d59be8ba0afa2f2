// `skinbake batch JOBS.json`: tasks run as child processes (--jobs at once), one progress line
// each and a summary; a failed task fails the batch without stopping the others; every command
// line is checked before any runs; --dry-run and --shard split the task list.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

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

// Writes a job file of three tasks (bake, render, weights) and, with `broken`, a fourth whose
// joint does not exist.
fs::path write_jobs(const test::TempDir& dir, bool broken) {
  std::ofstream(dir / "jobs.json") << R"({"schema": "skinbake-batch/1", "jobs": [
    {"asset": ")" << kTube << R"(", "outputs": [
      {"command": "bake", "output": "out/{asset}.pc2", "options": {"frames": "0-9", "fps": 24}},
      {"command": "render", "output": "out/{asset}-frames", "options": {"size": "24x24", "frames": "0-2"}},
      {"command": "weights", "output": "out/{asset}-weights", "options": {"joint": "spine_1", "size": "24x24"}})"
                                   << (broken ? R"(,
      {"command": "weights", "output": "out/{asset}-bad", "options": {"joint": "no_such_joint"}})"
                                              : "")
                                   << "]}]}";
  return dir / "jobs.json";
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(CliBatch, RunsEveryTaskAsTheCommandWouldAndSummarises) {
  test::TempDir dir;
  const auto r = run_skinbake({"batch", write_jobs(dir, false).string(), "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok     tube/bake"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("batch: 3 tasks, 3 ok, 0 failed"), std::string::npos) << r.out;
  // The batch's bake is the command's bake.
  const auto single = run_skinbake(
      {"bake", kTube, (dir / "single.pc2").string(), "--frames", "0-9", "--fps", "24", "--quiet"});
  ASSERT_EQ(single.exit_code, 0) << single.err;
  EXPECT_EQ(read_file(dir / "out/tube.pc2"), read_file(dir / "single.pc2"));
  EXPECT_TRUE(fs::exists(dir / "out/tube-frames/frame_0002.png"));
  EXPECT_TRUE(fs::exists(dir / "out/tube-weights/manifest.json"));
}

TEST(CliBatch, AFailedTaskFailsTheBatchNamingItAndTheOthersStillRun) {
  test::TempDir dir;
  const auto r = run_skinbake({"batch", write_jobs(dir, true).string(), "--jobs", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;  // the failed task's own exit code
  EXPECT_NE(r.err.find("FAILED tube/weights"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no joint 'no_such_joint'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("batch: 4 tasks, 3 ok, 1 failed: tube/weights"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/tube.pc2"));
  EXPECT_TRUE(fs::exists(dir / "out/tube-weights/manifest.json"));
}

TEST(CliBatch, CommandLinesAreCheckedBeforeAnyTaskRuns) {
  test::TempDir dir;
  std::ofstream(dir / "jobs.json") << R"({"jobs": [{"asset": ")" << kTube << R"(", "outputs": [
      {"command": "bake", "output": "a.pc2"},
      {"command": "bake", "output": "b.pc2", "options": {"fsp": 24}}]}]})";
  const auto r = run_skinbake({"batch", (dir / "jobs.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("jobs[0].outputs[1] (tube/bake)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--fsp"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.pc2"));  // the valid first task did not run either
}

TEST(CliBatch, DryRunPrintsTheCommandsAndShardsSplitThemExactlyOnce) {
  test::TempDir dir;
  const fs::path jobs = write_jobs(dir, true);
  const auto all = run_skinbake({"batch", jobs.string(), "--dry-run"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const std::vector<std::string> commands = lines(all.out);
  ASSERT_EQ(commands.size(), 4u);
  EXPECT_NE(commands[0].find(" bake " + kTube + " " + (dir / "out/tube.pc2").string() +
                             " --fps 24 --frames 0-9 --quiet"),
            std::string::npos)
      << commands[0];
  EXPECT_FALSE(fs::exists(dir / "out"));  // nothing ran
  std::multiset<std::string> union_of_shards;
  for (int k = 0; k < 3; ++k) {
    const auto shard =
        run_skinbake({"batch", jobs.string(), "--dry-run", "--shard", "auto"},
                     {"AWS_BATCH_JOB_ARRAY_INDEX=" + std::to_string(k), "SKINBAKE_SHARD_COUNT=3"});
    ASSERT_EQ(shard.exit_code, 0) << shard.err;
    for (const std::string& line : lines(shard.out)) union_of_shards.insert(line);
  }
  EXPECT_EQ(union_of_shards, std::multiset<std::string>(commands.begin(), commands.end()));
  // More shards than tasks: the extra ones have nothing to do, and say so.
  const auto empty = run_skinbake({"batch", jobs.string(), "--shard", "5/6"});
  EXPECT_EQ(empty.exit_code, 0) << empty.err;
  EXPECT_NE(empty.out.find("has none of the 4 tasks"), std::string::npos) << empty.out;
}

}  // namespace
}  // namespace skinbake
