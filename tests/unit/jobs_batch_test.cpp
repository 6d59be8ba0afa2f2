#include "jobs/batch.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

std::vector<BatchTask> read(const test::TempDir& dir, const std::string& json) {
  std::ofstream(dir / "jobs.json") << json;
  return read_batch(dir / "jobs.json");
}

// The InputError message reading `json` gives.
std::string error_of(const std::string& json) {
  test::TempDir dir;
  try {
    read(dir, json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Batch, JobsExpandIntoAssetsTimesClipsTimesOutputs) {
  test::TempDir dir;
  const std::vector<BatchTask> tasks = read(dir, R"({"schema": "skinbake-batch/1", "jobs": [
    {"assets": ["chars/hero.glb", "/abs/villain.dae"], "clips": ["walk", "run"], "outputs": [
      {"command": "bake", "output": "out/{asset}/{clip}.pc2", "options": {"fps": 24, "normals": true,
                                                                          "include_rigid": false}},
      {"command": "render", "output": "out/{asset}/{clip}", "options": {"size": "64x64"}}]},
    {"name": "prop", "asset": "prop.glb", "outputs": [
      {"command": "weights", "output": "/w/{job}-{command}", "options": {"joint": 3}}]}]})");
  ASSERT_EQ(tasks.size(), 9u);
  const std::string base = dir.path().string();
  EXPECT_EQ(tasks[0].name, "hero/walk/bake");
  EXPECT_EQ(tasks[0].entry, "jobs[0].outputs[0]");
  EXPECT_EQ(tasks[0].args,
            (std::vector<std::string>{"bake", base + "/chars/hero.glb", base + "/out/hero/walk.pc2",
                                      "--clip", "walk", "--fps", "24", "--normals"}));
  EXPECT_EQ(tasks[3].name, "hero/run/render");
  EXPECT_EQ(tasks[3].args[2], base + "/out/hero/run");
  EXPECT_EQ(tasks[4].args[1], "/abs/villain.dae");  // absolute paths stay
  EXPECT_EQ(tasks[8].name, "prop/weights");
  EXPECT_EQ(tasks[8].args, (std::vector<std::string>{"weights", base + "/prop.glb",
                                                     "/w/prop-weights", "--joint", "3"}));
}

TEST(Batch, ErrorsNameTheBadEntry) {
  const std::string outputs = R"("outputs": [{"command": "bake", "output": "a.pc2"}])";
  EXPECT_NE(error_of("[1]").find("\"jobs\" list"), std::string::npos);
  EXPECT_NE(error_of("{\"jobs\": [").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "outputs": []}]})").find("jobs[0].outputs"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "colour": 1, )" + outputs + "}]}")
                .find("jobs[0].colour: is not a job key"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "assets": ["b"], )" + outputs + "}]}")
                .find("exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "outputs": [{"command": "bake",
                "output": "a.pc2", "options": {"clip": "walk"}}]}]})")
                .find("jobs[0].outputs[0].options.clip"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "outputs": [{"command": "bake",
                "output": "a.pc2", "options": {"shard": "0/2"}}]}]})")
                .find("set by batch itself"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "outputs": [{"command": "bake",
                "output": "a.pc2", "options": {"frames": [1, 2]}}]}]})")
                .find("options.frames: must be"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "outputs": [{"command": "bake",
                "output": "{clip}.pc2"}]}]})")
                .find("uses {clip}"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "outputs": [{"command": "bake",
                "output": "{name}.pc2"}]}]})")
                .find("unknown placeholder"),
            std::string::npos);
  // Two clips into one file would race: refused, naming the second writer.
  EXPECT_NE(error_of(R"({"jobs": [{"asset": "a.glb", "clips": ["a", "b"], "outputs": [
                {"command": "bake", "output": "out/{asset}.pc2"}]}]})")
                .find("/out/a.pc2' is written by an earlier task"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"schema": "skinbake-batch/2", "jobs": []})").find("schema"),
            std::string::npos);
}

TEST(Batch, CommandLinesAreQuotedForAShell) {
  EXPECT_EQ(shell_quote({"skinbake", "bake", "my asset.glb", "it's.pc2", "--frames", "0-10"}),
            "skinbake bake 'my asset.glb' 'it'\\''s.pc2' --frames 0-10");
  EXPECT_EQ(shell_quote({""}), "''");
}

}  // namespace
}  // namespace skinbake
